# analysis: fits, liquefaction, micromechanics, report. The OpenCV image analysis is
# its own target (grains/) so that nothing else links OpenCV.
add_library(shearlab_analysis INTERFACE)
add_library(shearlab::analysis ALIAS shearlab_analysis)
target_include_directories(shearlab_analysis INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_analysis INTERFACE shearlab::core)
shearlab_target_defaults(shearlab_analysis)

add_subdirectory(grains)
