# Tests of grains/ (see tests/CMakeLists.txt for shearlab_add_test).
