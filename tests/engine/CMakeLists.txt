# Tests of engine/ (see tests/CMakeLists.txt for shearlab_add_test).
add_subdirectory(apparatus)
