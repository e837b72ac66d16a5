# Benchmarks of grains.
