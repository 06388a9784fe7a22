# benchmarks: see later
