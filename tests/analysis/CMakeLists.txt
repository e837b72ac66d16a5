# Tests of analysis/ (see tests/CMakeLists.txt for shearlab_add_test).
shearlab_add_test(NAME analysis_fits_test LABELS unit
  SOURCES test_critical_state.cpp test_fits.cpp test_liquefaction.cpp
  LIBS shearlab::analysis)
