# Tests of grains/ (see tests/CMakeLists.txt for shearlab_add_test).
shearlab_add_test(NAME test_grains LABELS unit
  SOURCES test_shape_accuracy.cpp test_touching_grains.cpp test_correlation.cpp test_perimeter_check.cpp test_synthetic_truth.cpp test_distributions.cpp
  LIBS shearlab::grains nlohmann_json::nlohmann_json)
shearlab_add_test(NAME test_grains_cli LABELS integration
  SOURCES test_grains_cli.cpp
  LIBS shearlab::grains nlohmann_json::nlohmann_json)
