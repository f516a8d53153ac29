# Google Benchmark micro-benchmarks. The side-by-side comparisons users run are `hapsim bench ...`.
