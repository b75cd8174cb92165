"""The benchmarks: derive, kernels, loop and the detection benchmark (cases, jobs, metrics, report)."""
