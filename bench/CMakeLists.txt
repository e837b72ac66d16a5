# Google Benchmark programs and `shearlab bench`: speed is measured here, never
# asserted in unit tests. Results go to docs/performance.md.
add_subdirectory(engine)
add_subdirectory(queue)
add_subdirectory(grains)
