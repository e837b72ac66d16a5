# grains: scanner image -> grains -> PSD and sphericity. The only target linking OpenCV.
add_library(shearlab_grains INTERFACE)
add_library(shearlab::grains ALIAS shearlab_grains)
target_include_directories(shearlab_grains INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_grains INTERFACE shearlab::core)
shearlab_target_defaults(shearlab_grains)
