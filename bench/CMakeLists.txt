# Benchmarks live as scripts (bench/run) timing whole CLI runs side by side
# with the peer slicers; stage micro-benchmarks use Google Benchmark.
