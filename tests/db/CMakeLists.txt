# Tests of db/ (see tests/CMakeLists.txt for shearlab_add_test).
