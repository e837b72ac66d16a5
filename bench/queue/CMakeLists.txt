# Benchmarks of queue: `bench_queue` claims and completes 10,000 empty jobs with 2
# workers (docs/performance.md, "Job queue").
add_executable(bench_queue bench_queue.cpp)
target_link_libraries(bench_queue PRIVATE shearlab::runner shearlab::db)
shearlab_target_defaults(bench_queue)
if(TARGET fixture_job)
  target_compile_definitions(bench_queue PRIVATE FIXTURE_JOB="$<TARGET_FILE:fixture_job>")
  add_dependencies(bench_queue fixture_job)
endif()
