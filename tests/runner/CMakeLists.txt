# Tests of runner/ (see tests/CMakeLists.txt for shearlab_add_test).
shearlab_add_test(NAME runner_test_spec LABELS unit
  SOURCES test_test_spec.cpp
  LIBS shearlab::runner)
shearlab_add_test(NAME runner_campaign LABELS unit
  SOURCES test_campaign.cpp
  LIBS shearlab::runner)

# TEST FIXTURE (not a simulation): a tiny job program with the `shearlab sim` command
# line, for the queue tests and the queue benchmark.
add_executable(fixture_job fixture_job.cpp)
target_link_libraries(fixture_job PRIVATE nlohmann_json::nlohmann_json)
shearlab_target_defaults(fixture_job)

shearlab_add_test(NAME runner_workers LABELS integration
  SOURCES test_workers.cpp
  LIBS shearlab::runner SQLite::SQLite3)
target_compile_definitions(runner_workers PRIVATE FIXTURE_JOB="$<TARGET_FILE:fixture_job>")
add_dependencies(runner_workers fixture_job)

# Starts a private one-node Slurm (needs root and Debian's slurm-wlm and munge; skips
# if the binaries are absent).
shearlab_add_test(NAME runner_slurm LABELS integration TIMEOUT 180
  SOURCES test_slurm.cpp
  LIBS shearlab::runner SQLite::SQLite3)
target_compile_definitions(runner_slurm PRIVATE FIXTURE_JOB="$<TARGET_FILE:fixture_job>")
add_dependencies(runner_slurm fixture_job)

shearlab_add_test(NAME runner_child_process LABELS unit
  SOURCES test_child_process.cpp
  LIBS shearlab::runner)
