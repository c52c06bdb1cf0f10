// Lattice construction: Voronoi measures against closed forms and exact identities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/errors.h"
#include "lattice_test_util.h"
#include "mesh/lattice_builder.h"

using namespace forcechain;
using namespace forcechain::mesh;

namespace {

Box<2> make_box(double x0, double y0, double x1, double y1) {
  Box<2> box;
  box.min = Vec<2>(x0, y0);
  box.max = Vec<2>(x1, y1);
  return box;
}

using mesh::testing::random_lattice;

double total_volume(const LatticeGeometry<2>& lattice) {
  double v = 0;
  for (double x : lattice.node_volume) v += x;
  return v;
}

double shoelace(const std::vector<Vec<2>>& polygon) {
  double a = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const auto& p = polygon[k];
    const auto& q = polygon[(k + 1) % polygon.size()];
    a += p[0] * q[1] - p[1] * q[0];
  }
  return a / 2;
}

std::set<int> boundary_union(const LatticeGeometry<2>& lattice) {
  std::set<int> nodes;
  for (const char* name : {"bottom", "top", "left", "right"})
    for (int n : lattice.boundary_nodes.at(name)) nodes.insert(n);
  return nodes;
}

}  // namespace

TEST(RandomLattice, VoronoiVolumesTileTheBox) {
  // The mirrored cells end exactly at the faces: Σ V^a = box area up to rounding (1e-10).
  const Box<2> box = make_box(-1, 0.5, 2, 2.5);
  for (std::size_t failures : {std::size_t(2000), std::size_t(20)}) {  // saturated and far from it
    const auto lattice = random_lattice(box, 0.04, 7, failures);
    ASSERT_GT(lattice.nodes(), 1000u);
    EXPECT_NEAR(total_volume(lattice) / box.volume(), 1.0, 1e-10);
    for (std::size_t n = 0; n < lattice.nodes(); ++n) {
      ASSERT_GT(lattice.node_volume[n], 0);
      // The stored polygon is the cell (counter-clockwise: positive area) and lies in the box.
      ASSERT_NEAR(shoelace(lattice.node_cell[n]), lattice.node_volume[n], 1e-14);
      for (const auto& x : lattice.node_cell[n]) ASSERT_TRUE(box.contains(x, 1e-12));
    }
  }
}

TEST(RandomLattice, RespectsTheRejectionDistance) {
  // Brute force over all pairs: an interior point is ≥ s from every other point; edge points
  // are L/⌈L/s⌉ apart along each face.
  const Box<2> box = make_box(0, 0, 1.0, 0.7);
  const double s = 0.03;
  const auto lattice = random_lattice(box, s, 3);
  const auto on_boundary = boundary_union(lattice);
  const double edge_x = 1.0 / std::ceil(1.0 / s), edge_y = 0.7 / std::ceil(0.7 / s);
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    for (std::size_t b = a + 1; b < lattice.nodes(); ++b) {
      const double d = (lattice.node_position[a] - lattice.node_position[b]).norm();
      const bool both_edge = on_boundary.count(int(a)) && on_boundary.count(int(b));
      ASSERT_GE(d, (both_edge ? std::min(edge_x, edge_y) : s) * (1 - 1e-12)) << a << " " << b;
    }
  EXPECT_EQ(lattice.boundary_nodes.at("bottom").size(), std::size_t(std::ceil(1.0 / s)) + 1);
  EXPECT_EQ(lattice.boundary_nodes.at("left").size(), std::size_t(std::ceil(0.7 / s)) + 1);
  for (int n : lattice.boundary_nodes.at("top"))
    EXPECT_EQ(lattice.node_position[std::size_t(n)][1], 0.7);
  ASSERT_EQ(lattice.boundary_nodes.at("corner").size(), 1u);
  EXPECT_EQ(lattice.node_position[std::size_t(lattice.boundary_nodes.at("corner")[0])],
            Vec<2>(0, 0));
  // Saturation after 2000 consecutive failures: the points are about as dense as jammed RSA
  // disks of diameter s (θ_J ≈ 0.547 ⇒ N ≈ 0.547·A/(π s²/4)); the bound 0.45 leaves room for
  // the edges and the unsaturated remainder.
  const double coverage = double(lattice.nodes()) * M_PI * s * s / 4 / box.volume();
  EXPECT_GT(coverage, 0.45);
  EXPECT_LT(coverage, 0.62);
}

TEST(RandomLattice, BondsSatisfyEulerAndFacetsAreBisectors) {
  // The bonds triangulate the polygon of the b boundary nodes: E = 3n − 3 − b (Euler with
  // triangular inner faces). Each facet centre is equidistant from its two nodes and the
  // facet is normal to the bond; Σ facet·length/2 over a cell's bonds is its area (2D
  // pyramid formula: V^a = Σ_b ½·ℓ_ab·|x_b − x_a|/2).
  const Box<2> box = make_box(0, 0, 1.3, 0.9);
  const auto lattice = random_lattice(box, 0.025, 11);
  const std::size_t b = boundary_union(lattice).size();
  EXPECT_EQ(lattice.bonds(), 3 * lattice.nodes() - 3 - b);
  std::vector<double> pyramid(lattice.nodes(), 0.0);
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [na, nb] = lattice.bond_nodes[k];
    ASSERT_LT(na, nb);
    const Vec<2>& xa = lattice.node_position[std::size_t(na)];
    const Vec<2>& xb = lattice.node_position[std::size_t(nb)];
    const Vec<2>& c = lattice.bond_facet_center[k];
    EXPECT_NEAR((c - xa).norm(), (c - xb).norm(), 1e-12);
    EXPECT_NEAR(lattice.bond_length[k], (xb - xa).norm(), 1e-15);
    const double facet = lattice.bond_area[k] / lattice.thickness;
    EXPECT_NEAR(lattice.bond_facet_inertia[k], lattice.thickness * std::pow(facet, 3) / 12, 1e-18);
    const double part = 0.25 * facet * lattice.bond_length[k];
    pyramid[std::size_t(na)] += part;
    pyramid[std::size_t(nb)] += part;
  }
  // Boundary cells also have faces on the box, which no bond accounts for: interior only.
  const auto boundary = boundary_union(lattice);
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    if (!boundary.count(int(n))) {
      ASSERT_NEAR(pyramid[n], lattice.node_volume[n], 1e-12 * 0.025 * 0.025);
    }
}

TEST(RandomLattice, RepeatsForASeed) {
  const Box<2> box = make_box(0, 0, 1, 1);
  const auto a = random_lattice(box, 0.05, 5), b = random_lattice(box, 0.05, 5),
             c = random_lattice(box, 0.05, 6);
  ASSERT_EQ(a.nodes(), b.nodes());
  EXPECT_EQ(a.node_position, b.node_position);
  EXPECT_EQ(a.bond_nodes, b.bond_nodes);
  EXPECT_NE(a.node_position, c.node_position);
}

TEST(TriangularLattice, InteriorCellsAndFacetsMatchTheRegularHexagon) {
  // Hexagonal Voronoi cells: area √3/2·h², facet h/√3, six bonds of length h (1e-12).
  const double h = 0.1, t = 0.5;
  const Box<2> box = make_box(0, 0, 2.08, 1.9);
  LatticeParameters p;
  p.type = LatticeType::triangular;
  p.spacing = h;
  p.thickness = t;
  RandomStream random(1, "lattice");
  const auto lattice = build_lattice(box, p, random);
  const std::size_t rows = std::size_t(std::floor(1.9 / (h * std::sqrt(3.0) / 2))) + 1;
  EXPECT_EQ(lattice.boundary_nodes.at("bottom").size(), 21u);
  EXPECT_EQ(lattice.nodes(), rows * 21);  // even rows x = 0 … 2.0, odd rows 0.05 … 2.05
  EXPECT_NEAR(total_volume(lattice) / box.volume(), 1.0, 1e-10);
  EXPECT_EQ(lattice.node_position[std::size_t(lattice.boundary_nodes.at("corner")[0])],
            Vec<2>(0, 0));
  EXPECT_TRUE(lattice.boundary_nodes.at("right").empty());  // no column reaches x = 2.08

  std::vector<int> degree(lattice.nodes(), 0);
  for (const auto& [a, b] : lattice.bond_nodes) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
  }
  std::vector<bool> interior(lattice.nodes());
  std::size_t n_interior = 0;
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    const Vec<2>& x = lattice.node_position[n];
    interior[n] = box.contains(x, -2 * h);
    if (!interior[n]) continue;
    ++n_interior;
    EXPECT_NEAR(lattice.node_volume[n], std::sqrt(3.0) / 2 * h * h, 1e-12);
    EXPECT_EQ(degree[n], 6);
  }
  EXPECT_GT(n_interior, 200u);
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    if (!interior[std::size_t(a)] || !interior[std::size_t(b)]) continue;
    EXPECT_NEAR(lattice.bond_length[k], h, 1e-12);
    EXPECT_NEAR(lattice.bond_area[k], t * h / std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(lattice.bond_facet_inertia[k], t * std::pow(h / std::sqrt(3.0), 3) / 12, 1e-15);
    EXPECT_NEAR((lattice.bond_facet_center[k] - 0.5 * (lattice.node_position[std::size_t(a)] +
                                                       lattice.node_position[std::size_t(b)]))
                    .norm(),
                0, 1e-12);
  }
  EXPECT_NEAR(mean_bond_length(lattice), h,
              1e-12);  // every bond of this lattice is a lattice vector
}

TEST(TriangularLattice, FitsRowsOnTheFacesWhenTheBoxAllowsIt) {
  // Width 2h·10, height = 4 rows: the top row lies on y = max, even rows reach x = max.
  const double h = 0.2;
  const Box<2> box = make_box(1, 1, 1 + 10 * h, 1 + 4 * h * std::sqrt(3.0) / 2);
  LatticeParameters p;
  p.type = LatticeType::triangular;
  p.spacing = h;
  RandomStream random(1, "lattice");
  const auto lattice = build_lattice(box, p, random);
  EXPECT_EQ(lattice.boundary_nodes.at("top").size(), 11u);
  EXPECT_EQ(lattice.boundary_nodes.at("right").size(), 3u);
  EXPECT_EQ(lattice.boundary_nodes.at("left").size(), 3u);
  EXPECT_NEAR(total_volume(lattice) / box.volume(), 1.0, 1e-10);
}

TEST(Lattice, RejectsBadInput) {
  LatticeParameters p;
  p.spacing = 0;
  RandomStream random(1, "lattice");
  EXPECT_THROW(build_lattice(make_box(0, 0, 1, 1), p, random), InputError);
  p.spacing = 0.1;
  p.type = LatticeType::fcc;  // a 3D lattice
  EXPECT_THROW(build_lattice(make_box(0, 0, 1, 1), p, random), InputError);
}

namespace {

LatticeGeometry<2> shaped_lattice(LatticeType type, LatticeShape shape, double radius,
                                  double spacing = 0.02) {
  LatticeParameters p;
  p.type = type;
  p.spacing = spacing;
  p.shape = shape;
  p.radius = radius;
  RandomStream random(5, "lattice");
  return build_lattice(make_box(0, 0, 1, 1), p, random);
}

}  // namespace

TEST(CircularShapes, DiskNodesAndCellsFillTheDiskAndItsRimCarriesTheLoadArcs) {
  const double R = 0.5, s = 0.02;
  const auto lattice = shaped_lattice(LatticeType::random, LatticeShape::disk, R, s);
  const Vec<2> c(0.5, 0.5);
  std::size_t on_circle = 0;
  for (const auto& x : lattice.node_position) {
    EXPECT_LE((x - c).norm(), R * (1 + 1e-12));
    on_circle += std::abs((x - c).norm() - R) < 1e-9;
  }
  // An even number of points on the circle at ≤ 1.45 s (the mean bond length): 2⌈πR/1.45s⌉.
  EXPECT_EQ(on_circle, 2 * std::size_t(std::ceil(M_PI * R / (1.45 * s))));
  // The cells cut by the circle: Σ V^a = πR² but for the images' small deficit.
  EXPECT_NEAR(total_volume(lattice) / (M_PI * R * R), 1, 1e-3);
  EXPECT_NEAR(lattice.volume(), M_PI * R * R, 1e-15);
  EXPECT_NEAR(lattice.domain_volume_error, total_volume(lattice) / (M_PI * R * R) - 1, 1e-12);
  const auto& rim = lattice.boundary_nodes.at("rim");
  for (int n : rim) EXPECT_GT((lattice.node_position[std::size_t(n)] - c).norm(), R - 1.5 * s);
  std::size_t circle_nodes_in_rim = 0;
  for (int n : rim)
    circle_nodes_in_rim += std::abs((lattice.node_position[std::size_t(n)] - c).norm() - R) < 1e-9;
  EXPECT_EQ(circle_nodes_in_rim, on_circle);
  // Load arcs of ±6°: the circle's nodes within R sin 6° of the vertical axis, symmetric.
  const auto& top = lattice.boundary_nodes.at("top");
  const auto& bottom = lattice.boundary_nodes.at("bottom");
  EXPECT_EQ(top.size(), bottom.size());
  EXPECT_GE(top.size(), 3u);
  for (int n : top) {
    const Vec<2> x = lattice.node_position[std::size_t(n)];
    EXPECT_LE(std::abs(x[0] - 0.5), R * std::sin(lattice.load_arc) + 1e-12);
    EXPECT_GT(x[1], 0.5);
  }
  const auto& corner = lattice.boundary_nodes.at("corner");
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_NEAR(lattice.node_position[std::size_t(corner[0])][0], 0.5, 1e-12);
  EXPECT_NEAR(lattice.node_position[std::size_t(corner[0])][1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(lattice.disk_radius, R);
}

TEST(CircularShapes, PlateWithHoleHasNoNodeInTheHoleAndItsCellsTileThePlate) {
  const double R = 0.2, s = 0.02;
  for (const auto type : {LatticeType::random, LatticeType::triangular}) {
    const auto lattice = shaped_lattice(type, LatticeShape::plate_with_hole, R, s);
    const Vec<2> c(0.5, 0.5);
    for (const auto& x : lattice.node_position) EXPECT_GE((x - c).norm(), R * (1 - 1e-12));
    const double area = 1 - M_PI * R * R;
    // Random: the circle's points bound the cells (measured 1e-15); triangular: a staircase
    // of nodes whose cells stop short of the circle (measured −1.1e-3 at h = 0.05).
    EXPECT_NEAR(total_volume(lattice) / area, 1, type == LatticeType::random ? 1e-6 : 5e-3);
    EXPECT_NEAR(lattice.volume(), area, 1e-15);
    const auto& hole = lattice.boundary_nodes.at("hole");
    EXPECT_FALSE(hole.empty());
    for (int n : hole) EXPECT_LT((lattice.node_position[std::size_t(n)] - c).norm(), R + 1.5 * s);
    // The box's sets are still there, with both bottom corners.
    const auto& right = lattice.boundary_nodes.at("corner-right");
    ASSERT_EQ(right.size(), 1u);
    EXPECT_DOUBLE_EQ(lattice.node_position[std::size_t(right[0])][0], 1.0);
    EXPECT_DOUBLE_EQ(lattice.node_position[std::size_t(right[0])][1], 0.0);
    // Facets are cut by the circle: each bond's facet centre stays out of the hole.
    for (const auto& f : lattice.bond_facet_center) EXPECT_GE((f - c).norm(), R * (1 - 1e-9));
  }
}

TEST(CircularShapes, RadiusOutOfRangeIsInputError) {
  LatticeParameters p;
  p.type = LatticeType::random;
  p.spacing = 0.02;
  RandomStream random(1, "lattice");
  p.shape = LatticeShape::disk;
  p.radius = 0.51;  // beyond the box
  EXPECT_THROW(build_lattice(make_box(0, 0, 1, 1), p, random), InputError);
  p.radius = 0.03;  // under two spacings
  EXPECT_THROW(build_lattice(make_box(0, 0, 1, 1), p, random), InputError);
  p.shape = LatticeShape::plate_with_hole;
  p.radius = 0.48;  // leaves less than two spacings to the faces
  EXPECT_THROW(build_lattice(make_box(0, 0, 1, 1), p, random), InputError);
}
