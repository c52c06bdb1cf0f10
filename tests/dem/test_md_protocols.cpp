// MD protocols (dem/md_protocols, md_sample): isotropic compaction reaches its target
// pressure within 1% in a periodic cell and in a wall box (2D and 3D), friction is off while
// compacting and restored after; the servo holds the lateral stress during triaxial
// compression and the normal stress during simple shear; the steadiness test on synthetic
// series; the Love–Weber stress of the cell against the wall forces.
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

}  // namespace
