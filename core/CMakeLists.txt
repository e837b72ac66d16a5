# core: what every folder may know: the error types that main maps to exit codes,
# and the build's identity.
configure_file(version_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp @ONLY)
add_library(shearlab_core STATIC ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_library(shearlab::core ALIAS shearlab_core)
target_include_directories(shearlab_core PUBLIC ${CMAKE_SOURCE_DIR})
shearlab_target_defaults(shearlab_core)
