# Benchmarks (Google Benchmark): timing only, never a gate.
