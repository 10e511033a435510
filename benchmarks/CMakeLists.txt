# Benchmarks (Google Benchmark): see issue 6.
