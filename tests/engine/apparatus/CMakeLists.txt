# Tests of the apparatus, protocols, measurements and test output.
shearlab_add_test(NAME test_apparatus_unit LABELS unit
  SOURCES test_grading_curve.cpp test_sphericity.cpp test_loading_rate.cpp
          test_love_weber.cpp test_liquefaction.cpp test_test_output.cpp
          test_box_pieces.cpp test_path_states.cpp
  LIBS shearlab::apparatus hdf5::hdf5_cpp)
shearlab_add_test(NAME test_apparatus_protocols LABELS integration
  SOURCES test_protocols.cpp
  LIBS shearlab::apparatus)
shearlab_add_test(NAME test_apparatus_sim_cli LABELS integration
  SOURCES test_sim_cli.cpp
  LIBS nlohmann_json::nlohmann_json)
shearlab_add_test(NAME test_apparatus_resume LABELS integration
  SOURCES test_resume.cpp
  LIBS shearlab::apparatus nlohmann_json::nlohmann_json)
shearlab_add_test(NAME test_apparatus_demo_specs LABELS unit
  SOURCES test_demo_specs.cpp
  LIBS shearlab::runner nlohmann_json::nlohmann_json)
shearlab_add_test(NAME test_apparatus_demo_run LABELS slow TIMEOUT 1200
  SOURCES test_demo_run.cpp
  LIBS nlohmann_json::nlohmann_json)
