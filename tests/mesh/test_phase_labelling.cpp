// Phase labelling, cementing bridges and floating pieces (physics.md §2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "mesh/lattice_builder.h"
#include "mesh/phase_labelling.h"
#include "tests/mesh/mesh_test_util.h"

using namespace forcechain;
using namespace forcechain::mesh;
using namespace forcechain::mesh::test_util;

namespace {

Box<2> make_box(double x0, double y0, double x1, double y1) {
  Box<2> box;
  box.min = Vec<2>(x0, y0);
  box.max = Vec<2>(x1, y1);
  return box;
}

LatticeGeometry<2> random_lattice(const Box<2>& box, double spacing, std::uint64_t seed = 1) {
  LatticeParameters p;
  p.spacing = spacing;
  RandomStream random(seed, "lattice");
  return build_lattice(box, p, random);
}

// A random, nearly dense 2D packing: disks on a jittered triangular arrangement of pitch 1,
// radii uniform in [0.43, 0.47], so that neighbour gaps spread over about [0, 0.2]: most
// neighbours are eligible for bridges with gap < 0.2·min(d), the diagonal ones are not.
Packing<2> jittered_packing(int columns, int rows, std::uint64_t seed) {
  RandomStream random(seed, "packing");
  Packing<2> packing;
  packing.box = make_box(-0.5, -0.5, columns, (rows - 0.5) * std::sqrt(3.0) / 2);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const Vec<2> c(i + 0.5 * (j % 2) + random.uniform(-0.02, 0.02),
                     j * std::sqrt(3.0) / 2 + random.uniform(-0.02, 0.02));
      packing.add(c, random.uniform(0.43, 0.47));
    }
  return packing;
}

}  // namespace

TEST(DiskBoxIntersection, MatchesClosedForms) {
  const Box<2> box = make_box(0, 0, 2, 1);
  const double r = 0.3;
  EXPECT_NEAR(disk_box_intersection_area(Vec<2>(1, 0.5), r, box), M_PI * r * r, 1e-15);
  EXPECT_NEAR(disk_box_intersection_area(Vec<2>(1, 0), r, box), M_PI * r * r / 2, 1e-14);
  EXPECT_NEAR(disk_box_intersection_area(Vec<2>(2, 1), r, box), M_PI * r * r / 4, 1e-14);
  EXPECT_NEAR(disk_box_intersection_area(Vec<2>(5, 5), r, box), 0, 1e-15);
  // Unit disk ∩ half strip {x ≥ 0, |y| ≤ h}: h√(1 − h²) + asin h.
  const double h = 0.4;
  EXPECT_NEAR(disk_box_intersection_area(Vec<2>(0, 0), 1, make_box(0, -h, 3, h)),
              h * std::sqrt(1 - h * h) + std::asin(h), 1e-14);
}

TEST(PhaseLabelling, TouchingParticlesGiveContactBondsAndNoMatrix) {
  // ρ^m = 0: a pure contact lattice. Only particle nodes remain; the two touching disks are
  // joined by contact bonds, all near the contact point: at height y from it the disks are
  // y²/R apart (at least), so a bond of length ≤ ℓ_max joins them only for |y| ≤ √(R·ℓ_max).
  const double s = 0.02;
  auto lattice = random_lattice(make_box(0, 0, 2, 1), s, 4);
  Packing<2> packing;
  packing.box = lattice.box;
  packing.add(Vec<2>(0.5, 0.5), 0.5);
  packing.add(Vec<2>(1.5, 0.5), 0.5);
  LabellingParameters p;
  p.matrix_volume_fraction = 0;
  const auto report = label_phases(lattice, packing, p);
  EXPECT_EQ(report.matrix_nodes, 0u);
  EXPECT_EQ(report.particle_nodes, lattice.nodes());
  EXPECT_EQ(report.width_factor, 0);
  EXPECT_GT(report.contact_bonds, 0u);
  EXPECT_TRUE(lattice.bridge_pairs.empty());
  const double l_max = *std::max_element(lattice.bond_length.begin(), lattice.bond_length.end());
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    if (!lattice.bond_is_contact[k]) continue;
    ++contacts;
    const Vec<2> offset = lattice.bond_facet_center[k] - Vec<2>(1, 0.5);
    EXPECT_LT(std::abs(offset[1]), std::sqrt(0.5 * l_max) + l_max);
    EXPECT_LT(std::abs(offset[0]), l_max);
  }
  EXPECT_EQ(contacts, report.contact_bonds);
  expect_consistent_bonds(lattice);
  // Particle area: |error| ≲ perimeter·s/area·(a small fraction) on a random lattice.
  EXPECT_LT(std::abs(report.particle_volume_error), 0.02);
}

TEST(PhaseLabelling, BisectionReachesTheTargetAndMatchesABruteForceRelabelling) {
  // ρ^m to 1e-3 relative, and the matrix is exactly the set of free nodes within
  // w·min(r_i, r_j) of an eligible pair's centre segment (brute force over all pairs, with
  // the eligible pairs found independently by core's near_pairs).
  // Spacing 0.012: a node holds ~2e-4 of the box, so the closest step of ρ^m(w) is within
  // ~5e-4 relative of the smallest target.
  const Packing<2> packing = jittered_packing(5, 5, 21);
  const auto original = random_lattice(packing.box, 0.012, 8);
  const double ratio = 0.2;
  std::vector<ParticlePair> eligible;
  for (const auto& pair : near_pairs(packing, ratio * 2 * packing.max_radius()))
    if (pair.gap <
        ratio * 2 *
            std::min(packing.radius[std::size_t(pair.i)], packing.radius[std::size_t(pair.j)]))
      eligible.push_back(pair);
  ASSERT_GT(eligible.size(), 20u);

  for (double target : {0.01, 0.03, 0.06}) {
    auto lattice = original;
    LabellingParameters p;
    p.matrix_volume_fraction = target;
    p.bridge_max_gap_ratio = ratio;
    const auto report = label_phases(lattice, packing, p);
    EXPECT_NEAR(report.matrix_volume_fraction / target, 1, 1e-3) << "target " << target;
    EXPECT_EQ(report.bridges, lattice.bridge_pairs.size());
    EXPECT_GT(report.bridges, 5u);
    expect_consistent_bonds(lattice);

    // The node that sets w lies exactly on the threshold: allow for rounding of ρ/r_min.
    const double w = report.width_factor;
    double brute_matrix = 0;
    for (std::size_t n = 0; n < original.nodes(); ++n) {
      const Vec<2>& x = original.node_position[n];
      bool in_particle = false;
      for (std::size_t i = 0; i < packing.size(); ++i)
        in_particle = in_particle || (x - packing.center[i]).norm() < packing.radius[i];
      if (in_particle) continue;
      for (const auto& pair : eligible) {
        const Vec<2> ci = packing.center[std::size_t(pair.i)],
                     cj = packing.center[std::size_t(pair.j)];
        const Vec<2> e = (cj - ci).normalized();
        const double s = (x - ci).dot(e);
        const double r_min =
            std::min(packing.radius[std::size_t(pair.i)], packing.radius[std::size_t(pair.j)]);
        if (s >= 0 && s <= (cj - ci).norm() && (x - ci - s * e).norm() <= w * (1 + 1e-12) * r_min) {
          brute_matrix += original.node_volume[n];
          break;
        }
      }
    }
    // Equal up to matrix nodes removed for having no bond (none expected) and rounding.
    EXPECT_NEAR(brute_matrix / packing.box.volume(), report.matrix_volume_fraction, 1e-12)
        << "target " << target;
  }
}

TEST(PhaseLabelling, TargetAbovePoreFractionThrows) {
  const Packing<2> packing = jittered_packing(4, 4, 5);
  const auto original = random_lattice(packing.box, 0.04, 2);
  LabellingParameters fill;
  fill.fill_pores = true;
  auto filled = original;
  const auto report = label_phases(filled, packing, fill);
  ASSERT_GT(report.pore_fraction_available, 0);
  // Pore filling places exactly the available pore fraction, with w at its maximum.
  EXPECT_NEAR(report.matrix_volume_fraction, report.pore_fraction_available, 1e-12);
  EXPECT_LE(report.width_factor, fill.max_width_factor);

  LabellingParameters too_much;
  too_much.matrix_volume_fraction = report.pore_fraction_available * 1.05;
  auto lattice = original;
  try {
    label_phases(lattice, packing, too_much);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the pore fraction"), std::string::npos)
        << e.what();
  }
}

namespace {

// The random lattice of the box [0, 4] × [0, 3] (spacing 0.04) labelled by these disks (centre,
// radius) with a small matrix fraction.
LatticeGeometry<2> labelled_box_lattice(const std::vector<std::pair<Vec<2>, double>>& disks) {
  auto lattice = random_lattice(make_box(0, 0, 4, 3), 0.04, 9);
  Packing<2> packing;
  packing.box = lattice.box;
  for (const auto& [centre, radius] : disks) packing.add(centre, radius);
  LabellingParameters p;
  p.matrix_volume_fraction = 0.005;
  p.tolerance = 0.1;  // a node is ~4% of this small matrix volume at this spacing
  label_phases(lattice, packing, p);
  return lattice;
}

}  // namespace

TEST(Connectivity, ParticleWithoutABridgeToTheBottomFloatsAndIsRemoved) {
  // Particles 0 (crossing the bottom face) and 1 are bridged (gap 0.05 < 0.1·d); particle 2
  // is far from both: its nodes form the only cluster without a bottom node.
  auto lattice =
      labelled_box_lattice({{Vec<2>(1, 0.4), 0.5}, {Vec<2>(1, 1.45), 0.5}, {Vec<2>(3, 2.0), 0.5}});
  ASSERT_EQ(lattice.bridge_pairs.size(), 1u);
  EXPECT_EQ(lattice.bridge_pairs[0], (std::array<int, 2>{0, 1}));

  std::size_t nodes_of_2 = 0;
  for (int i : lattice.node_particle) nodes_of_2 += i == 2;
  const auto report = find_floating_pieces(lattice, {"bottom"});
  EXPECT_EQ(report.clusters, 2u);
  EXPECT_EQ(report.floating_clusters, 1u);
  EXPECT_EQ(report.floating_nodes, nodes_of_2);
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    EXPECT_EQ(report.node_is_floating[n], lattice.node_particle[n] == 2);

  const std::size_t before = lattice.nodes();
  const auto removed = remove_floating_pieces(lattice, report);
  EXPECT_EQ(removed.removed_nodes, nodes_of_2);
  EXPECT_EQ(lattice.nodes(), before - nodes_of_2);
  EXPECT_EQ(std::count(lattice.node_particle.begin(), lattice.node_particle.end(), 2), 0);
  const auto after = find_floating_pieces(lattice, {"bottom"});
  EXPECT_EQ(after.clusters, 1u);
  EXPECT_EQ(after.floating_nodes, 0u);
  expect_consistent_bonds(lattice);
  // The boundary sets still point at bottom nodes, and the corner is the leftmost of them.
  for (int n : lattice.boundary_nodes.at("bottom"))
    EXPECT_EQ(lattice.node_position[std::size_t(n)][1], 0.0);
  ASSERT_EQ(lattice.boundary_nodes.at("corner").size(), 1u);
  for (int n : lattice.boundary_nodes.at("bottom"))
    EXPECT_GE(lattice.node_position[std::size_t(n)][0],
              lattice.node_position[std::size_t(lattice.boundary_nodes.at("corner")[0])][0]);
  EXPECT_THROW(find_floating_pieces(lattice, {"floor"}), InputError);
}

TEST(Connectivity, CornerInAPieceThatMissesTheTopMovesToTheLoadedPiece) {
  // Particle 0 is a cap cut by the box's (x min, y min) corner, bonded to nothing else: the
  // bottom node nearest that edge, the default corner, lies in it. Particles 1–3 are a column
  // from the bottom to the top (bridged, gap 0.05, then touching). Anchored at the cap, the
  // column would float; the corner must move to the column's bottom node nearest x min.
  auto lattice = labelled_box_lattice({{Vec<2>(0.1, 0.1), 0.3},
                                       {Vec<2>(2, 0.4), 0.5},
                                       {Vec<2>(2, 1.45), 0.5},
                                       {Vec<2>(2, 2.5), 0.55}});
  const auto corner = [&] { return std::size_t(lattice.boundary_nodes.at("corner").at(0)); };
  ASSERT_EQ(lattice.node_particle[corner()], 0);

  ASSERT_TRUE(anchor_corner_in_loaded_piece(lattice));
  EXPECT_EQ(lattice.node_particle[corner()], 1);
  // The nearest to x min of the bottom nodes outside the cap.
  for (int n : lattice.boundary_nodes.at("bottom"))
    if (lattice.node_particle[std::size_t(n)] != 0) {
      EXPECT_GE(lattice.node_position[std::size_t(n)][0], lattice.node_position[corner()][0]);
    }
  // Anchored at it, the top carries no floating node and the cap is the one floating piece.
  const auto report = find_floating_pieces(lattice, {"corner"});
  for (int n : lattice.boundary_nodes.at("top"))
    EXPECT_FALSE(report.node_is_floating[std::size_t(n)]);
  EXPECT_EQ(report.floating_clusters, 1u);
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    EXPECT_EQ(report.node_is_floating[n], lattice.node_particle[n] == 0);
  EXPECT_FALSE(anchor_corner_in_loaded_piece(lattice));  // already in the loaded piece
}
