# Benchmarks of queue.
