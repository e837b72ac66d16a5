# db: see docs/architecture.md for what this folder may know.
add_library(shearlab_db INTERFACE)
add_library(shearlab::db ALIAS shearlab_db)
target_include_directories(shearlab_db INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_db INTERFACE shearlab::core)
shearlab_target_defaults(shearlab_db)
