# Benchmarks of engine: the contact law alone (Google Benchmark). The whole-engine
# workload is `shearlab bench` (cli/cmd_bench.cpp).
add_executable(bench_contact_law bench_contact_law.cpp)
target_link_libraries(bench_contact_law PRIVATE shearlab::engine benchmark::benchmark)
shearlab_target_defaults(bench_contact_law)
