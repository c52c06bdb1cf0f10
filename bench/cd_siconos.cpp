// forcechain's nonlinear Gauss–Seidel (dem/cd_gauss_seidel.h) against Siconos 4.4's fc3d_nsgs
// on one contact-dynamics step of the peers' jammed packing (../shared/bench/peers/: 8000
// spheres, d from 1 to 2 mm, periodic cube of side L): x and y periodic, a floor at z = 0,
// every pair and floor contact with gap ≤ 0, one step of gravity from rest (free velocity
// g dt, g = 9.81 m/s², dt = 1e-4 s), μ = 0.4, density 2600 kg/m³. The same problem (W, q, μ),
// the same contact order, the same start (r = 0) for both, in the same run.
//
//   bench_cd_siconos --packing FILE [--warmup 1000] [--sweeps 500] [--reps 3]
//                    [--tolerance 1e-4] [--max-sweeps 20000] [--no-convergence]
//
// 1. Throughput: --sweeps sweeps of each from the impulses that --warmup sweeps of ours left
//    (so that the contacts are loaded as in most of a solve: from r = 0 the first sweeps
//    find most contacts open, q_n = 0, and cost little), with no convergence test that
//    costs a product W r (ours measures Quad and Maxm in the sweep; Siconos its light error
//    ‖Δr‖/‖r‖, also in the sweep, with tolerance 0), alternating --reps times: contacts ×
//    sweeps per second, medians, and their ratio. Ours both with the ball-shaped blocks'
//    closed-form slide and with the general 3D local solver.
// 2. Convergence: each from r = 0 until the natural-map error (Siconos' fc3d_compute_error;
//    ours natural_map_error, the same function: both printed for both results) is below
//    --tolerance, checked after every sweep (Siconos' FULL error evaluation): sweeps, time;
//    and ours to the same tolerance on Quad, then on Maxm (LMGC90's criteria).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "bench/bench_timing.h"
#include "core/errors.h"
#include "core/packing.h"
#include "dem/cd_delassus.h"
#include "dem/cd_gauss_seidel.h"
#include "io/packing_import.h"
#include "tests/dem/siconos_oracle.h"

namespace {

using namespace forcechain;
using namespace forcechain::dem;
using forcechain::bench::median;
using forcechain::bench::seconds_since;

struct Options {
  std::string packing;
  int warmup = 1000, sweeps = 500, reps = 3, max_sweeps = 20000;
  double tolerance = 1e-4;
  bool convergence = true;
};

[[noreturn]] void usage(const std::string& message) {
  std::cerr << "bench_cd_siconos: " << message
            << "\nusage: bench_cd_siconos --packing FILE [--warmup 1000] [--sweeps 500] "
               "[--reps 3] [--tolerance 1e-4] [--max-sweeps 20000] [--no-convergence]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    if (key == "--no-convergence") {
      o.convergence = false;
      continue;
    }
    if (a + 1 >= argc) usage(key + " needs a value");
    const std::string value = argv[++a];
    if (key == "--packing")
      o.packing = value;
    else if (key == "--warmup")
      o.warmup = std::stoi(value);
    else if (key == "--sweeps")
      o.sweeps = std::stoi(value);
    else if (key == "--reps")
      o.reps = std::stoi(value);
    else if (key == "--tolerance")
      o.tolerance = std::stod(value);
    else if (key == "--max-sweeps")
      o.max_sweeps = std::stoi(value);
    else
      usage("unknown option " + key);
  }
  if (o.packing.empty()) usage("--packing is required");
  if (o.warmup < 1 || o.sweeps < 1 || o.reps < 1 || o.max_sweeps < 1 || !(o.tolerance > 0))
    usage("warmup, sweeps, reps and max-sweeps must be >= 1, the tolerance > 0");
  return o;
}

/// The side L of the peers' cube from their header "# x y z r (m); periodic cube [0,L]^3".
double cube_side(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  if (!in || !std::getline(in, header)) usage("cannot read " + path);
  const auto at = header.find("[0,");
  if (at == std::string::npos) usage(path + ": header has no \"[0,L]\"");
  return std::stod(header.substr(at + 3));
}

struct Step {
  ContactProblem<3> problem;
  int spheres = 0, floor_contacts = 0;
};

Step gravity_step(const std::string& path) {
  const double side = cube_side(path), g = 9.81, dt = 1e-4, density = 2600;
  Box<3> box;
  box.max = Vec<3>::Constant(side);
  box.periodic = {true, true, false};
  const Packing<3> packing = io::read_packing_csv<3>(path, box);
  std::vector<BodyMobility> bodies;
  for (double r : packing.radius)
    bodies.push_back(ball_mobility<3>(density * ball_volume<3>(r), r));
  std::vector<CdContact<3>> contacts;
  for (const ParticlePair& pair : near_pairs(packing, 0.0)) {
    Vec<3> cj = packing.center[pair.j];
    for (int d = 0; d < 2; ++d)  // the image of j nearest to i across the periodic x, y
      cj(d) -= side * std::round((cj(d) - packing.center[pair.i](d)) / side);
    const Vec<3> n = (cj - packing.center[pair.i]).normalized();
    const Vec<3> point = packing.center[pair.i] + (packing.radius[pair.i] + 0.5 * pair.gap) * n;
    contacts.push_back(particle_contact<3>(pair.i, pair.j, point, n, packing.center[pair.i], cj));
  }
  Step step;
  step.spheres = static_cast<int>(packing.size());
  for (std::size_t b = 0; b < packing.size(); ++b) {
    const Vec<3>& c = packing.center[b];
    const double gap = c(2) - packing.radius[b];
    if (gap > 0) continue;
    const Vec<3> point(c(0), c(1), 0.5 * gap);
    contacts.push_back(obstacle_contact<3>(static_cast<int>(b), point, -Vec<3>::UnitZ(), c));
    ++step.floor_contacts;
  }
  step.problem.delassus = delassus_operator<3>(contacts, bodies);
  step.problem.free_velocity =
      relative_velocities<3>(contacts, std::vector<Vec<3>>(packing.size(), Vec<3>(0, 0, -g * dt)),
                             std::vector<Vec<3>>(packing.size(), Vec<3>::Zero()));
  step.problem.friction.assign(contacts.size(), 0.4);
  return step;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  const Step step = gravity_step(o.packing);
  const ContactProblem<3>& problem = step.problem;
  const int n = problem.contacts();
  std::printf(
      "# %d spheres, %d contacts (%d with the floor), %zu off-diagonal blocks of W "
      "(%.1f a row)\n",
      step.spheres, n, step.floor_contacts, problem.delassus.off_diagonal_blocks(),
      double(problem.delassus.off_diagonal_blocks()) / n);
  siconos::Problem<3> oracle(problem);

  // 1. Throughput over a fixed number of sweeps from the warmed-up impulses, alternating.
  std::vector<Vec<3>> warm;
  {
    GaussSeidelOptions g;
    g.tolerance = 0;
    g.max_sweeps = o.warmup;
    solve_gauss_seidel(problem, warm, g);
  }
  std::vector<double> ours, general, theirs;
  for (int rep = 0; rep < o.reps; ++rep) {
    for (const bool ball_shape : {true, false}) {
      GaussSeidelOptions g;
      g.tolerance = 0;
      g.max_sweeps = o.sweeps;
      g.use_ball_shape = ball_shape;
      std::vector<Vec<3>> r = warm;
      const auto start = std::chrono::steady_clock::now();
      solve_gauss_seidel(problem, r, g);
      (ball_shape ? ours : general).push_back(seconds_since(start));
    }
    const auto start = std::chrono::steady_clock::now();
    const auto nsgs =
        oracle.nsgs(siconos::flat(warm), 0.0, o.sweeps, siconos::ErrorEvaluation::light);
    theirs.push_back(seconds_since(start));
    if (nsgs.sweeps != o.sweeps) usage("Siconos stopped after " + std::to_string(nsgs.sweeps));
  }
  const double work = double(n) * o.sweeps;
  std::printf("throughput, %d sweeps after %d, medians of %d:\n", o.sweeps, o.warmup, o.reps);
  std::printf("  forcechain               %8.3f s  %7.2f M contact-sweeps/s\n", median(ours),
              work / median(ours) / 1e6);
  std::printf("  forcechain (general 3D)  %8.3f s  %7.2f M contact-sweeps/s\n", median(general),
              work / median(general) / 1e6);
  std::printf("  Siconos fc3d_nsgs        %8.3f s  %7.2f M contact-sweeps/s\n", median(theirs),
              work / median(theirs) / 1e6);
  std::printf("  ratio forcechain / Siconos per contact-sweep: %.2f (general 3D: %.2f)\n",
              median(theirs) / median(ours), median(theirs) / median(general));
  if (!o.convergence) return 0;

  // 2. To the tolerance on the natural-map error, checked after every sweep.
  GaussSeidelOptions g;
  g.criterion = ConvergenceCriterion::natural_map;
  g.tolerance = o.tolerance;
  g.max_sweeps = o.max_sweeps;
  std::vector<Vec<3>> r;
  auto start = std::chrono::steady_clock::now();
  const GaussSeidelReport report = solve_gauss_seidel(problem, r, g);
  const double our_time = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const auto nsgs = oracle.nsgs({}, o.tolerance, o.max_sweeps, siconos::ErrorEvaluation::full);
  const double their_time = seconds_since(start);
  const auto their_r = siconos::blocks<3>(nsgs.reaction);
  std::printf("convergence to a natural-map error of %g (checked every sweep):\n", o.tolerance);
  std::printf(
      "  forcechain  %s in %6d sweeps, %8.3f s; error %.3e (Siconos' function: %.3e); "
      "Quad %.2e, Maxm %.2e\n",
      report.converged ? "converged" : "NOT converged", report.sweeps, our_time,
      natural_map_error(problem, r), oracle.error(siconos::flat(r)), report.quad, report.maxm);
  std::printf("  Siconos     %s in %6d sweeps, %8.3f s; error %.3e (ours: %.3e)\n",
              nsgs.info == 0 ? "converged" : "NOT converged", nsgs.sweeps, their_time,
              oracle.error(nsgs.reaction), natural_map_error(problem, their_r));
  // What LMGC90's criteria say at the same tolerance (ours only: Siconos has neither).
  for (const auto criterion : {ConvergenceCriterion::quad, ConvergenceCriterion::maxm}) {
    GaussSeidelOptions q = g;
    q.criterion = criterion;
    std::vector<Vec<3>> x;
    start = std::chrono::steady_clock::now();
    const GaussSeidelReport lmgc = solve_gauss_seidel(problem, x, q);
    std::printf("  forcechain, %s <= %g: %s in %6d sweeps, %8.3f s; natural-map error %.3e\n",
                criterion == ConvergenceCriterion::quad ? "Quad" : "Maxm", o.tolerance,
                lmgc.converged ? "converged" : "NOT converged", lmgc.sweeps, seconds_since(start),
                lmgc.natural_map_error);
  }
  double largest = 0, difference = 0;
  for (int c = 0; c < n; ++c) {
    largest = std::max(largest, their_r[c].norm());
    difference = std::max(difference, (r[c] - their_r[c]).norm());
  }
  std::printf("  max |r - r_siconos| / max |r| = %.2e; time per sweep ratio %.2f\n",
              difference / largest,
              (their_time / std::max(nsgs.sweeps, 1)) / (our_time / std::max(report.sweeps, 1)));
  return 0;
} catch (const InputError& e) {
  std::cerr << "bench_cd_siconos: " << e.what() << "\n";
  return 2;
} catch (const std::exception& e) {
  std::cerr << "bench_cd_siconos: " << e.what() << "\n";
  return 1;
}
