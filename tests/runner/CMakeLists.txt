# Tests of runner/ (see tests/CMakeLists.txt for shearlab_add_test).
