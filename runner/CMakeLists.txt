# runner: campaigns (parse, validate, expand), the test-spec schema, job specs, queue
# workers, local and Slurm backends, progress. See docs/architecture.md.
add_library(shearlab_runner STATIC
  sha256.cpp
  spec_schema.cpp
  test_spec.cpp
  campaign.cpp
  result_columns.cpp
  json_schema.cpp
  submit.cpp
  child_process.cpp
  progress.cpp
  worker.cpp
  stop_signal.cpp
  local_backend.cpp
  verify.cpp
  slurm_backend.cpp)
add_library(shearlab::runner ALIAS shearlab_runner)
target_include_directories(shearlab_runner PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(shearlab_runner PUBLIC shearlab::core shearlab::db nlohmann_json::nlohmann_json)
shearlab_target_defaults(shearlab_runner)
