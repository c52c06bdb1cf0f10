#pragma once
// Checks and statistics shared by the mesh tests.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/lattice_geometry.h"

namespace forcechain::mesh::test_util {

/// Every bond of a labelled lattice joins two non-void nodes and has the kind its end phases
/// give (physics.md §2 "Phases and labelling"); every node has a bond, a particle node names
/// its particle and a matrix node its bridge.
template <int dim>
void expect_consistent_bonds(const LatticeGeometry<dim>& lattice) {
  std::vector<int> degree(lattice.nodes(), 0);
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
    const NodePhase pa = lattice.node_phase[std::size_t(a)],
                    pb = lattice.node_phase[std::size_t(b)];
    ASSERT_NE(pa, NodePhase::void_space);
    ASSERT_NE(pb, NodePhase::void_space);
    const int ia = lattice.node_particle[std::size_t(a)],
              ib = lattice.node_particle[std::size_t(b)];
    if (pa == NodePhase::particle && pb == NodePhase::particle) {
      EXPECT_EQ(lattice.bond_kind[k], ia == ib ? BondKind::particle : BondKind::interface);
      EXPECT_EQ(lattice.bond_is_contact[k], ia != ib);
    } else {
      EXPECT_EQ(lattice.bond_kind[k], pa == pb ? BondKind::matrix : BondKind::interface);
      EXPECT_FALSE(lattice.bond_is_contact[k]);
    }
  }
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    ASSERT_GT(degree[n], 0) << "node " << n << " has no bond";
    EXPECT_EQ(lattice.node_phase[n] == NodePhase::particle, lattice.node_particle[n] >= 0);
    EXPECT_EQ(lattice.node_phase[n] == NodePhase::matrix, lattice.node_bridge[n] >= 0);
  }
}

// Mean of a sample and its standard error (the sample's standard deviation over √n).
struct MeanAndError {
  double mean = 0, standard_error = 0;
};

inline MeanAndError statistics(const std::vector<double>& x) {
  double m = 0, v = 0;
  for (double xi : x) m += xi;
  m /= double(x.size());
  for (double xi : x) v += (xi - m) * (xi - m);
  v /= double(x.size() - 1);
  return {m, std::sqrt(v / double(x.size()))};
}

}  // namespace forcechain::mesh::test_util
