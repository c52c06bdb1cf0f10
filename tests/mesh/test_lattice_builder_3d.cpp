// 3D lattice construction: the Voronoi polyhedra against exact identities (closed cells, the
// divergence theorem, the tiling of the box), the random points against their rejection
// distance, and the FCC lattice against the rhombic dodecahedron.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/errors.h"
#include "lattice_test_util.h"
#include "mesh/lattice_builder.h"
#include "mesh/lattice_compaction.h"
#include "mesh/solid_domain.h"

using namespace forcechain;
using namespace forcechain::mesh;

namespace {

using mesh::testing::make_box;
using mesh::testing::random_lattice;

// The FCC lattice of `cells` cubes of side √2 h per axis from `origin`: sites on every face.
LatticeGeometry<3> fcc_lattice(double h, int cells, const Vec<3>& origin) {
  LatticeParameters p;
  p.type = LatticeType::fcc;
  p.spacing = h;
  RandomStream random(1, "lattice");
  const Vec<3> side = Vec<3>::Constant(cells * std::sqrt(2.0) * h);
  return build_lattice(make_box<3>(origin, origin + side), p, random);
}

// The faces of a node's polyhedron, as lists of indices into cell_vertices.
std::vector<std::vector<int>> faces_of(const LatticeGeometry<3>& lattice, std::size_t node) {
  const auto& stream = lattice.node_cell_faces[node];
  std::vector<std::vector<int>> faces;
  std::size_t k = 1;
  for (int f = 0; f < stream.at(0); ++f) {
    const int n = stream.at(k++);
    faces.emplace_back(stream.begin() + long(k), stream.begin() + long(k) + n);
    k += std::size_t(n);
  }
  EXPECT_EQ(k, stream.size());
  return faces;
}

// Area × outward unit normal of a planar polygon (fan from its first vertex).
Vec<3> area_vector(const LatticeGeometry<3>& lattice, const std::vector<int>& face) {
  const auto& v = lattice.cell_vertices;
  Vec<3> twice = Vec<3>::Zero();
  for (std::size_t k = 1; k + 1 < face.size(); ++k)
    twice += (v[std::size_t(face[k])] - v[std::size_t(face[0])])
                 .cross(v[std::size_t(face[k + 1])] - v[std::size_t(face[0])]);
  return 0.5 * twice;
}

Vec<3> vertex_mean(const LatticeGeometry<3>& lattice, const std::vector<int>& face) {
  Vec<3> sum = Vec<3>::Zero();
  for (int i : face) sum += lattice.cell_vertices[std::size_t(i)];
  return sum / double(face.size());
}

// True if every vertex of the face lies on one of the box's planes (a face on the box).
bool on_the_box(const LatticeGeometry<3>& lattice, const std::vector<int>& face) {
  for (int d = 0; d < 3; ++d)
    for (double bound : {lattice.box.min[d], lattice.box.max[d]})
      if (std::all_of(face.begin(), face.end(),
                      [&](int i) { return lattice.cell_vertices[std::size_t(i)][d] == bound; }))
        return true;
  return false;
}

double total_volume(const LatticeGeometry<3>& lattice) {
  long double sum = 0;  // thousands of equal FCC cells: a plain double sum drifts by ~1e-13
  for (double v : lattice.node_volume) sum += v;
  return double(sum);
}

// The planes a point lies on exactly.
int planes_on(const Box<3>& box, const Vec<3>& x) {
  int n = 0;
  for (int d = 0; d < 3; ++d) n += (x[d] == box.min[d]) + (x[d] == box.max[d]);
  return n;
}

}  // namespace

TEST(RandomLattice3D, CellsAreClosedPolyhedraThatTileTheBox) {
  // Each cell is a closed polyhedron (Σ_f A_f n_f = 0), its volume by the divergence theorem
  // (Σ_f (c_f − x_a)·A_f n_f / 3, about the node to keep the rounding at the cell's size)
  // equals node_volume (pyramids A·L/6 on the bisector planes), its vertices lie in the box,
  // and the cells tile the box. Rounding is ~1e-15 of each; the tolerances are 1e-12, which
  // also bounds what the dropped degenerate facets (area ≤ 1e-12 s²) leave open. Saturated,
  // and far from it (20 trials: larger holes, a wider mirror band).
  const Box<3> box = make_box<3>(Vec<3>(-1, 0.5, 2), Vec<3>(-0.2, 1.1, 2.7));
  const double s = 0.05;
  for (std::size_t failures : {std::size_t(2000), std::size_t(20)}) {
    const auto lattice = random_lattice(box, s, 7, failures);
    ASSERT_GT(lattice.nodes(), 900u);
    ASSERT_EQ(lattice.node_cell_faces.size(), lattice.nodes());
    EXPECT_NEAR(total_volume(lattice) / box.volume(), 1.0, 1e-12);
    EXPECT_NEAR(lattice.domain_volume_error, 0, 1e-12);
    for (std::size_t a = 0; a < lattice.nodes(); ++a) {
      const Vec<3>& x = lattice.node_position[a];
      const auto faces = faces_of(lattice, a);
      ASSERT_GE(faces.size(), 4u);
      ASSERT_GT(lattice.node_volume[a], 0);
      Vec<3> closure = Vec<3>::Zero();
      double divergence = 0;
      for (const auto& face : faces) {
        ASSERT_GE(face.size(), 3u);
        ASSERT_EQ(std::set<int>(face.begin(), face.end()).size(), face.size())
            << "a face repeats a vertex (node " << a << ")";
        const Vec<3> area = area_vector(lattice, face);
        ASSERT_GT(area.norm(), 1e-12 * s * s);
        closure += area;
        divergence += (vertex_mean(lattice, face) - x).dot(area) / 3;
        for (int i : face)
          ASSERT_TRUE(box.contains(lattice.cell_vertices[std::size_t(i)], 1e-12 * s));
      }
      ASSERT_LT(closure.norm(), 1e-12 * s * s) << "node " << a;
      ASSERT_NEAR(divergence / lattice.node_volume[a], 1, 1e-12) << "node " << a;
    }
  }
}

TEST(RandomLattice3D, BondsAreTheSharedFacetsOfTheCells) {
  // For each node, its bonds' facets (area A_ab along the bond, away from the node) and its
  // cell's faces on the box close its cell: Σ = 0 to 1e-12 s². Each facet lies on the bisector
  // plane (its centroid equidistant from both nodes, 1e-12 s); its second moment has no part
  // along the normal and its smaller principal value is bond_facet_inertia (1e-12 of the
  // trace); the polar moment is at least a disk's, A²/2π (an isoperimetric bound).
  const Box<3> box = make_box<3>(Vec<3>(0, 0, 0), Vec<3>(0.7, 0.5, 0.6));
  const double s = 0.05;
  const auto lattice = random_lattice(box, s, 11);
  ASSERT_EQ(lattice.bond_facet_second_moment.size(), lattice.bonds());
  std::vector<Vec<3>> closure(lattice.nodes(), Vec<3>::Zero());
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    ASSERT_LT(a, b);
    if (k > 0) {
      ASSERT_LT(lattice.bond_nodes[k - 1], lattice.bond_nodes[k]);  // sorted by (a, b)
    }
    const Vec<3>& xa = lattice.node_position[std::size_t(a)];
    const Vec<3>& xb = lattice.node_position[std::size_t(b)];
    const double area = lattice.bond_area[k];
    ASSERT_GT(area, 1e-12 * s * s);
    EXPECT_NEAR(lattice.bond_length[k], (xb - xa).norm(), 1e-15);
    const Vec<3> n = (xb - xa).normalized();
    closure[std::size_t(a)] += area * n;
    closure[std::size_t(b)] -= area * n;
    const Vec<3>& c = lattice.bond_facet_center[k];
    EXPECT_NEAR((c - xa).norm(), (c - xb).norm(), 1e-12 * s);
    const Mat<3>& m = lattice.bond_facet_second_moment[k];
    const double trace = m.trace();
    EXPECT_NEAR((m - m.transpose()).norm(), 0, 1e-15 * trace);
    EXPECT_NEAR(n.dot(m * n), 0, 1e-12 * trace);
    const Eigen::SelfAdjointEigenSolver<Mat<3>> principal(m);
    EXPECT_NEAR(lattice.bond_facet_inertia[k], principal.eigenvalues()[1], 1e-12 * trace);
    EXPECT_GE(trace, area * area / (2 * M_PI) * (1 - 1e-12));
  }
  for (std::size_t a = 0; a < lattice.nodes(); ++a) {
    for (const auto& face : faces_of(lattice, a))
      if (on_the_box(lattice, face)) closure[a] += area_vector(lattice, face);
    ASSERT_LT(closure[a].norm(), 1e-12 * s * s) << "node " << a;
  }
}

TEST(RandomLattice3D, RespectsTheRejectionDistance) {
  // Brute force over all pairs: a bulk point is ≥ s from every other point; two points of the
  // faces are ≥ s/√2 apart (the faces' own random addition, denser so that only their nodes'
  // cells reach the faces); the edges' points are L/⌈L/s⌉ apart. So is every bond with a bulk
  // node at least s long.
  const Box<3> box = make_box<3>(Vec<3>(0, 0, 0), Vec<3>(0.5, 0.4, 0.3));
  const double s = 0.05;
  const auto lattice = random_lattice(box, s, 3);
  std::vector<bool> on_edge(lattice.nodes()), on_face(lattice.nodes());
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    on_edge[n] = planes_on(box, lattice.node_position[n]) >= 2;
    on_face[n] = planes_on(box, lattice.node_position[n]) >= 1;
  }
  double edge_spacing = s;
  for (int d = 0; d < 3; ++d)
    edge_spacing = std::min(edge_spacing, box.extent()[d] / std::ceil(box.extent()[d] / s));
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    for (std::size_t b = a + 1; b < lattice.nodes(); ++b) {
      const double d = (lattice.node_position[a] - lattice.node_position[b]).norm();
      const double least = on_edge[a] && on_edge[b]   ? edge_spacing
                           : on_face[a] && on_face[b] ? std::min(edge_spacing, s / std::sqrt(2.0))
                                                      : s;
      ASSERT_GE(d, least * (1 - 1e-12)) << a << " " << b;
    }
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    if (!on_face[std::size_t(a)] || !on_face[std::size_t(b)]) {
      ASSERT_GE(lattice.bond_length[k], s * (1 - 1e-12));
    }
  }
}

TEST(RandomLattice3D, OnlyAFacesNodesHaveCellsOnIt) {
  // A bulk node's cell never reaches a face of the box (the faces' nodes are s/√2 apart and the
  // bulk's ≥ s from them): the faces' loads go to their sets' nodes, as a uniform strain on a
  // lattice of facet springs with α = 1 needs to be exact. Brute force over every cell face.
  const Box<3> box = make_box<3>(Vec<3>(0, 0, 0), Vec<3>(0.5, 0.4, 0.3));
  const auto lattice = random_lattice(box, 0.04, 8);
  std::size_t on_box = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    for (const auto& face : faces_of(lattice, a))
      if (on_the_box(lattice, face)) {
        ++on_box;
        ASSERT_GE(planes_on(box, lattice.node_position[a]), 1) << "bulk node " << a;
      }
  EXPECT_GT(on_box, 100u);
}

// Removing a node keeps every other node's cell: the 2D polygon and the 3D polyhedron (in the
// compacted order), which cells.vtu and the report draw.
template <int dim>
void compaction_keeps_the_cells() {
  Box<dim> box;
  box.max = Vec<dim>::Constant(0.3);
  auto lattice = random_lattice<dim>(box, 0.05, 4);
  const auto before = lattice;
  const std::size_t removed = lattice.nodes() / 2;
  std::vector<bool> keep(lattice.nodes(), true);
  keep[removed] = false;
  compact_lattice(lattice, keep, {}, true);
  ASSERT_EQ(lattice.nodes(), before.nodes() - 1);
  for (std::size_t a = 0; a < lattice.nodes(); ++a) {
    const std::size_t old = a < removed ? a : a + 1;
    if constexpr (dim == 2) {
      ASSERT_GE(lattice.node_cell[a].size(), 3u) << "node " << a;
      ASSERT_EQ(lattice.node_cell[a], before.node_cell[old]) << "node " << a;
    } else {
      ASSERT_GE(lattice.node_cell_faces[a].size(), 17u) << "node " << a;  // ≥ 4 triangles
      ASSERT_EQ(lattice.node_cell_faces[a], before.node_cell_faces[old]) << "node " << a;
    }
  }
}

TEST(LatticeCompaction, KeepsTheCellsOfTheNodesItKeeps2D) { compaction_keeps_the_cells<2>(); }
TEST(LatticeCompaction, KeepsTheCellsOfTheNodesItKeeps3D) { compaction_keeps_the_cells<3>(); }

TEST(RandomLattice3D, BoundarySetsHoldTheNodesOnEachFace) {
  // Each face's set is exactly the nodes on that plane (brute force), z vertical; "corner" is
  // the bottom node nearest the (x min, y min) edge, here the box corner itself (a node), and
  // "corner-right" the one at (x max, y min, z min).
  const Box<3> box = make_box<3>(Vec<3>(0.1, -0.2, 0.3), Vec<3>(0.6, 0.2, 0.65));
  const auto lattice = random_lattice(box, 0.05, 5);
  const std::pair<const char*, std::pair<int, bool>> faces[] = {
      {"left", {0, false}}, {"right", {0, true}},   {"front", {1, false}},
      {"back", {1, true}},  {"bottom", {2, false}}, {"top", {2, true}}};
  for (const auto& [name, plane] : faces) {
    const auto [d, high] = plane;
    std::vector<int> expected;
    for (std::size_t n = 0; n < lattice.nodes(); ++n)
      if (lattice.node_position[n][d] == (high ? box.max[d] : box.min[d]))
        expected.push_back(int(n));
    EXPECT_GT(expected.size(), 20u) << name;
    EXPECT_EQ(lattice.boundary_nodes.at(name), expected) << name;
  }
  const auto& bottom = lattice.boundary_nodes.at("bottom");
  int nearest = bottom.front();
  for (int n : bottom) {
    const auto& x = lattice.node_position[std::size_t(n)];
    const auto& y = lattice.node_position[std::size_t(nearest)];
    if (x[0] + x[1] < y[0] + y[1]) nearest = n;
  }
  ASSERT_EQ(lattice.boundary_nodes.at("corner"), std::vector<int>{nearest});
  EXPECT_EQ(lattice.node_position[std::size_t(nearest)], box.min);
  ASSERT_EQ(lattice.boundary_nodes.at("corner-right").size(), 1u);
  EXPECT_EQ(lattice.node_position[std::size_t(lattice.boundary_nodes.at("corner-right")[0])],
            Vec<3>(box.max[0], box.min[1], box.min[2]));
}

TEST(RandomLattice3D, RepeatsForASeed) {
  const Box<3> box = make_box<3>(Vec<3>(0, 0, 0), Vec<3>(0.4, 0.4, 0.4));
  const auto a = random_lattice(box, 0.06, 5), b = random_lattice(box, 0.06, 5),
             c = random_lattice(box, 0.06, 6);
  EXPECT_EQ(a.node_position, b.node_position);
  EXPECT_EQ(a.bond_nodes, b.bond_nodes);
  EXPECT_EQ(a.bond_area, b.bond_area);
  EXPECT_EQ(a.node_cell_faces, b.node_cell_faces);
  EXPECT_EQ(a.cell_vertices, b.cell_vertices);
  EXPECT_NE(a.node_position, c.node_position);
}

TEST(FccLattice, InteriorCellsAreRhombicDodecahedra) {
  // FCC with nearest-neighbour distance h (cube side a = √2 h): each interior node has 12
  // bonds of length h, and its cell is the rhombic dodecahedron of volume a³/4 = h³/√2. A face
  // (normal to a bond t) is a rhombus with vertices at two octahedral holes (diagonal d1 = h,
  // along e1 ⊥ t in the bond's cube face) and two tetrahedral holes (d2 = a/2 = h/√2, along the
  // cube axis e2 ⊥ t): area d1 d2 / 2 = h²/(2√2), second moments d2 d1³/48 along e1 and
  // d1 d2³/48 along e2. The Delaunay edges across the octahedra (length √2 h, facets that
  // collapse to a point) are no bonds: every bond is a nearest-neighbour pair, and each such
  // pair is a bond. Tolerances 1e-12 of h's powers (rounding ~1e-15).
  const double h = 0.1, d1 = h, d2 = h / std::sqrt(2.0);
  const int cells = 4;
  const auto lattice = fcc_lattice(h, cells, Vec<3>(0.3, -0.2, 1.0));
  const Box<3>& box = lattice.box;
  EXPECT_EQ(lattice.nodes(), std::size_t((std::pow(2 * cells + 1, 3) + 1) / 2));
  EXPECT_NEAR(total_volume(lattice) / box.volume(), 1.0, 1e-12);

  std::size_t neighbour_pairs = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    for (std::size_t b = a + 1; b < lattice.nodes(); ++b)
      neighbour_pairs +=
          std::abs((lattice.node_position[a] - lattice.node_position[b]).norm() - h) < 1e-9 * h;
  EXPECT_EQ(lattice.bonds(), neighbour_pairs);
  for (double length : lattice.bond_length) ASSERT_NEAR(length, h, 1e-12 * h);

  std::vector<int> degree(lattice.nodes(), 0);
  for (const auto& [a, b] : lattice.bond_nodes) ++degree[std::size_t(a)], ++degree[std::size_t(b)];
  // A node at least h from every face has a whole cell, and so have its neighbours' facets.
  std::vector<bool> interior(lattice.nodes());
  std::size_t n_interior = 0;
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    interior[n] = box.contains(lattice.node_position[n], -h * (1 - 1e-9));
    if (!interior[n]) continue;
    ++n_interior;
    EXPECT_EQ(degree[n], 12);
    EXPECT_NEAR(lattice.node_volume[n], h * h * h / std::sqrt(2.0), 1e-12 * h * h * h);
    EXPECT_EQ(faces_of(lattice, n).size(), 12u);
  }
  EXPECT_EQ(n_interior, std::size_t((std::pow(5, 3) + 1) / 2));  // layers 2 … 6 of h/√2
  std::size_t interior_bonds = 0;
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    if (!interior[std::size_t(a)] && !interior[std::size_t(b)]) continue;
    ++interior_bonds;
    const Vec<3>& xa = lattice.node_position[std::size_t(a)];
    const Vec<3>& xb = lattice.node_position[std::size_t(b)];
    const Vec<3> t = (xb - xa).normalized();
    int axis = 0;  // the cube axis normal to the bond
    while (std::abs(t[axis]) > 0.5) ++axis;
    const Vec<3> e2 = Vec<3>::Unit(axis), e1 = e2.cross(t);
    const Mat<3> exact = d2 * std::pow(d1, 3) / 48 * e1 * e1.transpose() +
                         d1 * std::pow(d2, 3) / 48 * e2 * e2.transpose();
    EXPECT_NEAR(lattice.bond_area[k], d1 * d2 / 2, 1e-12 * h * h);
    EXPECT_NEAR(lattice.bond_area[k], h * h / (2 * std::sqrt(2.0)), 1e-12 * h * h);
    EXPECT_NEAR((lattice.bond_facet_second_moment[k] - exact).cwiseAbs().maxCoeff(), 0,
                1e-12 * std::pow(h, 4));
    EXPECT_NEAR(lattice.bond_facet_inertia[k], d1 * std::pow(d2, 3) / 48, 1e-12 * std::pow(h, 4));
    EXPECT_NEAR((lattice.bond_facet_center[k] - 0.5 * (xa + xb)).norm(), 0, 1e-12 * h);
  }
  EXPECT_GT(interior_bonds, 12 * n_interior / 2);
}

TEST(FccLattice, CellsAreClosedAndTheCornerIsTheBoxCorner) {
  // The cells at the faces, edges and corners are the dodecahedra cut by the box's planes: the
  // same identities as the random lattice's (1e-12); a corner node's cell is 1/8 of its
  // dodecahedron.
  const double h = 0.05;
  const auto lattice = fcc_lattice(h, 3, Vec<3>(0, 0, 0));
  const Box<3>& box = lattice.box;
  for (std::size_t a = 0; a < lattice.nodes(); ++a) {
    Vec<3> closure = Vec<3>::Zero();
    double divergence = 0;
    for (const auto& face : faces_of(lattice, a)) {
      const Vec<3> area = area_vector(lattice, face);
      closure += area;
      divergence += (vertex_mean(lattice, face) - lattice.node_position[a]).dot(area) / 3;
    }
    ASSERT_LT(closure.norm(), 1e-12 * h * h) << a;
    ASSERT_NEAR(divergence / lattice.node_volume[a], 1, 1e-12) << a;
  }
  const auto& corner = lattice.boundary_nodes.at("corner");
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_EQ(lattice.node_position[std::size_t(corner[0])], box.min);
  EXPECT_NEAR(lattice.node_volume[std::size_t(corner[0])], h * h * h / std::sqrt(2.0) / 8,
              1e-12 * h * h * h);
  for (const char* name : {"left", "right", "bottom", "top", "back", "front"})
    EXPECT_EQ(lattice.boundary_nodes.at(name).size(), std::size_t((7 * 7 + 1) / 2)) << name;
}

TEST(Lattice3D, RejectsWhatIsNot3D) {
  // The triangular lattice is 2D, FCC 3D; the circular shapes and the conforming solid are 2D.
  const Box<3> box = make_box<3>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
  RandomStream random(1, "lattice");
  LatticeParameters p;
  p.spacing = 0.1;
  p.type = LatticeType::triangular;
  EXPECT_THROW(build_lattice(box, p, random), InputError);
  p.type = LatticeType::random;
  p.shape = LatticeShape::disk;
  p.radius = 0.4;
  EXPECT_THROW(build_lattice(box, p, random), InputError);
  p.shape = LatticeShape::box;
  Packing<2> packing;
  packing.box.max = Vec<2>(1, 1);
  packing.add(Vec<2>(0.5, 0.5), 0.2);
  const SolidDomain solid(packing, packing.box, {}, 0);
  p.solid = &solid;
  EXPECT_THROW(build_lattice(box, p, random), InputError);
  LatticeParameters fcc;
  fcc.type = LatticeType::fcc;
  fcc.spacing = 0.1;
  Box<2> square;
  EXPECT_THROW(build_lattice(square, fcc, random), InputError);
}
