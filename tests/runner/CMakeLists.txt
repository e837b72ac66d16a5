# Tests of runner/ (see tests/CMakeLists.txt for shearlab_add_test).
shearlab_add_test(NAME runner_test_spec LABELS unit
  SOURCES test_test_spec.cpp
  LIBS shearlab::runner)
