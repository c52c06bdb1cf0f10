// The solid of a cemented packing (mesh/solid_domain.h) and the lattice that conforms to its
// pores (LatticeParameters::solid): the solid's measures against closed forms, and a strip of
// cement whose free sides the conforming lattice carries exactly where the cut one does not.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "../lattice/reference_solver.h"
#include "mesh/lattice_builder.h"
#include "mesh/phase_labelling.h"
#include "mesh/solid_domain.h"

using namespace forcechain;
using namespace forcechain::mesh;
namespace ft = forcechain::lattice::testing;

namespace {

Box<2> unit_box(double width, double height) {
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(width, height);
  return box;
}

// Area of the lens of two disks of radius r at distance d < 2r.
double lens_area(double r, double d) {
  return 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
}

// Two disks of radius 0.5, 0.1 apart, in a 4 × 3 box.
Packing<2> two_disks_with_a_gap() {
  Packing<2> packing;
  packing.box = unit_box(4, 3);
  packing.add(Vec<2>(1.5, 1.5), 0.5);
  packing.add(Vec<2>(2.6, 1.5), 0.5);
  return packing;
}

}  // namespace

TEST(SolidDomain, MeasuresOfTwoOverlappingDisksAndABridgeAgainstClosedForms) {
  const Box<2> box = unit_box(4, 3);
  Packing<2> packing;
  packing.box = box;
  packing.add(Vec<2>(1.5, 1.5), 0.5);
  packing.add(Vec<2>(2.4, 1.5), 0.5);  // overlap 0.1
  const SolidDomain disks(packing, box, {}, 0);
  // Union of the disks: 2πr² less the lens, to the row rule's error (rows of 1e-4: ~1e-7).
  const double union_area = 2 * M_PI * 0.25 - lens_area(0.5, 0.9);
  EXPECT_NEAR(disks.area(1e-4), union_area, 1e-6);
  // A segment along the axis: from 1.0 to 2.9, the union's extent; its centroid in the middle.
  Vec<2> centroid;
  EXPECT_NEAR(disks.segment_in_solid(Vec<2>(0, 1.5), Vec<2>(4, 1.5), centroid), 1.9, 1e-14);
  EXPECT_NEAR(centroid[0], 1.95, 1e-14);
  // A rectangle across both circles below their lens: its area in the disks by the strip
  // rule against the exact disk ∩ box areas (32 strips: the chords have square-root ends,
  // an error ~ n^-1.5 of the rectangle).
  const Box<2> low = [] {
    Box<2> b;
    b.min = Vec<2>(1.7, 1.02);
    b.max = Vec<2>(2.05, 1.2);
    return b;
  }();
  const std::vector<Vec<2>> low_square = {low.min, Vec<2>(low.max[0], low.min[1]), low.max,
                                          Vec<2>(low.min[0], low.max[1])};
  const double low_exact = disk_box_intersection_area(Vec<2>(1.5, 1.5), 0.5, low) +
                           disk_box_intersection_area(Vec<2>(2.4, 1.5), 0.5, low);
  const double low_area = low.volume();
  EXPECT_NEAR(disks.polygon_in_solid(low_square), low_exact, 2e-3 * low_area);
  // Inside one disk or away from every shape: exact.
  const std::vector<Vec<2>> inner = {Vec<2>(1.4, 1.4), Vec<2>(1.6, 1.4), Vec<2>(1.5, 1.6)};
  EXPECT_NEAR(disks.polygon_in_solid(inner), 0.02, 1e-15);
  const std::vector<Vec<2>> outer = {Vec<2>(3.5, 0.1), Vec<2>(3.9, 0.1), Vec<2>(3.7, 0.4)};
  EXPECT_EQ(disks.polygon_in_solid(outer), 0);
}

TEST(SolidDomain, ABridgeAcrossAGapFillsIt) {
  // Disks 0.1 apart, a bridge of half-width 0.2: the line y = 1.69 crosses the gap between
  // the circles inside the bridge, so the solid runs from the left circle to the right one.
  const Packing<2> packing = two_disks_with_a_gap();
  const Box<2>& box = packing.box;
  const SolidDomain disks(packing, box, {}, 0), bridged(packing, box, {{0, 1}}, 0.4);
  const double y = 1.69, half_chord = std::sqrt(0.25 - 0.19 * 0.19);
  Vec<2> centroid;
  EXPECT_NEAR(disks.segment_in_solid(Vec<2>(0, y), Vec<2>(4, y), centroid), 4 * half_chord, 1e-12);
  EXPECT_NEAR(bridged.segment_in_solid(Vec<2>(0, y), Vec<2>(4, y), centroid),
              2.6 + half_chord - (1.5 - half_chord), 1e-12);
  EXPECT_NEAR(centroid[0], 2.05, 1e-12);
  // The bridge's area outside the disks: its rectangle 1.1 × 0.4 less each disk's part of it
  // beyond the disk's centre, b√(r² − b²) + r² asin(b/r) with b = 0.2.
  const double b = 0.2, r = 0.5;
  const double in_disk = b * std::sqrt(r * r - b * b) + r * r * std::asin(b / r);
  EXPECT_NEAR(bridged.area(1e-4) - disks.area(1e-4), 1.1 * 0.4 - 2 * in_disk, 1e-6);
}

TEST(SolidDomain, OutlinePointsLieOnTheOutlineAndTheNearestPointIsTheFoot) {
  const Packing<2> packing = two_disks_with_a_gap();
  const SolidDomain solid(packing, packing.box, {{0, 1}}, 0.4);
  const double spacing = 0.05;
  const auto points = solid.outline_points(spacing, 0.7 * spacing);
  ASSERT_GT(points.size(), 50u);
  for (const auto& x : points) {
    // In the solid (moved inward), and on one of the pieces of the outline: a circle outside
    // the bridge, or a bridge side outside both disks.
    EXPECT_TRUE(solid.contains(x));
    const double r0 = (x - Vec<2>(1.5, 1.5)).norm(), r1 = (x - Vec<2>(2.6, 1.5)).norm();
    const double side = std::abs(std::abs(x[1] - 1.5) - 0.2);
    const bool in_bridge = x[0] > 1.5 && x[0] < 2.6 && std::abs(x[1] - 1.5) < 0.2;
    const bool on_circle = !in_bridge && ((std::abs(r0 - 0.5) < 1e-9 && r1 > 0.5) ||
                                          (std::abs(r1 - 0.5) < 1e-9 && r0 > 0.5));
    const bool on_side = side < 1e-9 && r0 > 0.5 && r1 > 0.5 && x[0] > 1.5 && x[0] < 2.6;
    EXPECT_TRUE(on_circle || on_side) << x.transpose();
  }
  // A point in the pore above the bridge: its foot is on the bridge's side, not on the circles
  // (whose feet lie inside the bridge or are farther).
  Vec<2> foot;
  ASSERT_TRUE(solid.nearest_outline_point(Vec<2>(2.05, 1.75), 0.2, foot));
  EXPECT_NEAR(foot[0], 2.05, 1e-12);
  EXPECT_NEAR(foot[1], 1.7, 1e-12);
  // Deep inside a disk: no outline within reach.
  EXPECT_FALSE(solid.nearest_outline_point(Vec<2>(1.3, 1.5), 0.1, foot));
}

namespace {

// A vertical strip of cement x ∈ [0.35, 0.65] across a 1 × 0.5 box: the bridge of two disks
// whose centres lie beyond the box (they do not reach into it), width factor 0.15 of r = 1.
struct Strip {
  Box<2> box = unit_box(1, 0.5);
  Packing<2> packing;
  double width = 0.3;
  Strip() {
    packing.box = box;
    packing.add(Vec<2>(0.5, -1.0001), 1.0);
    packing.add(Vec<2>(0.5, 1.5001), 1.0);  // gap 0.5002 < 0.6 r: a bridge pair
  }
};

// The strip under vertical compression ε with facet springs at α = 1 (ν = 0, E = 1e9): its
// mean σ_yy over the strip's area, from the lattice's bond forces (Σ_a V^a σ^a = Σ_b l ⊗ f).
double strip_mean_stress(bool conforming, double spacing, double& matrix_area) {
  const Strip strip;
  LabellingParameters lab;
  lab.bridge_max_gap_ratio = 0.3;
  lab.matrix_volume_fraction = strip.width * strip.box.extent()[1] / strip.box.volume();
  LatticeParameters p;
  p.spacing = spacing;
  p.thickness = 1;
  std::optional<SolidDomain> solid;
  if (conforming) {
    const BridgeLayout layout = layout_bridges(strip.packing, strip.box, lab, 1e-4);
    EXPECT_NEAR(layout.width_factor, 0.15, 1e-6);
    solid.emplace(strip.packing, strip.box, layout.pairs, layout.width_factor);
    p.solid = &*solid;
    lab.given_width_factor = layout.width_factor;
  } else {
    lab.tolerance = 5e-2;  // the cut lattice's cells reach ρ^m only by whole steps
  }
  RandomStream random(7, "strip");
  auto lattice = build_lattice<2>(strip.box, p, random, Reporter(false));
  label_phases(lattice, strip.packing, lab);
  matrix_area = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a) matrix_area += lattice.node_volume[a];
  forcechain::lattice::LemModel model;
  model.element = forcechain::lattice::BondElement::facet_spring;
  model.shear_ratio = 1;
  model.particle = model.matrix = model.interface = {1e9, 0, 0};
  const double strain = -1e-4;
  Mat<2> G;
  G << 0, 0, 0, strain;
  std::map<int, double> fixed;
  ft::fix_affine(lattice, lattice.boundary_nodes.at("bottom"), G, fixed);
  ft::fix_affine(lattice, lattice.boundary_nodes.at("top"), G, fixed);
  const auto s = ft::reference_solve(lattice, model, fixed,
                                     Eigen::VectorXd::Zero(3 * static_cast<int>(lattice.nodes())));
  double sum = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    sum += lattice.node_volume[a] * s.node_stress[a](1, 1);
  return sum / (strip.width * strip.box.extent()[1]) / (1e9 * strain);
}

}  // namespace

TEST(ConformingLattice, AStripOfCementCarriesItsWholeSection) {
  // At α = 1 the uniform strain is the continuum's solution of a strip with free vertical
  // sides (ν = 0), and the lattice's exact one when its cells end at the sides: bounded by
  // the mirror images of the nodes beside them, the cells' outer facets lie on the sides and
  // carry no force, as the box's faces do. So the conforming strip's mean σ_yy is E ε to
  // round-off (1e-9) and its nodes' cells fill the strip (to the area rule's 1e-6). The cut
  // strip ends at a staircase of whole cells: a third of a bond length or so of its section
  // carries nothing at each side, a few per cent at 15 bonds of width.
  const double spacing = 0.3 / 15 / random_mean_bond_over_spacing;
  double area = 0;
  const double conforming = strip_mean_stress(true, spacing, area);
  EXPECT_NEAR(conforming, 1.0, 1e-9);
  EXPECT_NEAR(area, 0.3 * 0.5, 1e-6 * 0.15);
  const double cut = strip_mean_stress(false, spacing, area);
  EXPECT_LT(cut, 0.99) << "conforming " << conforming;
}

TEST(ConformingLattice, CellsOfAPackingFillItsSolid) {
  // Four disks and their bridges in a box: the conforming lattice's particle and matrix
  // cells sum to the solid's area (the images are left out only at the pores' corners, where
  // the cells stop short of the outline: below 1 % here, against the 1e-2 the builder allows)
  // and the particle cells to the disks' within the same.
  const Box<2> box = unit_box(3, 2);
  Packing<2> packing;
  packing.box = box;
  packing.add(Vec<2>(0.8, 1.0), 0.5);
  packing.add(Vec<2>(1.85, 1.0), 0.5);
  packing.add(Vec<2>(1.3, 1.9), 0.45);
  // Deep in the first disk's side: the bridge of that pair (half-width ≤ 0.3 w) lies inside
  // the two disks' union and holds no node.
  packing.add(Vec<2>(0.8, 0.45), 0.3);
  LabellingParameters lab;
  lab.matrix_volume_fraction = 0.03;
  const BridgeLayout layout = layout_bridges(packing, box, lab, 1e-4);
  ASSERT_GT(layout.width_factor, 0);
  EXPECT_NEAR(layout.matrix_volume_fraction, 0.03, 1e-3 * 0.03);
  const SolidDomain solid(packing, box, layout.pairs, layout.width_factor);
  LatticeParameters p;
  p.spacing = 0.02;
  p.solid = &solid;
  lab.given_width_factor = layout.width_factor;
  RandomStream random(3, "cells");
  auto lattice = build_lattice<2>(box, p, random, Reporter(false));
  const LabellingReport report = label_phases(lattice, packing, lab);
  double particle = 0, matrix = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    (lattice.node_phase[a] == NodePhase::particle ? particle : matrix) += lattice.node_volume[a];
  const double solid_area = solid.area(1e-4);
  EXPECT_NEAR((particle + matrix) / solid_area, 1.0, 1e-2);
  // (particle_volume_error counts the lens of disks 0 and 3 twice: the union is the reference.)
  EXPECT_NEAR(particle / SolidDomain(packing, box, {}, 0).area(1e-4), 1.0, 1e-2);
  EXPECT_NEAR(report.matrix_volume_fraction / 0.03, 1.0, 0.1);
  // Every bridge of the solid is the lattice's (and so the continuum's), whether or not it
  // holds a node.
  ASSERT_EQ(layout.pairs.size(), 3u);  // (0, 1), (0, 2), (0, 3): (1, 2) is 0.105 apart
  EXPECT_EQ(lattice.bridge_pairs.size(), layout.pairs.size());
  EXPECT_EQ(lattice.bridge_width_factor, layout.width_factor);
}
