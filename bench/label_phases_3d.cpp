// The 3D phase labelling's cost (mesh/phase_labelling.h): a simple cubic lattice of the unit
// cube (tests/mesh/cubic_lattice.h, (cells + 1)³ nodes) over a random sequential addition of
// spheres (d in [0.1, 0.15], solid fraction up to 0.3), labelled at ρ^m = 0, 0.02 and 0.05
// (gap ratio 0.5: the loose packing's neighbours). The baseline is a copy of the same lattice,
// which every labelling in a run also makes (the labelling rewrites and compacts each array):
// the ratio says what the labelling costs beyond one pass over the lattice's memory.
// Usage: bench_label_phases_3d [CELLS=100] [SPHERES=300] [REPS=3]; prints medians.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/bench_timing.h"
#include "core/packing_generation.h"
#include "mesh/phase_labelling.h"
#include "tests/mesh/cubic_lattice.h"

using namespace forcechain;

using forcechain::bench::median;
using forcechain::bench::seconds_since;

int main(int argc, char** argv) {
  const int cells = argc > 1 ? std::atoi(argv[1]) : 100;
  const int spheres = argc > 2 ? std::atoi(argv[2]) : 300;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  Box<3> box;
  box.min.setZero();
  box.max.setOnes();
  RandomSequentialAdditionParameters rsa;
  rsa.sizes.d_min = 0.1;
  rsa.sizes.d_max = 0.15;
  rsa.target_solid_fraction = 0.3;
  rsa.max_particles = std::size_t(spheres);
  RandomStream random(1, "bench label phases 3d");
  const Packing<3> packing = random_sequential_addition<3>(box, rsa, random, Reporter(true));
  const auto lattice = mesh::test_util::cubic_lattice(box, 1.0 / cells);
  std::printf("%zu spheres (solid fraction %.3f), %zu nodes, %zu bonds\n", packing.size(),
              packing.solid_fraction(), lattice.nodes(), lattice.bonds());
  std::printf("| ρ^m target | label s | copy s | ratio | ρ^m | w | bridges | matrix nodes |\n");
  for (double target : {0.0, 0.02, 0.05}) {
    std::vector<double> label, copy;
    mesh::LabellingReport report;
    for (int rep = 0; rep < reps; ++rep) {
      auto start = std::chrono::steady_clock::now();
      auto labelled = lattice;
      copy.push_back(seconds_since(start));
      mesh::LabellingParameters p;
      p.matrix_volume_fraction = target;
      p.bridge_max_gap_ratio = 0.5;
      start = std::chrono::steady_clock::now();
      report = mesh::label_phases(labelled, packing, p);
      label.push_back(seconds_since(start));
    }
    std::printf("| %.2f | %.3f | %.3f | %.2f | %.5f | %.4f | %zu | %zu |\n", target, median(label),
                median(copy), median(label) / median(copy), report.matrix_volume_fraction,
                report.width_factor, report.bridges, report.matrix_nodes);
  }
  return 0;
}
