# engine: see docs/architecture.md for what this folder may know.
add_library(shearlab_engine INTERFACE)
add_library(shearlab::engine ALIAS shearlab_engine)
target_include_directories(shearlab_engine INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_engine INTERFACE shearlab::core)
shearlab_target_defaults(shearlab_engine)
add_subdirectory(apparatus)
