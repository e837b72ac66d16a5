# runner: see docs/architecture.md for what this folder may know.
add_library(shearlab_runner INTERFACE)
add_library(shearlab::runner ALIAS shearlab_runner)
target_include_directories(shearlab_runner INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_runner INTERFACE shearlab::core)
shearlab_target_defaults(shearlab_runner)
