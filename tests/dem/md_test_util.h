#pragma once
// Small fixtures shared by the MD interaction tests (bonds, capillary bridges).
#include <gtest/gtest.h>

#include <vector>

#include "core/errors.h"
#include "core/vec.h"
#include "dem/materials.h"
#include "dem/md_integrator.h"

namespace forcechain::dem::test_util {

/// One particle material with the linear law's k_n, restitution, friction and density.
inline MaterialTable one_material(double k, double e, double mu, double density) {
  Material material;
  material.normal_stiffness = k;
  material.restitution = e;
  material.friction = mu;
  material.density = density;
  MaterialTable table;
  table.add(material);
  return table;
}

/// A unit direction off the axes.
template <int dim>
Vec<dim> oblique() {
  if constexpr (dim == 2)
    return Vec<2>(0.6, 0.8);
  else
    return Vec<3>(0.48, 0.6, 0.64);
}

/// Two runs that must be the same bit for bit: positions, velocities, angular velocities,
/// the stress moment and the state of every interaction.
template <int dim>
void expect_same_run(const MdSystem<dim>& a, const MdSystem<dim>& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t p = 0; p < pa.size(); ++p) {
    ASSERT_EQ(pa.position[p], pb.position[p]) << p;
    ASSERT_EQ(pa.velocity[p], pb.velocity[p]) << p;
    ASSERT_EQ(pa.angular_velocity[p], pb.angular_velocity[p]) << p;
  }
  ASSERT_EQ(a.interactions().size(), b.interactions().size());
  for (std::size_t k = 0; k < a.interactions().size(); ++k)
    EXPECT_EQ(a.interactions()[k]->state(), b.interactions()[k]->state()) << k;
  EXPECT_EQ(a.stress_moment(), b.stress_moment());
}

/// set_state(state()) is exact; a state one value short is an InputError.
template <int dim>
void expect_exact_state_round_trip(MdInteraction<dim>& x) {
  const std::vector<double> state = x.state();
  x.set_state(state);
  EXPECT_EQ(x.state(), state);
  EXPECT_THROW(x.set_state(std::vector<double>(state.begin(), state.end() - 1)), InputError);
}

}  // namespace forcechain::dem::test_util
