// MD boundaries and checks: a particle resting on a wall under gravity, a pair across a
// periodic boundary against the same pair inside, contact history kept across neighbour-list
// rebuilds, the time step check and the NaN check; platen particles clamped to walls.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "dem/md_integrator.h"
#include "dem/md_sample.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

MaterialTable one_material(double k, double e, double mu) {
  Material material;
  material.normal_stiffness = k;
  material.restitution = e;
  material.friction = mu;
  material.density = 2500;
  WallMaterial wall;
  wall.restitution = e;
  wall.friction = mu;
  MaterialTable table;
  table.add(material);
  table.add_wall(wall);
  return table;
}

template <int dim>
void particle_rests_on_wall_with_weight() {
  const double k = 1e5, r = 0.01, g = 9.81;
  const MaterialTable table = one_material(k, 0.5, 0.4);
  Packing<dim> packing;
  Vec<dim> c = Vec<dim>::Zero();
  c[1] = r;  // just touching the floor y = 0
  packing.box.min.setConstant(-1);
  packing.add(c, r);
  const auto state = particles_from_packing(packing, table);
  const double m = state.mass[0];
  EXPECT_NEAR(m / (2500 * ball_volume<dim>(r)), 1, 1e-14);
  MdParameters<dim> parameters;
  parameters.gravity = Vec<dim>::Zero();
  parameters.gravity[1] = -g;
  Vec<dim> up = Vec<dim>::Zero();
  up[1] = 1;
  MdSystem<dim> md(state, packing.box, {make_wall<dim>("floor", Vec<dim>::Zero(), up)}, table,
                   parameters);
  // Against a rigid wall the linear pair has k = 2 k_n (materials.h); ω = √(2k/m),
  // damping ratio ζ(0.5) = 0.215: after t the oscillation has decayed by exp(−ζ ω t).
  const double omega = std::sqrt(2 * k / m), zeta = linear_damping_ratio(0.5);
  const long steps = static_cast<long>(40 / (zeta * omega) / md.time_step());  // e^-40
  md.run(steps);
  const auto& wall = md.walls()[0];
  EXPECT_EQ(wall.contacts, 1);
  // The particle's weight on the wall: F_wall = m g (downwards), to round-off.
  EXPECT_NEAR(wall.force[1] / (-m * g), 1, 1e-9);
  EXPECT_NEAR(wall.normal_force() / (m * g), 1, 1e-9);
  for (int d = 0; d < dim; ++d)
    if (d != 1) {
      EXPECT_NEAR(wall.force[d], 0, 1e-12 * m * g);
    }
  const double overlap = r - md.particles().position[0][1];
  EXPECT_NEAR(overlap / (m * g / (2 * k)), 1, 1e-9);
  EXPECT_LT(md.unbalanced_force_ratio(), 1e-9);
  EXPECT_LT(md.kinetic_energy(), 1e-12 * m * g * overlap);
}

// A colliding pair with friction and spins (oblique impact: sliding, then sticking), its
// centre drifting fast along x; returns the force and torque histories. The initial
// positions, velocities and the time step are dyadic, so the free flight before the contact
// is exact wherever the pair sits and the pairs start their contact bit-identical.
template <int dim>
struct PairRun {
  std::vector<Vec<dim>> force0, force1;
  std::vector<AngularVec<dim>> torque0, torque1;
  std::size_t builds = 0;
  double max_tangential = 0;
};

template <int dim>
PairRun<dim> pair_run(const Box<dim>& box, const Vec<dim>& start, double skin, long steps) {
  const double k = 1e4, r = 0.5;
  const MaterialTable table = one_material(k, 0.8, 0.4);
  Vec<dim> offset = Vec<dim>::Zero(), v0 = Vec<dim>::Zero(), v1 = Vec<dim>::Zero();
  offset[0] = 1.0625;  // |offset| = 1.12 (2D), 1.124 (3D): a gap of 0.02 or 0.024
  offset[1] = 0.3125;
  v0[0] = 8.5;  // drift 8 m/s: the pair crosses x = L while in contact
  v0[1] = 0.375;
  v1[0] = 7.5;
  v1[1] = -0.25;
  if constexpr (dim == 3) {
    offset[2] = -0.1875;
    v1[2] = 0.125;
  }
  ParticleState<dim> state;
  const double m = 1;
  state.add(start, r, m, particle_inertia<dim>(m, r));
  state.add(start + offset, 1.2 * r, 2 * m, particle_inertia<dim>(2 * m, 1.2 * r));
  state.velocity[0] = v0;
  state.velocity[1] = v1;
  state.angular_velocity[0].setConstant(2);
  state.angular_velocity[1].setConstant(-1);
  MdParameters<dim> parameters;
  parameters.skin = skin;
  parameters.time_step = std::ldexp(1.0, -11);  // 4.9e-4 s: c = 0.049
  MdSystem<dim> md(state, box, {}, table, parameters);
  PairRun<dim> out;
  for (long s = 0; s < steps; ++s) {
    md.step();
    const auto& p = md.particles();
    out.force0.push_back(p.force[0]);
    out.force1.push_back(p.force[1]);
    out.torque0.push_back(p.torque[0]);
    out.torque1.push_back(p.torque[1]);
    if (!md.contacts().empty())
      out.max_tangential =
          std::max(out.max_tangential, md.contacts()[0].force.tangential_force.norm());
  }
  out.builds = md.neighbour_list().builds();
  return out;
}

/// Largest difference of forces and torques (torques divided by the radius 0.5, to compare
/// as forces) over the first `steps` steps; `scale`: the largest force.
template <int dim>
double max_difference(const PairRun<dim>& a, const PairRun<dim>& b, double* scale,
                      std::size_t steps = std::size_t(-1)) {
  double diff = 0;
  *scale = 0;
  for (std::size_t s = 0; s < std::min(steps, a.force0.size()); ++s) {
    diff = std::max({diff, (a.force0[s] - b.force0[s]).norm(), (a.force1[s] - b.force1[s]).norm(),
                     (a.torque0[s] - b.torque0[s]).norm() / 0.5,
                     (a.torque1[s] - b.torque1[s]).norm() / 0.5});
    *scale = std::max(*scale, a.force0[s].norm());
  }
  return diff;
}

template <int dim>
void periodic_pair_matches_inside_pair() {
  Box<dim> box;
  box.min.setZero();
  box.max.setConstant(10);
  box.periodic.fill(true);
  // Touch after ~15 (2D) or ~45 (3D) steps, the collision lasts ~55 steps
  // (t_c = π√(m*/k)), in which the pair moves by ~0.2 and the list is rebuilt every ~12.
  const long steps = 200;
  Vec<dim> inside = Vec<dim>::Constant(5), across = Vec<dim>::Constant(5);
  inside[0] = 3.0;
  // Particle 1 starts beyond x = 10 (wrapped at the first build); particle 0 crosses
  // x = 10 in the middle of the collision and is wrapped at a rebuild while in contact.
  across[0] = dim == 2 ? 9.875 : 9.75;
  const PairRun<dim> a = pair_run<dim>(box, inside, 0, steps);
  const PairRun<dim> b = pair_run<dim>(box, across, 0, steps);
  EXPECT_GT(a.max_tangential, 0);
  EXPECT_GT(b.builds, 4u);
  // Dyadic starts make the free flights exact; in contact the positions near x = 10 round
  // 4× coarser than near x = 3 (ulp 1.8e-15 against 4.4e-16), ~k·ulp = 2e-11 N per step on
  // forces of ~86 N: measured 4.7e-13 (2D) and 2.0e-13 (3D) of the force scale.
  double scale = 0;
  const double diff = max_difference(a, b, &scale);
  EXPECT_GT(scale, 50.0);
  EXPECT_LT(diff, 1e-12 * scale) << "max difference " << diff << " for forces up to " << scale;
}

template <int dim>
void history_survives_neighbour_list_rebuilds() {
  Box<dim> box;  // walls-free, non-periodic
  const Vec<dim> start = Vec<dim>::Constant(5);
  const PairRun<dim> few = pair_run<dim>(box, start, 8.0, 300);
  const PairRun<dim> many = pair_run<dim>(box, start, 0.005, 300);
  EXPECT_LE(few.builds, 1u);
  EXPECT_GT(many.builds, 100u);
  double scale = 0;
  const double diff = max_difference(few, many, &scale);
  EXPECT_GT(few.max_tangential, 0.01 * scale);  // the history matters
  EXPECT_LT(diff, 1e-12 * scale) << "max difference " << diff;
}

template <int dim>
MdSystem<dim> small_system(double dt, bool allow) {
  const MaterialTable table = one_material(1e4, 0.9, 0.4);
  ParticleState<dim> state;
  for (int i = 0; i < 4; ++i) state.add(Vec<dim>::Constant(1.1 * i), 0.5, 1.0, 0.1);
  MdParameters<dim> parameters;
  parameters.time_step = dt;
  parameters.allow_large_time_step = allow;
  return MdSystem<dim>(state, Box<dim>(), {}, table, parameters);
}

template <int dim>
void large_time_step_is_input_error() {
  // m_min = 1, k_n,max = 1e4: √(m/k) = 0.01 s; dt = 0.002 is c = 0.2 > 0.1.
  try {
    small_system<dim>(0.002, false);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("c = 0.2"), std::string::npos) << message;
    EXPECT_NE(message.find("k_n,max = 10000"), std::string::npos) << message;
    EXPECT_NE(message.find("m_min = 1 kg"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(small_system<dim>(0.002, true));
  EXPECT_NO_THROW(small_system<dim>(0.001, false));
  const MdSystem<dim> automatic = small_system<dim>(0, false);
  EXPECT_NEAR(automatic.time_step() / (0.05 * 0.01), 1, 1e-12);
}

template <int dim>
void nan_is_numerical_error_naming_particle() {
  MdSystem<dim> md = small_system<dim>(0, false);
  md.run(3);
  md.particles().velocity[2][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    md.step();
    ADD_FAILURE() << "no NumericalError";
  } catch (const NumericalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("step 4"), std::string::npos) << message;
    EXPECT_NE(message.find("particle 2 "), std::string::npos) << message;
  }
  MdSystem<dim> md2 = small_system<dim>(0, false);
  md2.particles().angular_velocity[1][0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(md2.step(), NumericalError);
}

template <int dim>
void contact_network_reports_the_pair() {
  // Two particles overlapping by δ across the periodic face x = 0, at rest: f_n = k δ.
  const double k = 1e4, r = 0.5, delta = 0.01;
  const MaterialTable table = one_material(k, 0.9, 0.4);
  Box<dim> box;
  box.min.setZero();
  box.max.setConstant(4);
  box.periodic.fill(true);
  ParticleState<dim> state;
  Vec<dim> xi = Vec<dim>::Constant(2), xj = Vec<dim>::Constant(2);
  xi[0] = 0.2;
  xj[0] = 0.2 - (2 * r - delta) + 4;  // the image of j at x − 4 touches i from −x
  state.add(xi, r, 1.0, 0.1);
  state.add(xj, r, 1.0, 0.1);
  state.angular_velocity[0].setConstant(3);
  MdSystem<dim> md(state, box, {}, table, MdParameters<dim>());
  const ContactNetwork<dim> network = md.contact_network();
  ASSERT_EQ(network.size(), 1u);
  EXPECT_EQ(network.method, "md");
  EXPECT_EQ(network.kind[0], ContactKind::contact);
  EXPECT_EQ(network.pairs[0][0], 0);
  EXPECT_EQ(network.pairs[0][1], 1);
  Vec<dim> n = Vec<dim>::Zero();
  n[0] = -1;  // from i to the image of j
  EXPECT_NEAR((network.normal[0] - n).norm(), 0, 1e-14);
  EXPECT_NEAR((network.branch[0] - (2 * r - delta) * n).norm(), 0, 1e-14);
  EXPECT_NEAR((network.point[0] - (xi + (r - delta / 2) * n)).norm(), 0, 1e-14);
  EXPECT_NEAR(network.normal_force[0] / (k * delta), 1, 1e-10);
  EXPECT_NEAR(network.tangential_force[0].norm(), 0, 1e-12);  // no history at the start
  // Each particle carries exactly its one contact force: the ratio is 1.
  EXPECT_NEAR(md.unbalanced_force_ratio(), 1, 1e-12);
  EXPECT_NEAR(md.rotational_kinetic_energy(), 0.5 * 0.1 * 9 * angular_dim<dim>, 1e-12);
  EXPECT_NEAR(md.elastic_energy(), 0.5 * k * delta * delta, 1e-12);
}

// Platen particles (ParticleState::clamp): a column of three equal particles, the bottom one
// clamped to the bottom wall and the top one to the top wall, both walls through their
// centres. The top wall moves down by δ and stops; at rest the two contacts are springs in
// series: each carries k δ/2, which both walls take through their clamped particles (no wall
// contact: they straddle the walls), the top particle has moved with its wall exactly, the
// middle one by δ/2, nothing rotates, and the stress moment is the two contacts' f ⊗ b.
template <int dim>
void clamped_column_is_springs_in_series() {
  constexpr int v = dim - 1;  // vertical: the last axis (box_walls: walls 2v, 2v + 1)
  const double k = 1e5, r = 1e-3;
  const MaterialTable table = one_material(k, 0.3, 0.4);
  Packing<dim> packing;
  packing.box.min.setZero();
  packing.box.max.setConstant(1e-2);
  packing.box.min[v] = r;
  packing.box.max[v] = 5 * r;
  Vec<dim> c = Vec<dim>::Constant(5e-3);
  for (int q = 0; q < 3; ++q) {
    c[v] = (1 + 2 * q) * r;  // touching, no overlap
    packing.add(c, r);
  }
  auto state = particles_from_packing(packing, table);
  state.clamp = {2 * v, -1, 2 * v + 1};
  MdSystem<dim> md(state, packing.box, box_walls<dim>(packing.box), table, MdParameters<dim>());
  const double kp = md.pair_model(0, 0).parameters().normal_stiffness;
  const double speed = 1e-3;
  const long moving = 100;
  md.walls()[2 * v + 1].velocity[v] = -speed;
  md.run(moving);
  md.walls()[2 * v + 1].velocity[v] = 0;
  const double delta = 5 * r - md.walls()[2 * v + 1].point[v];
  EXPECT_NEAR(delta, speed * moving * md.time_step(), 1e-15 * 5 * r * moving);  // roundings
  md.run(40000);  // ~200 periods of the column at ζ(0.3) = 0.36
  const auto& s = md.particles();
  EXPECT_NEAR(s.position[2][v] - (5 * r - delta), 0, 1e-12 * r);
  EXPECT_NEAR(s.position[0][v] - r, 0, 1e-12 * r);
  EXPECT_NEAR((s.position[1][v] - (3 * r - delta / 2)) / delta, 0, 1e-9);
  for (int q = 0; q < 3; ++q) EXPECT_EQ(s.angular_velocity[q].norm(), 0) << q;
  const double f = kp * delta / 2;
  const auto& bottom = md.walls()[2 * v];
  const auto& top = md.walls()[2 * v + 1];
  EXPECT_NEAR(bottom.normal_force() / f, 1, 1e-9);
  EXPECT_NEAR(top.normal_force() / f, 1, 1e-9);
  EXPECT_EQ(bottom.contacts, 0);
  EXPECT_EQ(top.contacts, 0);
  ASSERT_EQ(md.contacts().size(), 2u);
  for (const auto& contact : md.contacts()) EXPECT_NEAR(contact.force.normal_force / f, 1, 1e-9);
  EXPECT_NEAR(md.stress_moment()(v, v) / (-2 * f * (2 * r - delta / 2)), 1, 1e-9);
  EXPECT_LT(md.unbalanced_force_ratio(), 1e-9);
  EXPECT_EQ(md.snapshot().particles.clamp, state.clamp);
  // A clamp to a wall that does not exist is an input error.
  state.clamp[1] = 2 * dim;
  EXPECT_THROW(
      MdSystem<dim>(state, packing.box, box_walls<dim>(packing.box), table, MdParameters<dim>()),
      InputError);
}

}  // namespace

TEST(MdWall, ClampedColumnIsSpringsInSeries2D) { clamped_column_is_springs_in_series<2>(); }
TEST(MdWall, ClampedColumnIsSpringsInSeries3D) { clamped_column_is_springs_in_series<3>(); }
TEST(MdWall, ParticleRestsOnWallWithItsWeight2D) { particle_rests_on_wall_with_weight<2>(); }
TEST(MdWall, ParticleRestsOnWallWithItsWeight3D) { particle_rests_on_wall_with_weight<3>(); }
TEST(MdPeriodic, PairAcrossBoundaryMatchesPairInside2D) { periodic_pair_matches_inside_pair<2>(); }
TEST(MdPeriodic, PairAcrossBoundaryMatchesPairInside3D) { periodic_pair_matches_inside_pair<3>(); }
TEST(MdHistory, TangentialHistorySurvivesRebuilds2D) {
  history_survives_neighbour_list_rebuilds<2>();
}
TEST(MdHistory, TangentialHistorySurvivesRebuilds3D) {
  history_survives_neighbour_list_rebuilds<3>();
}
TEST(MdChecks, LargeTimeStepIsInputError2D) { large_time_step_is_input_error<2>(); }
TEST(MdChecks, LargeTimeStepIsInputError3D) { large_time_step_is_input_error<3>(); }
TEST(MdChecks, NanIsNumericalErrorNamingParticle2D) { nan_is_numerical_error_naming_particle<2>(); }
TEST(MdChecks, NanIsNumericalErrorNamingParticle3D) { nan_is_numerical_error_naming_particle<3>(); }
TEST(MdNetwork, ContactNetworkReportsThePair2D) { contact_network_reports_the_pair<2>(); }
TEST(MdNetwork, ContactNetworkReportsThePair3D) { contact_network_reports_the_pair<3>(); }
