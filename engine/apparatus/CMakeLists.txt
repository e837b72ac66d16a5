# The simple shear apparatus, its protocols, measurements and test output, built on the
# engine core. One target for engine/{apparatus,protocols,measure} and engine/io/test_output,test_xdmf.
add_library(shearlab_apparatus STATIC
  csv_columns.cpp
  grading_curve.cpp
  sphericity.cpp
  simple_shear_box.cpp
  plate_grains.cpp
  ../protocols/progress.cpp
  ../protocols/specimen_generation.cpp
  ../protocols/simple_shear_test.cpp
  ../protocols/test_run.cpp
  ../protocols/generation_stage.cpp
  ../protocols/consolidation_stage.cpp
  ../protocols/shear_stage.cpp
  ../protocols/cyclic_loading.cpp
  ../protocols/measurement_step.cpp
  ../protocols/test_summary.cpp
  ../protocols/test_checkpoint.cpp
  ../measure/liquefaction.cpp
  ../measure/path_states.cpp
  ../io/test_output.cpp
  ../io/test_xdmf.cpp)
add_library(shearlab::apparatus ALIAS shearlab_apparatus)
target_include_directories(shearlab_apparatus PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_apparatus PUBLIC shearlab::engine shearlab::core Eigen3::Eigen)
shearlab_target_defaults(shearlab_apparatus)
