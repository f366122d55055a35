# benchmarks are added by their own issue
