# Tests of analysis/ (see tests/CMakeLists.txt for shearlab_add_test).
