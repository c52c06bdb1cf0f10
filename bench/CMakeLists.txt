# Benchmarks (not tests: they measure, and report ratios against a baseline of the same run).
add_executable(bench_poisson_baseline poisson_baseline.cpp)
forcechain_use_allocator(bench_poisson_baseline)  # the same allocator as forcechain's
target_link_libraries(bench_poisson_baseline PRIVATE forcechain_lattice)

# Neighbour-list build time per particle (dem/neighbour_search), Google Benchmark.
find_package(benchmark REQUIRED)
add_executable(bench_dem_neighbour dem_neighbour_bench.cpp)
target_link_libraries(bench_dem_neighbour PRIVATE forcechain_dem benchmark::benchmark)

# forcechain's side of the MD peer comparison (bench/md-peers, ../shared/bench/peers/).
add_executable(bench_md_peers md_peers.cpp)
target_link_libraries(bench_md_peers PRIVATE forcechain_dem OpenMP::OpenMP_CXX)

# The 3D phase labelling on a simple cubic lattice of ~1M nodes over ~300 spheres.
add_executable(bench_label_phases_3d label_phases_3d.cpp)
target_link_libraries(bench_label_phases_3d PRIVATE forcechain_mesh)

# Contact dynamics' Gauss–Seidel against Siconos' fc3d_nsgs on the peers' packing (bench/README.md).
add_executable(bench_cd_siconos cd_siconos.cpp)
target_link_libraries(bench_cd_siconos PRIVATE forcechain_dem forcechain_io Siconos::numerics)
