// Two-particle normal collision through the full MD integrator (MdSystem: neighbour list,
// ContactModel from the material table, velocity Verlet), against the closed forms of the
// linear spring-dashpot that tests/dem/test_normal_laws.cpp checks the bare law against.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/md_integrator.h"
#include "linear_collision_reference.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

struct Measured {
  double contact_time = 0, restitution = 0;
};

template <int dim>
Measured collide(double k, double e, double ri, double rj, double mi, double mj, double v,
                 double dt) {
  Material material;
  material.normal_stiffness = k;
  material.restitution = e;  // one material: the pair keeps k and e (materials.h rules)
  material.friction = 0;
  MaterialTable table;
  table.add(material);
  Vec<dim> u = Vec<dim>::LinSpaced(1.0, double(dim));  // oblique direction, as that test
  u.normalize();
  ParticleState<dim> state;
  state.add(Vec<dim>::Zero(), ri, mi, particle_inertia<dim>(mi, ri));
  state.add((ri + rj + 5 * v * dt) * u, rj, mj, particle_inertia<dim>(mj, rj));
  state.velocity[0] = 0.6 * v * u;
  state.velocity[1] = -0.4 * v * u;
  MdParameters<dim> parameters;
  parameters.time_step = dt;
  MdSystem<dim> md(state, Box<dim>(), {}, table, parameters);

  Measured out;
  long first = -1, last = -1;
  for (long step = 0; step < 10000000; ++step) {
    md.step();
    const bool loaded = !md.contacts().empty() && md.contacts()[0].force.normal_force > 0;
    if (loaded && first < 0) first = md.steps();
    if (!loaded && first >= 0) {
      last = md.steps();
      break;
    }
  }
  // Force zero from `last` on: the velocities no longer change; step on until apart.
  while (!md.contacts().empty()) md.step();
  EXPECT_EQ(md.particles().force[0].norm(), 0.0);
  // The load starts within a step after first touch and ends within a step of f_n = 0.
  out.contact_time = (last - first) * dt;
  const auto& s = md.particles();
  out.restitution = (s.velocity[1] - s.velocity[0]).dot(u) / v;
  return out;
}

template <int dim>
void linear_collision_matches_cut_law_closed_form() {
  // The collision of test_normal_laws.cpp.
  const test_reference::LinearCollision ref;
  const auto& [k, e, ri, rj, mi, mj, v, m, law, beta, omega, tc, dt] = ref;
  const Measured c = collide<dim>(k, e, ri, rj, mi, mj, v, dt);
  // The law is cut at f_n = 0 (no tension): compare with the cut-law closed form. Tolerance
  // 1e-3 as in that test; counting whole steps costs ≤ 2 dt = 1e-4 t_c.
  const double tf = ref.cut_contact_time(), ef = ref.cut_restitution();
  EXPECT_NEAR(c.contact_time / tf, 1, 1e-3);
  EXPECT_NEAR(c.restitution / ef, 1, 1e-3);
  EXPECT_GT(c.restitution, e);
  EXPECT_LT(c.restitution / e - 1, 3e-3);

  // Elastic: e = 1 exactly, t_c = π√(m*/k).
  const Measured el = collide<dim>(k, 1, ri, rj, mi, mj, v, dt);
  EXPECT_NEAR(el.restitution, 1, 1e-6);
  EXPECT_NEAR(el.contact_time / (M_PI * std::sqrt(m / k)), 1, 1e-3);
}

}  // namespace

TEST(MdCollision, LinearRestitutionAndContactTimeMatchCutLaw2D) {
  linear_collision_matches_cut_law_closed_form<2>();
}
TEST(MdCollision, LinearRestitutionAndContactTimeMatchCutLaw3D) {
  linear_collision_matches_cut_law_closed_form<3>();
}
