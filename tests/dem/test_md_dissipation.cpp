// The energy budget of a sheared MD sample (physics.md §3 laws; MdSystem's EnergyLedger): the
// work the boundaries do equals the change of kinetic and elastic energy plus what the normal
// dashpots and sliding friction dissipate,
//   W_boundary = ΔE_k + ΔE_elastic + D_damping + D_friction,
// for a 2D periodic cell sheared by Lees–Edwards, with friction (most of the work goes to
// sliding) and without (all of it to the dashpots), and for a 2D box of frictional walls
// compressed along y and stretched along x (a pure shear at constant area).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/md_protocols.h"
#include "md_test_util.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

constexpr double kPressure = 100, kStiffness = 1e5;  // κ = k_n/p = 1e3 (2D)

MaterialTable materials(double mu) { return test_util::sample_materials(kStiffness, mu, 0.4); }

Packing<2> loose_packing(int particles, bool periodic, std::uint64_t seed) {
  return test_util::loose_packing<2>(particles, periodic, seed, "md dissipation test");
}

struct Budget {
  double work = 0, kinetic = 0, elastic = 0, damping = 0, friction = 0;
  double residual() const { return work - (kinetic + elastic + damping + friction); }
};

// The sample: 200 disks compacted to kPressure (friction off, then on) in a periodic cell or a
// box of walls.
struct Sample {
  Packing<2> packing;
  MaterialTable table;
  std::vector<PlaneWall<2>> walls;
  MdSnapshot<2> compacted;
  double time_step = 0;
};

Sample compacted_sample(MdBoundary boundary, double mu) {
  Sample out;
  out.packing = loose_packing(200, boundary == MdBoundary::periodic, 7);
  out.table = materials(mu);
  if (boundary == MdBoundary::walls) out.walls = box_walls<2>(out.packing.box);
  MdSystem<2> system(particles_from_packing(out.packing, out.table), out.packing.box, out.walls,
                     out.table, MdParameters<2>());
  MdSample<2> sample(system, boundary);
  QuasistaticControl control;
  control.pressure_tolerance = 0.005;
  control.max_steps = 400000;
  auto compaction =
      make_isotropic_protocol<2>("isotropic compaction", kPressure, 0, true, 3e-2, control);
  EXPECT_TRUE(run_protocol<2>(sample, *compaction, control, nullptr).converged);
  out.compacted = system.snapshot();
  out.time_step = system.time_step();
  return out;
}

// From the compacted state, `steps` steps of dt/refine at the strain rates that `drive` sets,
// with the ledger on.
template <class Drive>
Budget sheared_budget(const Sample& start, MdBoundary boundary, int refine, long steps,
                      const Drive& drive) {
  MdParameters<2> parameters;
  parameters.time_step = start.time_step / refine;
  MdSystem<2> run(particles_from_packing(start.packing, start.table), start.packing.box,
                  start.walls, start.table, parameters);
  run.restore(start.compacted);
  MdSample<2> driven(run, boundary);
  drive(driven);
  Budget b;
  const double kinetic = run.kinetic_energy(), elastic = run.elastic_energy();
  run.start_energy_ledger();
  run.run(steps * refine);
  const EnergyLedger& ledger = run.energy_ledger();
  b.work = ledger.boundary_work;
  b.kinetic = run.kinetic_energy() - kinetic;
  b.elastic = run.elastic_energy() - elastic;
  b.damping = ledger.normal_damping;
  b.friction = ledger.friction;
  std::printf(
      "dt/%d: work %.6e, ΔE_k %.3e, ΔE_el %.3e, damping %.6e, friction %.6e, residual %.3e "
      "(%.2e of the work)\n",
      refine, b.work, b.kinetic, b.elastic, b.damping, b.friction, b.residual(),
      b.residual() / b.work);
  return b;
}

// The tolerance: velocity Verlet keeps a shadow energy, not the energy: for a contact of
// frequency ω its elastic energy is off by up to (ω dt)²/4 (harmonic oscillator: the
// conserved form is ½ v² + ½ ω² x² (1 − (ω dt)²/4)), and each contact that opens or closes
// within a step leaves an error of that order of its energy. Relative to the work that went
// through the contacts, |residual| ≤ (ω_max dt)²/4 = c²/2 (ω_max = √(k_n/m*_min), dt =
// c √(m_min/k_n), m*_min = m_min/2): 1.25e-3 at MD's default c = 0.05, and a quarter of it
// at half the step. (The dashpots' work taken with the half-step velocities the law reads,
// instead of the full-step ones, is off by ~ω dt/2 of it: 1 % of the work without friction.)
template <class Drive>
void budget_closes(MdBoundary boundary, double mu, const Drive& drive) {
  const Sample start = compacted_sample(boundary, mu);
  for (const int refine : {1, 2}) {
    const Budget b = sheared_budget(start, boundary, refine, 20000, drive);
    const double c = MdParameters<2>().time_step_factor / refine;
    EXPECT_GT(b.work, 0);
    if (mu > 0) {
      EXPECT_GT(b.friction, 0.1 * b.work);
    }
    EXPECT_GT(b.damping, 0.01 * b.work);
    EXPECT_LT(std::abs(b.residual()), c * c / 2 * b.work) << "refine " << refine;
  }
}

void shear_cell(MdSample<2>& sample) {
  sample.set_strain_rates(Vec<2>::Zero(), sample.strain_rate_for(1e-2, kPressure));
}

}  // namespace

TEST(MdDissipation, LeesEdwardsShearBudgetCloses) {
  budget_closes(MdBoundary::periodic, 0.4, shear_cell);
}

TEST(MdDissipation, FrictionlessLeesEdwardsShearBudgetCloses) {
  budget_closes(MdBoundary::periodic, 0, shear_cell);
}

TEST(MdDissipation, WallPureShearBudgetCloses) {
  budget_closes(MdBoundary::walls, 0.4, [](MdSample<2>& sample) {
    const double rate = sample.strain_rate_for(1e-2, kPressure);
    sample.set_strain_rates(Vec<2>(rate, -rate));
  });
}
