// Cohesive bonds: tension carried linearly in the opening, tangential and bending springs,
// breakage at the strengths (physics.md §3); 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/cohesive_bond.h"
#include "dem/contact_geometry.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

template <int dim>
ContactGeometry<dim> pair_at(double distance, double dt) {
  const AngularVec<dim> w = AngularVec<dim>::Zero();
  return pair_geometry<dim>(Vec<dim>::Zero(), distance * Vec<dim>::UnitX(), 1e-3, 1e-3,
                            Vec<dim>::Zero(), Vec<dim>::Zero(), w, w, 1e-5, 1e-5, dt);
}

template <int dim>
void tension_is_linear_in_the_opening() {
  const double kn = 3e4;
  const CohesiveBond bond({kn, 1e4, 1e-3, 1e-3});
  BondState<dim> state = CohesiveBond::form<dim>(pair_at<dim>(1.999e-3, 1e-6));  // δ_0 = 1 µm
  for (double opening : {-5e-7, 0.0, 1e-7, 1e-6, 5e-6, 2e-5}) {  // beyond contact too
    const BondForce<dim> f = bond.force<dim>(pair_at<dim>(1.999e-3 + opening, 1e-6), state);
    EXPECT_NEAR(f.normal_force, -kn * opening, 1e-12 * kn * 2e-5) << opening;
    EXPECT_FALSE(f.broke);
  }
}

template <int dim>
void tangential_and_bending_springs() {
  const double kt = 1e4, kb = 2e-3, dt = 1e-6;
  const CohesiveBond bond({3e4, kt, kb, 5e-4});
  ContactGeometry<dim> g = pair_at<dim>(2e-3, dt);
  BondState<dim> state = CohesiveBond::form<dim>(g);
  g.relative_velocity = 0.1 * Vec<dim>::UnitY();  // tangential slip 0.1 m/s
  if constexpr (dim == 2)
    g.relative_angular_velocity << 3.0;
  else
    g.relative_angular_velocity << 2.0, 0.0, 3.0;  // 2 about n twists, 3 bends
  BondForce<dim> f;
  for (int s = 0; s < 100; ++s) f = bond.force<dim>(g, state);
  EXPECT_NEAR(f.tangential_force(1), -kt * 0.1 * 100 * dt, 1e-15);
  if constexpr (dim == 2) {
    EXPECT_NEAR(f.moment(0), -kb * 3.0 * 100 * dt, 1e-15);
  } else {
    EXPECT_NEAR(f.moment(2), -kb * 3.0 * 100 * dt, 1e-15);
    EXPECT_NEAR(f.moment(0), -5e-4 * 2.0 * 100 * dt, 1e-15);  // twisting about n
  }
}

template <int dim>
void breaks_at_its_strength() {
  const double kn = 1e4, strength = 0.05;  // breaks at an opening of 5 µm
  const CohesiveBond bond({kn, 1e3, 0, 0}, {strength, 1.0, 1.0});
  BondState<dim> state = CohesiveBond::form<dim>(pair_at<dim>(2e-3, 1e-6));
  const double critical = strength / kn;
  BondForce<dim> f = bond.force<dim>(pair_at<dim>(2e-3 + 0.999 * critical, 1e-6), state);
  EXPECT_FALSE(f.broke);
  EXPECT_NEAR(f.normal_force, -0.999 * strength, 1e-12);
  f = bond.force<dim>(pair_at<dim>(2e-3 + 1.001 * critical, 1e-6), state);
  EXPECT_TRUE(f.broke);
  EXPECT_TRUE(state.broken);
  EXPECT_EQ(f.normal_force, 0);
  // Broken for good: closing again carries nothing (the contact laws take over).
  f = bond.force<dim>(pair_at<dim>(1.9e-3, 1e-6), state);
  EXPECT_FALSE(f.broke);
  EXPECT_EQ(f.normal_force, 0);

  // Shear strength: |f_t| = k_t · slip exceeds 1 N after 1 mm of slip.
  BondState<dim> sheared = CohesiveBond::form<dim>(pair_at<dim>(2e-3, 1e-3));
  ContactGeometry<dim> g = pair_at<dim>(2e-3, 1e-3);
  g.relative_velocity = 0.3 * Vec<dim>::UnitY();    // 0.3 mm per step
  EXPECT_FALSE(bond.force<dim>(g, sheared).broke);  // 0.3 N
  EXPECT_FALSE(bond.force<dim>(g, sheared).broke);  // 0.6 N
  EXPECT_FALSE(bond.force<dim>(g, sheared).broke);  // 0.9 N
  EXPECT_TRUE(bond.force<dim>(g, sheared).broke);   // 1.2 N
}

}  // namespace

TEST(CohesiveBond, TensionLinearInOpening2D) { tension_is_linear_in_the_opening<2>(); }
TEST(CohesiveBond, TensionLinearInOpening3D) { tension_is_linear_in_the_opening<3>(); }
TEST(CohesiveBond, TangentialAndBendingSprings2D) { tangential_and_bending_springs<2>(); }
TEST(CohesiveBond, TangentialAndBendingSprings3D) { tangential_and_bending_springs<3>(); }
TEST(CohesiveBond, BreaksAtItsStrength2D) { breaks_at_its_strength<2>(); }
TEST(CohesiveBond, BreaksAtItsStrength3D) { breaks_at_its_strength<3>(); }
