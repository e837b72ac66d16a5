# Benchmarks of grains: `build/bench/grains/bench_grains` (docs/performance.md).
add_executable(bench_grains bench_grains.cpp)
target_link_libraries(bench_grains PRIVATE shearlab::grains opencv_imgcodecs benchmark::benchmark)
shearlab_target_defaults(bench_grains)
