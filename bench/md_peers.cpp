// forcechain's side of the peer benchmark (../shared/bench/peers/, bench/md-peers): the dense
// jammed packing of spheres (CSV x y z r, periodic cube whose side is in the header line) run
// with the peers' law and protocol, timing the step loop only (as LAMMPS' "Loop time").
//
// Law (LAMMPS pair_style gran/hooke/history 1e4 NULL 50 NULL 0.4 1): linear normal spring
// k_n = 1e4 N/m with the dashpot γ_n = 50·m* (MdParameters::normal_damping_rate), tangential
// spring k_t = 2/7 k_n with the dashpot γ_t = γ_n/2 = 25·m* (tangential_damping_rate) and
// Coulomb μ = 0.4, density 2600 kg/m³, dt = 2e-6 s, no gravity, from rest, Verlet skin
// 0.0002 m. Left different from LAMMPS' law, small for throughput: the normal force is cut
// at zero (LAMMPS lets the dashpot pull), the stored spring is rotated with the pair and
// keeps its magnitude (LAMMPS projects it on the new tangent plane), and at sliding the
// spring is reset to the capped force including the dashpot (LAMMPS: excluding it).
//
//   bench_md_peers --packing FILE [--steps 2000] [--tile K] [--threads N]
//                  [--threaded-pairs N] [--flush-cache MIB]
//
// --tile K replicates the periodic packing K×K×K (8000 K³ spheres for the shared scene).
// --threads N sets the OpenMP thread count (the results do not depend on it);
// --threaded-pairs N the list size from which the pair loop uses them.
// --flush-cache MIB runs the steps one run() call each and writes MIB MiB between the calls,
// outside the timing (0: no writes), to compare a state kept in the caches with one evicted.
// Prints, in run-peers.sh's format,
//   forcechain    1.234 s   12.97 M particle-steps/s
// and a line "# ..." with the counts and the kinetic energies for a cross-check of the law.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "dem/md_integrator.h"

namespace {

using namespace forcechain;
using namespace forcechain::dem;

struct Options {
  std::string packing;
  long steps = 2000;
  int tile = 1;
  int threads = 1;
  long threaded_pairs = -1;  // ≥ 0: MdParameters::threaded_pairs
  long flush_mib = -1;       // ≥ 0: one step per run() call, this many MiB written between calls
};

[[noreturn]] void usage(const std::string& message) {
  std::cerr << "bench_md_peers: " << message
            << "\nusage: bench_md_peers --packing FILE [--steps 2000] [--tile K] [--threads N]\n   "
               "                   [--threaded-pairs N] [--flush-cache MIB]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    if (a + 1 >= argc) usage(key + " needs a value");
    const std::string value = argv[++a];
    if (key == "--packing")
      o.packing = value;
    else if (key == "--steps")
      o.steps = std::stol(value);
    else if (key == "--tile")
      o.tile = std::stoi(value);
    else if (key == "--threads")
      o.threads = std::stoi(value);
    else if (key == "--threaded-pairs")
      o.threaded_pairs = std::stol(value);
    else if (key == "--flush-cache")
      o.flush_mib = std::stol(value);
    else
      usage("unknown option " + key);
  }
  if (o.packing.empty()) usage("--packing is required");
  if (o.steps < 1 || o.tile < 1 || o.threads < 1) usage("steps, tile and threads must be ≥ 1");
  return o;
}

/// The CSV of the peers: "# x y z r (m); periodic cube [0,L]^3", then one sphere a line.
struct Spheres {
  double side = 0;
  std::vector<Vec<3>> center;
  std::vector<double> radius;
};

Spheres read_packing(const std::string& path) {
  std::ifstream in(path);
  if (!in) usage("cannot read " + path);
  Spheres s;
  std::string line;
  std::getline(in, line);
  const auto at = line.find("[0,");
  if (at == std::string::npos) usage(path + ": header has no \"[0,L]\"");
  s.side = std::stod(line.substr(at + 3));
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    Vec<3> x;
    double r;
    row >> x[0] >> x[1] >> x[2] >> r;
    if (!row) usage(path + ": bad line \"" + line + "\"");
    s.center.push_back(x);
    s.radius.push_back(r);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  omp_set_num_threads(o.threads);
  const Spheres packing = read_packing(o.packing);

  Material grain;
  grain.name = "peer grain";
  grain.density = 2600;
  grain.normal_stiffness = 1e4;
  grain.tangential_stiffness_ratio = 2.0 / 7.0;
  grain.friction = 0.4;
  grain.rolling_friction = 0;
  MaterialTable materials;
  materials.add(grain);

  const int k = o.tile;
  const double side = packing.side;
  Box<3> box;
  box.min = Vec<3>::Zero();
  box.max = Vec<3>::Constant(k * side);
  box.periodic = {true, true, true};
  ParticleState<3> particles;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      for (int c = 0; c < k; ++c)
        for (std::size_t i = 0; i < packing.center.size(); ++i) {
          const double r = packing.radius[i];
          const double m = particle_mass<3>(grain.density, r);
          particles.add(packing.center[i] + side * Vec<3>(a, b, c), r, m,
                        particle_inertia<3>(m, r));
        }
  const long n = static_cast<long>(particles.size());

  MdParameters<3> parameters;
  parameters.normal_law = NormalLawKind::linear;
  parameters.time_step = 2e-6;
  parameters.allow_large_time_step = true;  // c = 0.17 √(m_min/k_n), as the peers run it
  parameters.skin = 2e-4;
  parameters.normal_damping_rate = 50;
  parameters.tangential_damping_rate = 25;
  if (o.threaded_pairs >= 0) parameters.threaded_pairs = static_cast<std::size_t>(o.threaded_pairs);

  MdSystem<3> system(std::move(particles), box, {}, materials, parameters);
  const std::size_t pairs0 = system.neighbour_list().size();
  // Timed as LAMMPS' loop; the kinetic energy at mid-run (LAMMPS' thermo every 1000 steps)
  // is read between the halves.
  const long half = o.steps / 2;
  if (o.flush_mib >= 0) {
    // The cache-residency check (bench/README): the same steps one run() call each, the
    // caches evicted between calls by writing a buffer larger than them (outside the timing).
    std::vector<char> buffer(static_cast<std::size_t>(o.flush_mib) << 20);
    double seconds = 0;
    for (long step = 0; step < o.steps; ++step) {
      for (std::size_t b = 0; b < buffer.size(); b += 64) buffer[b] = static_cast<char>(step);
      const auto start = std::chrono::steady_clock::now();
      system.run(1);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    std::printf(
        "%-10s %8.3f s  %6.2f M particle-steps/s (one step a call, %ld MiB written "
        "between calls)\n",
        "forcechain", seconds, o.steps * double(n) / seconds / 1e6, o.flush_mib);
    return 0;
  }
  auto start = std::chrono::steady_clock::now();
  system.run(half);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double mid_energy = system.translational_kinetic_energy();
  start = std::chrono::steady_clock::now();
  system.run(o.steps - half);
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("%-10s %8.3f s  %6.2f M particle-steps/s\n", "forcechain", seconds,
              o.steps * double(n) / seconds / 1e6);
  std::printf(
      "# N %ld steps %ld threads %d tile %d pairs %zu (at start %zu) contacts %zu "
      "list builds %zu translational KE %.6e J at step %ld, %.9e J at the end, rotational KE "
      "%.9e J\n",
      n, o.steps, o.threads, k, system.neighbour_list().size(), pairs0, system.contacts().size(),
      system.neighbour_list().builds(), mid_energy, half, system.translational_kinetic_energy(),
      system.rotational_kinetic_energy());
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_md_peers: " << e.what() << "\n";
  return 1;
}
