// Coordination, rattler removal and bond coordination on hand-built networks (physics.md §1).
#include <gtest/gtest.h>

#include "analysis/coordination.h"
#include "core/errors.h"

using namespace forcechain;
using namespace forcechain::analysis;

namespace {

// A graph-only network: geometry is not used by coordination, so unit vectors suffice.
template <int dim>
void link(ContactNetwork<dim>& net, int i, int j, double fn) {
  const Vec<dim> n = Vec<dim>::UnitX();
  net.pairs.push_back({i, j});
  net.point.push_back(Vec<dim>::Zero());
  net.normal.push_back(n);
  net.branch.push_back(n);
  net.normal_force.push_back(fn);
  net.tangential_force.push_back(Vec<dim>::Zero());
  net.kind.push_back(ContactKind::contact);
}

// Core K4 {0,1,2,3} (3 contacts each) with a chain 4–5–6–7 hanging from it, each chain link
// also touching the core once, so that every chain particle has 3 contacts except the end 7:
// removing 7 leaves 6 with 2, then 5, then 4 — the chain unravels in 4 rounds (2D, dim+1 = 3).
// Particle 8 touches nothing. Contact 5–6 is tensile; 7–0 carries a round-off force.
ContactNetwork<2> unravelling_chain() {
  ContactNetwork<2> net;
  for (auto [i, j] : {std::pair{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}})
    link(net, i, j, 1.0);
  link(net, 4, 0, 1.0);
  link(net, 4, 1, 1.0);
  link(net, 4, 5, 1.0);
  link(net, 5, 2, 1.0);
  link(net, 5, 6, -2.0);
  link(net, 6, 3, 1.0);
  link(net, 6, 7, 1.0);
  link(net, 7, 0, 1e-14);  // inactive: below 1e-9·⟨|f_n|⟩
  return net;
}

}  // namespace

TEST(Coordination, ChainUnravelsIterativelyDownToTheCore) {
  const Coordination z = coordination(unravelling_chain(), 9);
  EXPECT_EQ(z.particles, 9u);
  EXPECT_EQ(z.active_contacts, 13u);
  EXPECT_DOUBLE_EQ(z.z_all, 26.0 / 9.0);
  EXPECT_EQ(z.removal_rounds, 4u);  // {7, 8}, {6}, {5}, {4}
  EXPECT_EQ(z.backbone_particles, 4u);
  EXPECT_EQ(z.backbone_contacts, 6u);
  EXPECT_DOUBLE_EQ(z.z_backbone, 3.0);
  EXPECT_EQ(z.rattlers, 5u);
  EXPECT_DOUBLE_EQ(z.rattler_fraction, 5.0 / 9.0);
  for (int p = 0; p < 9; ++p) EXPECT_EQ(z.rattler[p], p >= 4) << p;
  EXPECT_EQ(z.active_degree[7], 1);  // the round-off contact does not count
  EXPECT_EQ(z.active_degree[0], 4);
}

TEST(Coordination, CompressiveAndTensileBondsAddUpToTheTotal) {
  const Coordination z = coordination(unravelling_chain(), 9);
  EXPECT_EQ(z.compressive_contacts, 12u);
  EXPECT_EQ(z.tensile_contacts, 1u);
  EXPECT_DOUBLE_EQ(z.z_compressive, 24.0 / 9.0);
  EXPECT_DOUBLE_EQ(z.z_tensile, 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(z.z_compressive + z.z_tensile, z.z_all);
  // The tensile bond 5–6 is on the chain, not on the backbone.
  EXPECT_EQ(z.backbone_tensile_contacts, 0u);
  EXPECT_DOUBLE_EQ(z.z_backbone_compressive, 3.0);
}

TEST(Coordination, ThresholdIsRelativeToTheMeanForce) {
  // With the threshold above the weak contacts' share, only |f_n| = 2 (contact 5–6) remains:
  // mean |f_n| = 14/14 ≈ 1, threshold 1.5 keeps one contact, everybody is a rattler.
  ContactNetwork<2> net = unravelling_chain();
  const Coordination z = coordination(net, 9, {1.5});
  EXPECT_EQ(z.active_contacts, 1u);
  EXPECT_EQ(z.backbone_particles, 0u);
  EXPECT_DOUBLE_EQ(z.z_backbone, 0.0);
  // Scaling all forces (another unit, another load) changes nothing.
  for (double& f : net.normal_force) f *= 1e6;
  EXPECT_EQ(coordination(net, 9).backbone_particles, 4u);
  EXPECT_THROW(coordination(net, 9, {-1.0}), InputError);
}

TEST(Coordination, RattlerCriterionIsDimPlusOne) {
  // K5 (4 contacts each) plus particle 5 touching three of them: a rattler in 3D (needs 4),
  // on the backbone in 2D (needs 3).
  ContactNetwork<2> net2;
  ContactNetwork<3> net3;
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      link(net2, i, j, 1.0);
      link(net3, i, j, 1.0);
    }
  for (int i : {0, 1, 2}) {
    link(net2, 5, i, 1.0);
    link(net3, 5, i, 1.0);
  }
  const Coordination z2 = coordination(net2, 6), z3 = coordination(net3, 6);
  EXPECT_EQ(z2.rattlers, 0u);
  EXPECT_EQ(z2.removal_rounds, 0u);
  EXPECT_DOUBLE_EQ(z2.z_backbone, 2.0 * 13 / 6);
  EXPECT_EQ(z3.rattlers, 1u);
  EXPECT_TRUE(z3.rattler[5]);
  EXPECT_EQ(z3.removal_rounds, 1u);
  EXPECT_DOUBLE_EQ(z3.z_backbone, 4.0);
  EXPECT_DOUBLE_EQ(z3.z_all, 2.0 * 13 / 6);
}

TEST(Coordination, PeriodicTriangularLatticeHasSixContactsAndNoRattlers) {
  // 6×4 periodic triangular lattice: every particle has its 6 neighbours, z = 6 everywhere.
  const int nx = 6, ny = 4;
  ContactNetwork<2> net;
  auto id = [&](int a, int b) { return ((b + ny) % ny) * nx + (a + nx) % nx; };
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      link(net, id(a, b), id(a + 1, b), 1.0);
      // Rows shifted by half a spacing on odd b: the two upper neighbours.
      const int shift = b % 2;
      link(net, id(a, b), id(a - 1 + shift, b + 1), 1.0);
      link(net, id(a, b), id(a + shift, b + 1), 1.0);
    }
  const Coordination z = coordination(net, nx * ny);
  EXPECT_DOUBLE_EQ(z.z_all, 6.0);
  EXPECT_DOUBLE_EQ(z.z_backbone, 6.0);
  EXPECT_EQ(z.rattlers, 0u);
}

TEST(Coordination, BadParticleIndexIsAnInputError) {
  ContactNetwork<2> net;
  link(net, 0, 3, 1.0);
  EXPECT_THROW(coordination(net, 3), InputError);
  ContactNetwork<2> self;
  link(self, 1, 1, 1.0);
  EXPECT_THROW(coordination(self, 3), InputError);
}

TEST(Coordination, EmptyNetworkMakesEveryParticleARattler) {
  const Coordination z = coordination(ContactNetwork<3>{}, 4);
  EXPECT_EQ(z.rattlers, 4u);
  EXPECT_DOUBLE_EQ(z.rattler_fraction, 1.0);
  EXPECT_DOUBLE_EQ(z.z_all, 0.0);
  EXPECT_DOUBLE_EQ(z.z_backbone, 0.0);
}
