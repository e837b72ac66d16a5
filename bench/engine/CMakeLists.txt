# Benchmarks of engine: the contact law alone (Google Benchmark). The whole-engine
# workload is `shearlab bench` (cli/cmd_bench.cpp).
add_executable(bench_contact_law bench_contact_law.cpp)
target_link_libraries(bench_contact_law PRIVATE shearlab::engine benchmark::benchmark)
shearlab_target_defaults(bench_contact_law)

# Each core's streaming rate in turn: which rounds of a paired benchmark ran on alike cores
# (thread_ratio.sh).
add_executable(core_probe core_probe.cpp)
target_link_libraries(core_probe PRIVATE Threads::Threads)
shearlab_target_defaults(core_probe)

# One rescaling of the periodic box against one step (periodic consolidation's cost).
add_executable(bench_scale_box bench_scale_box.cpp)
target_link_libraries(bench_scale_box PRIVATE shearlab::engine)
shearlab_target_defaults(bench_scale_box)
