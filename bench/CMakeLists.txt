# Benchmarks (not tests: they measure, and report ratios against a baseline of the same run).
add_executable(bench_poisson_baseline poisson_baseline.cpp)
target_link_libraries(bench_poisson_baseline PRIVATE forcechain_lattice)
