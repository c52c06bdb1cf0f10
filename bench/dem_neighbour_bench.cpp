// Neighbour-list build (dem/neighbour_search.h): time per particle for N = 1e3 … 1e6 and
// d_max/d_min = 1 and 10, in 2D and 3D, against core's near_pairs (one uniform grid sized by
// the largest particle) on the same packing as the baseline of the same run.
//
// Packings: random sequential addition in a periodic cube, solid fraction 0.45 (2D) and 0.3
// (3D), sizes uniform by volume (monodisperse for ratio 1), skin = d_min/10. Counters: ns per
// particle, candidate checks and listed pairs per particle (machine-independent).
//
//   build/bin/bench_dem_neighbour [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <tuple>

#include "core/packing.h"
#include "core/packing_generation.h"
#include "dem/neighbour_search.h"

namespace {

using namespace forcechain;

constexpr double skin = 0.1;

template <int dim>
const Packing<dim>& packing(long n, long ratio) {
  static std::map<std::pair<long, long>, Packing<dim>> cache;
  auto it = cache.find({n, ratio});
  if (it != cache.end()) return it->second;
  RandomSequentialAdditionParameters p;
  p.sizes = {
      ratio == 1 ? SizeDistributionKind::monodisperse : SizeDistributionKind::uniform_by_volume,
      1.0, double(ratio)};
  p.target_solid_fraction = dim == 2 ? 0.45 : 0.3;
  const double mean_volume = ball_volume<dim>(0.5) * p.sizes.mean_diameter_power(dim, dim);
  Box<dim> box;
  box.max = Vec<dim>::Constant(std::pow(n * mean_volume / p.target_solid_fraction, 1.0 / dim));
  box.periodic.fill(true);
  RandomStream random(n, "bench packing");
  return cache[{n, ratio}] = random_sequential_addition(box, p, random, Reporter(true));
}

template <int dim>
void per_particle(benchmark::State& state, std::size_t n, double checks, double pairs) {
  state.counters["ns_per_particle"] = benchmark::Counter(
      1e-9 * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (checks >= 0) state.counters["checks_per_particle"] = checks / n;
  state.counters["pairs_per_particle"] = pairs / n;
  state.counters["N"] = n;
}

template <int dim>
void BM_NeighbourListBuild(benchmark::State& state) {
  const auto& p = packing<dim>(state.range(0), state.range(1));
  dem::NeighbourList<dim> list({skin});
  for (auto _ : state) {
    list.build(p.center, p.radius, p.box);
    benchmark::DoNotOptimize(list.pairs().data());
  }
  per_particle<dim>(state, p.size(), list.candidate_checks(), list.size());
}

template <int dim>
void BM_UniformGridNearPairs(benchmark::State& state) {
  const auto& p = packing<dim>(state.range(0), state.range(1));
  std::size_t pairs = 0;
  for (auto _ : state) {
    // near_pairs lists gap ≤ max_gap: the same pairs up to ties.
    const auto found = near_pairs(p, skin);
    pairs = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  per_particle<dim>(state, p.size(), -1, pairs);
}

void sizes(benchmark::internal::Benchmark* b, long max_n) {
  for (long ratio : {1, 10})
    for (long n = 1000; n <= max_n; n *= 10) b->Args({n, ratio});
  b->ArgNames({"N", "ratio"})->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_NeighbourListBuild<2>)->Apply([](auto* b) { sizes(b, 1000000); });
BENCHMARK(BM_UniformGridNearPairs<2>)->Apply([](auto* b) { sizes(b, 1000000); });
BENCHMARK(BM_NeighbourListBuild<3>)->Apply([](auto* b) { sizes(b, 1000000); });
BENCHMARK(BM_UniformGridNearPairs<3>)->Apply([](auto* b) { sizes(b, 100000); });

BENCHMARK_MAIN();
