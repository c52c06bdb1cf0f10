// Contact forces from a solved lattice (lattice/contact_forces.h) on a hand-built chain of three
// disks: 0 and 1 touch (direct contact bonds), 1 and 2 are joined by a cementing bridge.
#include <gtest/gtest.h>

#include "core/packing.h"
#include "lattice/contact_forces.h"
#include "reference_solver.h"

namespace fl = forcechain::lattice;
namespace ft = forcechain::lattice::testing;
using forcechain::BondKind;
using forcechain::ContactKind;
using forcechain::LatticeGeometry;
using forcechain::NodePhase;
using forcechain::Vec;

namespace {

struct Chain {
  forcechain::Packing<2> packing;
  LatticeGeometry<2> lattice;
};

// A two-row ladder (rows y = ±0.2; row bonds, rungs, diagonals) through three unit disks at
// x = 0, 2 (touching at x = 1) and 4.8 (gap 3..3.8, bridged by matrix columns 3.2 and 3.6).
// Statically indeterminate, so several bonds cross each contact plane.
Chain three_disk_chain() {
  Chain c;
  c.packing.add(Vec<2>(0, 0), 1);
  c.packing.add(Vec<2>(2, 0), 1);
  c.packing.add(Vec<2>(4.8, 0), 1);
  const std::vector<double> columns{-0.6, -0.2, 0.2, 0.6, 1.4, 1.8, 2.2,
                                    2.6,  3.2,  3.6, 4.2, 4.6, 5.0, 5.4};
  auto& g = c.lattice;
  g.thickness = 0.1;
  g.bridge_pairs = {{1, 2}};
  for (double x : columns) {
    for (double y : {-0.2, 0.2}) {
      const Vec<2> p(x, y);
      int particle = -1;
      for (int i = 0; i < 3; ++i)
        if ((p - c.packing.center[i]).norm() < c.packing.radius[i]) particle = i;
      g.node_position.push_back(p);
      g.node_particle.push_back(particle);
      g.node_phase.push_back(particle >= 0 ? NodePhase::particle : NodePhase::matrix);
      g.node_bridge.push_back(particle >= 0 ? -1 : 0);
      g.node_volume.push_back(0.08);
    }
  }
  auto bond = [&](int a, int b) {
    const int pa = g.node_particle[a], pb = g.node_particle[b];
    g.bond_nodes.push_back({a, b});
    g.bond_kind.push_back(pa >= 0 && pa == pb  ? BondKind::particle
                          : (pa < 0 && pb < 0) ? BondKind::matrix
                                               : BondKind::interface);
    g.bond_is_contact.push_back(pa >= 0 && pb >= 0 && pa != pb);
    const double L = (g.node_position[b] - g.node_position[a]).norm();
    g.bond_length.push_back(L);
    g.bond_area.push_back(0.3 * L * g.thickness);
    g.bond_facet_center.push_back(0.5 * (g.node_position[a] + g.node_position[b]));
    g.bond_facet_inertia.push_back(0);
  };
  const int n = static_cast<int>(columns.size());
  for (int k = 0; k < n; ++k) {
    bond(2 * k, 2 * k + 1);  // rung
    if (k + 1 < n) {
      bond(2 * k, 2 * k + 2);      // bottom row
      bond(2 * k + 1, 2 * k + 3);  // top row
      bond(2 * k, 2 * k + 3);      // diagonal
    }
  }
  g.boundary_nodes["left"] = {0, 1};
  g.boundary_nodes["right"] = {2 * n - 2, 2 * n - 1};
  return c;
}

}  // namespace

TEST(LatticeContactForces, ContactAndBridgeForcesEqualTheAppliedLoad) {
  // The left end is clamped, a load P acts on the right end. By equilibrium of the part beyond
  // each contact plane, the force of j on i through the plane is exactly P, whatever the
  // distribution among the crossing bonds. Tolerance 1e-10 relative (direct solve).
  const Chain c = three_disk_chain();
  fl::LemModel model;
  model.beam_height_ratio = 0.3;
  model.particle.youngs_modulus = 1e10;
  model.matrix.youngs_modulus = 1e8;
  model.interface.youngs_modulus = 3e8;
  const Vec<2> P(-3, 1.5);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(3 * static_cast<int>(c.lattice.nodes()));
  for (int a : c.lattice.boundary_nodes.at("right")) load.segment<2>(ft::dof<2>(a, 0)) = P / 2;
  std::map<int, double> fixed;
  for (int a : c.lattice.boundary_nodes.at("left"))
    for (int k = 0; k < 3; ++k) fixed[ft::dof<2>(a, k)] = 0;
  const auto s = ft::reference_solve(c.lattice, model, fixed, load);

  const auto network = fl::lattice_contact_forces(c.packing, c.lattice, s);
  EXPECT_EQ(network.method, "lem");
  ASSERT_EQ(network.size(), 2u);  // (0, 1) contact, (1, 2) bridge; (0, 2) share no bond
  const std::array<int, 2> pairs[2] = {{0, 1}, {1, 2}};
  const Vec<2> points[2] = {Vec<2>(1, 0), Vec<2>(3.4, 0)};
  const ContactKind kinds[2] = {ContactKind::contact, ContactKind::cementing_bridge};
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(network.pairs[k], pairs[k]);
    EXPECT_EQ(network.kind[k], kinds[k]);
    EXPECT_LE((network.point[k] - points[k]).norm(), 1e-14);
    EXPECT_LE((network.normal[k] - Vec<2>(1, 0)).norm(), 1e-14);
    EXPECT_LE((network.branch[k] - (c.packing.center[pairs[k][1]] - c.packing.center[pairs[k][0]]))
                  .norm(),
              1e-14);
    EXPECT_NEAR(network.normal_force[k] / 3.0, 1, 1e-10);  // −P·n = 3 N: compression
    EXPECT_LE((network.tangential_force[k] - Vec<2>(0, 1.5)).norm(), 1e-10 * P.norm());
  }
}
