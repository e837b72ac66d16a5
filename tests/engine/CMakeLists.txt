# Tests of engine/ (see tests/CMakeLists.txt for shearlab_add_test).
add_subdirectory(apparatus)
shearlab_add_test(NAME test_engine_contact_law LABELS unit
  SOURCES test_contact_law.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_impact LABELS unit
  SOURCES test_impact.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_rolling LABELS unit
  SOURCES test_rolling.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_periodic LABELS unit
  SOURCES test_periodic.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_energy LABELS unit
  SOURCES test_energy.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_checkpoint LABELS unit
  SOURCES test_checkpoint.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_sim_cli LABELS integration
  SOURCES test_sim_cli.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_gathered_sums LABELS unit
  SOURCES test_gathered_sums.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_attached LABELS unit
  SOURCES test_attached_particles.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_step_allocations LABELS unit
  SOURCES test_step_allocations.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_huge_pages LABELS unit
  SOURCES test_huge_pages.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_pair_loop LABELS unit
  SOURCES test_pair_loop.cpp LIBS shearlab::engine)
shearlab_add_test(NAME test_engine_prefetch_choice LABELS unit
  SOURCES test_prefetch_choice.cpp LIBS shearlab::engine)
