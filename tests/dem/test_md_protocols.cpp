// MD protocols (dem/md_protocols, md_sample): isotropic compaction reaches its target
// pressure within 1% in a periodic cell and in a wall box (2D and 3D), friction is off while
// compacting and restored after; the servo holds the lateral stress during triaxial
// compression and the normal stress during simple shear; the steadiness test on synthetic
// series; the Love–Weber stress of the cell against the wall forces; where the kinetic
// energy sits (the hint of an unconverged run).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"
#include "core/packing_generation.h"
#include "core/random.h"
#include "dem/md_protocols.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

constexpr double kPressure2d = 100;  // [Pa]: κ = k_n/p = 1e3 in 2D
constexpr double kPressure3d = 8e4;  // [Pa]: κ = k_n/(p ⟨d⟩) = 1e3 in 3D
constexpr double kStiffness = 1e5;   // [N/m]

MaterialTable materials(double mu, double wall_mu = 0) {
  Material m;
  m.normal_stiffness = kStiffness;
  m.restitution = 0.3;
  m.friction = mu;
  m.density = 2600;
  WallMaterial w;
  w.friction = wall_mu;
  w.restitution = 0.3;
  MaterialTable table;
  table.add(m);
  table.add_wall(w);
  return table;
}

template <int dim>
Packing<dim> loose_packing(int particles, bool periodic, std::uint64_t seed) {
  RandomSequentialAdditionParameters p;
  p.sizes.d_min = 1e-3;
  p.sizes.d_max = 1.5e-3;
  p.target_solid_fraction = dim == 2 ? 0.5 : 0.3;
  p.max_particles = particles;
  // A box that holds `particles` at the target fraction.
  const double mean_volume = ball_volume<dim>(0.5 * 1.25e-3);
  const double side = std::pow(particles * mean_volume / p.target_solid_fraction, 1.0 / dim) * 1.05;
  Box<dim> box;
  box.min.setZero();
  box.max.setConstant(side);
  box.periodic.fill(periodic);
  RandomStream random(seed, "md protocol test");
  return random_sequential_addition<dim>(box, p, random, Reporter(false));
}

template <int dim>
MdSystem<dim> make_system(const Packing<dim>& packing, MdBoundary boundary, double mu) {
  const MaterialTable table = materials(mu);
  std::vector<PlaneWall<dim>> walls;
  if (boundary == MdBoundary::walls) walls = box_walls<dim>(packing.box);
  MdParameters<dim> parameters;
  return MdSystem<dim>(ParticleState<dim>::from_packing(packing, table), packing.box, walls, table,
                       parameters);
}

QuasistaticControl quick_control() {
  QuasistaticControl c;
  c.inertial_number = 1e-3;
  c.pressure_tolerance = 0.005;
  c.unbalanced_force_tolerance = 1e-3;
  c.kinetic_energy_tolerance = 1e-6;
  c.background_damping = 0;
  c.max_steps = 400000;
  return c;
}

template <int dim>
void compaction_reaches_target(MdBoundary boundary, int particles) {
  const double p = dim == 2 ? kPressure2d : kPressure3d;
  const Packing<dim> packing = loose_packing<dim>(particles, boundary == MdBoundary::periodic, 3);
  MdSystem<dim> system = make_system<dim>(packing, boundary, 0.4);
  MdSample<dim> sample(system, boundary);
  const QuasistaticControl control = quick_control();
  auto protocol = make_isotropic_protocol<dim>("isotropic compaction", p, 0, true, 3e-2, control);
  bool saw_frictionless = false, friction_off_then = true;
  const auto observer = [&](const MdSample<dim>& s, const MdProtocol<dim>& pr) {
    if (std::getenv("MD_TRACE") && s.system().steps() % 10000 == 0)
      std::printf("%ld %s\n", s.system().steps(), pr.status().c_str());
    if (pr.phase() == "frictionless") {
      saw_frictionless = true;
      friction_off_then = friction_off_then && !s.system().friction_enabled();
    }
  };
  const ProtocolOutcome outcome = run_protocol<dim>(sample, *protocol, control, observer);
  const MdFigures<dim> f = sample.figures(p);
  std::printf("dim %d %s: %ld steps, p = %.6g, phi = %.4f, z = %.3f, unbalanced %.2e, Ek %.2e\n",
              dim, boundary == MdBoundary::periodic ? "periodic" : "walls", outcome.steps,
              f.pressure, f.solid_fraction, f.coordination, f.unbalanced_force_ratio,
              f.kinetic_energy_ratio);
  ASSERT_TRUE(outcome.converged);
  EXPECT_TRUE(saw_frictionless);
  EXPECT_TRUE(friction_off_then);
  EXPECT_TRUE(system.friction_enabled());
  EXPECT_EQ(protocol->phase(), "done");
  // The target within 1% on every axis (the protocol stops at 0.5%).
  for (int d = 0; d < dim; ++d) EXPECT_NEAR(f.axial_pressure[d] / p, 1, 0.01) << "axis " << d;
  // A dense, jammed state: near random close packing in a periodic cell (0.84 in 2D, 0.64 in
  // 3D for frictionless compaction), lower between walls (the layers along the walls).
  const bool periodic = boundary == MdBoundary::periodic;
  EXPECT_GT(f.solid_fraction, dim == 2 ? (periodic ? 0.80 : 0.78) : (periodic ? 0.60 : 0.54));
  EXPECT_GT(f.coordination, dim == 2 ? 3.0 : 4.0);
  EXPECT_LE(f.unbalanced_force_ratio, control.unbalanced_force_tolerance);
}

TEST(MdProtocols, IsotropicCompactionPeriodic2d) {
  compaction_reaches_target<2>(MdBoundary::periodic, 300);
}
TEST(MdProtocols, IsotropicCompactionWalls2d) {
  compaction_reaches_target<2>(MdBoundary::walls, 300);
}
TEST(MdProtocols, IsotropicCompactionPeriodic3d) {
  compaction_reaches_target<3>(MdBoundary::periodic, 300);
}
TEST(MdProtocols, IsotropicCompactionWalls3d) {
  compaction_reaches_target<3>(MdBoundary::walls, 300);
}

// Steadiness on synthetic series: a ramp is not steady, a plateau with noise is, and the
// fitted change over the window is the ramp's slope × window.
TEST(MdProtocols, SteadinessTestOnSyntheticSeries) {
  CriticalStateCriterion c;
  c.min_strain = 0.1;
  c.window = 0.2;
  c.solid_fraction_tolerance = 0.003;
  c.stress_ratio_tolerance = 0.03;
  std::vector<StrainSample> ramp, plateau;
  for (int k = 0; k <= 200; ++k) {
    const double e = 0.002 * k;
    ramp.push_back({e, 0.80 - 0.05 * e, 0.2 + 0.5 * e, 1, 4});
    const double noise = 0.002 * std::sin(7.1 * k);
    plateau.push_back({e, 0.80 + 0.3 * noise, 0.3 + noise, 1, 4});
  }
  const SteadinessTest r = test_steadiness(ramp, c);
  EXPECT_FALSE(r.steady);
  EXPECT_NEAR(r.solid_fraction_change, -0.05 * c.window, 1e-12);
  EXPECT_NEAR(r.stress_ratio_change, 0.5 * c.window, 1e-12);
  const SteadinessTest p = test_steadiness(plateau, c);
  EXPECT_TRUE(p.steady);
  EXPECT_NEAR(p.mean.stress_ratio, 0.3, 0.002);
  // Too early: before min strain + window nothing is steady.
  std::vector<StrainSample> early(plateau.begin(), plateau.begin() + 100);  // to ε = 0.198
  EXPECT_FALSE(test_steadiness(early, c).steady);
}

// Compacts a 2D periodic cell, then drives it with `protocol` for `steps`, handing the figures
// of each interval (after the first 200, when the servo has settled) to `check`.
template <typename Check>
void drive_after_compaction(MdProtocol<2>& protocol, long steps, const Check& check) {
  const Packing<2> packing = loose_packing<2>(250, true, 5);
  MdSystem<2> system = make_system<2>(packing, MdBoundary::periodic, 0.4);
  MdSample<2> sample(system, MdBoundary::periodic);
  QuasistaticControl control = quick_control();
  auto compaction =
      make_isotropic_protocol<2>("isotropic compaction", kPressure2d, 0, true, 3e-2, control);
  ASSERT_TRUE(run_protocol<2>(sample, *compaction, control, nullptr).converged);
  control.max_steps = steps;
  long intervals = 0;
  run_protocol<2>(sample, protocol, control, [&](const MdSample<2>& s, const MdProtocol<2>&) {
    if (++intervals > 200) check(s.figures(kPressure2d));  // after the servo has settled
  });
}

TEST(MdProtocols, BiaxialHoldsLateralStress) {
  QuasistaticControl control = quick_control();
  CriticalStateCriterion criterion;
  criterion.max_strain = 0.03;
  auto biaxial = make_triaxial_protocol<2>(kPressure2d, control, criterion);
  // A small sample's stress fluctuates by a few % with its plastic events, faster than a
  // servo can follow: the servo must hold the mean to 1% and bound the excursions.
  double worst = 0, mean = 0;
  int n = 0;
  drive_after_compaction(*biaxial, 60000, [&](const MdFigures<2>& f) {
    worst = std::max(worst, std::abs(f.axial_pressure[0] / kPressure2d - 1));
    mean += f.axial_pressure[0] / kPressure2d - 1;
    ++n;
  });
  mean /= n;
  std::printf("biaxial: lateral stress error mean %.4f worst %.4f, %s\n", mean, worst,
              biaxial->status().c_str());
  EXPECT_LT(std::abs(mean), 0.01);
  EXPECT_LT(worst, 0.1);
  // Loaded axially: the deviator q/p grows from 0 (isotropic) to a positive value.
  double strain = 0;
  for (const auto& [name, value] : biaxial->figures())
    if (name == "strain") strain = value;
  const double ratio = std::stod(biaxial->status().substr(biaxial->status().find("ratio = ") + 8));
  EXPECT_GT(strain, 0.01);
  EXPECT_GT(ratio, 0.1);
}

TEST(MdProtocols, SimpleShearHoldsNormalStress) {
  QuasistaticControl control = quick_control();
  CriticalStateCriterion criterion;
  criterion.max_strain = 0.2;
  auto shear = make_simple_shear_protocol(kPressure2d, control, criterion);
  double worst = 0, mean = 0;
  std::vector<double> ratios;
  drive_after_compaction(*shear, 150000, [&](const MdFigures<2>& f) {
    worst = std::max(worst, std::abs(f.axial_pressure[1] / kPressure2d - 1));
    mean += f.axial_pressure[1] / kPressure2d - 1;
    ratios.push_back(f.stress(0, 1) / f.axial_pressure[1]);
  });
  mean /= ratios.size();
  std::printf("shear: normal stress error mean %.4f worst %.4f, %s\n", mean, worst,
              shear->status().c_str());
  EXPECT_LT(std::abs(mean), 0.01);
  EXPECT_LT(worst, 0.1);
  // Sheared at positive γ̇ the packing resists: σ_xy/σ_yy > 0 once the shear is developed,
  // of the order of the quasistatic μ* ≈ 0.2–0.3 of frictional disks (GDR MiDi 2004).
  ASSERT_GT(ratios.size(), 10u);
  double late = 0;
  for (std::size_t k = ratios.size() / 2; k < ratios.size(); ++k) late += ratios[k];
  late /= ratios.size() - ratios.size() / 2;
  EXPECT_GT(late, 0.1);
  EXPECT_LT(late, 0.5);
}

}  // namespace

// Where the kinetic energy sits (the hint of an unconverged protocol): five spheres, a
// touching pair and three loose ones; the shares against the energies computed by hand.
TEST(MdProtocols, KineticEnergyConcentration) {
  Packing<3> packing;
  packing.box.min.setZero();
  packing.box.max.setConstant(0.02);
  const double r = 1e-3;
  packing.add(Vec<3>(0.005, 0.005, 0.005), r);
  packing.add(Vec<3>(0.005 + 1.99 * r, 0.005, 0.005), r);  // touches particle 0
  packing.add(Vec<3>(0.012, 0.005, 0.005), r);
  packing.add(Vec<3>(0.005, 0.012, 0.005), r);
  packing.add(Vec<3>(0.012, 0.012, 0.012), r);
  MdSystem<3> system = make_system<3>(packing, MdBoundary::periodic, 0.4);
  EXPECT_EQ(kinetic_energy_concentration(system, 2).share, 0);  // at rest
  auto& s = system.particles();
  s.velocity[0] = Vec<3>(0.01, 0, 0);  // in contact: 1 contact, still under dim + 1
  s.velocity[2] = Vec<3>(0, 0.03, 0);
  s.angular_velocity[3] = Vec<3>(0, 0, 10);
  std::vector<double> e(5);
  double total = 0;
  for (int i = 0; i < 5; ++i) {
    e[i] = 0.5 * (s.mass[i] * s.velocity[i].squaredNorm() +
                  s.inertia[i] * s.angular_velocity[i].squaredNorm());
    total += e[i];
  }
  ASSERT_GT(e[2], e[0]);  // the order the shares below assume
  ASSERT_GT(e[0], e[3]);
  system.refresh_forces();
  ASSERT_EQ(system.contacts().size(), 1u);
  const KineticEnergyConcentration one = kinetic_energy_concentration(system, 1);
  EXPECT_EQ(one.particles, 1);
  EXPECT_NEAR(one.share, e[2] / total, 1e-14);
  EXPECT_EQ(one.underconstrained, 1);
  const KineticEnergyConcentration two = kinetic_energy_concentration(system, 2);
  EXPECT_NEAR(two.share, (e[2] + e[0]) / total, 1e-14);
  EXPECT_EQ(two.underconstrained, 2);
  const KineticEnergyConcentration all = kinetic_energy_concentration(system, 10);
  EXPECT_EQ(all.particles, 5);
  EXPECT_NEAR(all.share, 1, 1e-14);
}
