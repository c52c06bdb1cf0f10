#pragma once
// Test-only reference for the element and post-processing tests: a direct Eigen assembler and
// solver (SparseMatrix + SimplicialLDLT, independent of the Tpetra solver in lem_solver), and
// hand-built 2D lattices (the tests may not depend on the mesh library).
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "lattice/bond_stiffness.h"
#include "lattice/postprocess.h"

namespace forcechain::lattice::testing {

/// Global DOF of component `component` (0..dim−1 displacement, then rotations) of node `node`.
template <int dim>
int dof(int node, int component) {
  return node * dofs_per_node<dim> + component;
}

/// Solves K u = load with u fixed on the DOFs of `fixed` (eliminated), then post-processes.
/// Reference only: assembles with bond_stiffness, factorises with SimplicialLDLT.
template <int dim>
LatticeSolution<dim> reference_solve(const LatticeGeometry<dim>& lattice, const LemModel& model,
                                     const std::map<int, double>& fixed,
                                     const Eigen::VectorXd& load) {
  constexpr int dpn = dofs_per_node<dim>;
  const int n = static_cast<int>(lattice.nodes()) * dpn;
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t bond = 0; bond < lattice.bonds(); ++bond) {
    const BondMatrix<dim> k = bond_stiffness(lattice, bond, model);
    for (int i = 0; i < 2 * dpn; ++i)
      for (int j = 0; j < 2 * dpn; ++j)
        triplets.emplace_back(dof<dim>(lattice.bond_nodes[bond][i / dpn], i % dpn),
                              dof<dim>(lattice.bond_nodes[bond][j / dpn], j % dpn), k(i, j));
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(triplets.begin(), triplets.end());

  // Partition into free and fixed DOFs: K_ff u_f = f_f − K_fc u_c.
  std::vector<int> index(n, -1);
  int free = 0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const auto it = fixed.find(i);
    if (it == fixed.end())
      index[i] = free++;
    else
      u[i] = it->second;
  }
  const Eigen::VectorXd rhs_full = load - K * u;
  std::vector<Eigen::Triplet<double>> free_triplets;
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
      if (index[it.row()] >= 0 && index[it.col()] >= 0)
        free_triplets.emplace_back(index[it.row()], index[it.col()], it.value());
  Eigen::SparseMatrix<double> Kff(free, free);
  Kff.setFromTriplets(free_triplets.begin(), free_triplets.end());
  Eigen::VectorXd rhs(free);
  for (int i = 0; i < n; ++i)
    if (index[i] >= 0) rhs[index[i]] = rhs_full[i];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Kff);
  if (ldlt.info() != Eigen::Success)
    throw std::runtime_error("reference_solve: factorisation failed");
  const Eigen::VectorXd uf = ldlt.solve(rhs);
  for (int i = 0; i < n; ++i)
    if (index[i] >= 0) u[i] = uf[index[i]];

  LatticeSolution<dim> s;
  s.displacement.resize(lattice.nodes());
  s.rotation.resize(lattice.nodes());
  for (std::size_t a = 0; a < lattice.nodes(); ++a) {
    s.displacement[a] = u.template segment<dim>(a * dpn);
    s.rotation[a] = u.template segment<LatticeSolution<dim>::rotations>(a * dpn + dim);
  }
  s.relative_residual = (Kff * uf - rhs).norm() / std::max(rhs.norm(), 1e-300);
  s.converged = true;
  s.solver_description = "reference SimplicialLDLT";
  postprocess(lattice, model, s);
  return s;
}

/// Fixes u = G·x (and θ = ω, the rotation of G) on `nodes`.
inline void fix_affine(const LatticeGeometry<2>& lattice, const std::vector<int>& nodes,
                       const Mat<2>& G, std::map<int, double>& fixed) {
  const double omega = 0.5 * (G(1, 0) - G(0, 1));
  for (int a : nodes) {
    const Vec<2> u = G * lattice.node_position[a];
    fixed[dof<2>(a, 0)] = u.x();
    fixed[dof<2>(a, 1)] = u.y();
    fixed[dof<2>(a, 2)] = omega;
  }
}

/// A 2D lattice from points and a triangulation: bonds are the triangle edges, each bond's
/// facet joins the circumcentres of its triangles (the Voronoi facet when the triangulation
/// is Delaunay), or a circumcentre and the edge midpoint on the contour (a Voronoi cell
/// clipped by a straight contour). Facet pieces are signed, so the node cells (Σ of the
/// triangles (a, facet)) tile the triangulated region exactly. All nodes are matrix nodes and
/// all bonds matrix bonds; boundary sets are the caller's.
inline LatticeGeometry<2> triangulated_lattice(const std::vector<Vec<2>>& points,
                                               const std::vector<std::array<int, 3>>& triangles,
                                               double thickness) {
  auto circumcentre = [&](const std::array<int, 3>& t) {
    const Vec<2> a = points[t[0]], b = points[t[1]] - a, c = points[t[2]] - a;
    const double d = 2 * (b.x() * c.y() - b.y() * c.x());
    return Vec<2>(a.x() + (c.y() * b.squaredNorm() - b.y() * c.squaredNorm()) / d,
                  a.y() + (b.x() * c.squaredNorm() - c.x() * b.squaredNorm()) / d);
  };
  struct Edge {
    double signed_length = 0, first_piece = 0;
    int pieces = 0;
    Vec<2> m1 = Vec<2>::Zero();
  };
  std::map<std::pair<int, int>, Edge> edges;
  for (const auto& t : triangles) {
    const Vec<2> cc = circumcentre(t);
    for (int k = 0; k < 3; ++k) {
      const int p = t[k], q = t[(k + 1) % 3], r = t[(k + 2) % 3];
      const Vec<2> mid = 0.5 * (points[p] + points[q]), e = points[q] - points[p];
      Vec<2> m(-e.y(), e.x());
      m.normalize();
      if (m.dot(points[r] - mid) < 0) m = -m;  // towards the triangle's third vertex
      Edge& edge = edges[{std::min(p, q), std::max(p, q)}];
      const double s = (cc - mid).dot(m);
      if (edge.pieces == 0) {
        edge.m1 = m;
        edge.first_piece = s;
      }
      edge.signed_length += s;
      ++edge.pieces;
    }
  }
  // The facet is the segment of the bisector from (mid − s₂ m₁) to (mid + s₁ m₁).
  LatticeGeometry<2> g;
  g.thickness = thickness;
  g.node_position = points;
  g.node_phase.assign(points.size(), NodePhase::matrix);
  g.node_particle.assign(points.size(), -1);
  g.node_bridge.assign(points.size(), -1);
  g.node_volume.assign(points.size(), 0.0);
  for (const auto& [pq, edge] : edges) {
    const auto [p, q] = pq;
    const Vec<2> mid = 0.5 * (points[p] + points[q]);
    const double s1 = edge.first_piece;
    const double s2 = edge.signed_length - s1;  // second triangle's piece (0 on the contour)
    const double ell = edge.signed_length;
    if (!(ell > 0))
      throw std::runtime_error("triangulated_lattice: non-positive facet (not Delaunay)");
    const double L = (points[q] - points[p]).norm();
    g.bond_nodes.push_back({p, q});
    g.bond_kind.push_back(BondKind::matrix);
    g.bond_is_contact.push_back(false);
    g.bond_length.push_back(L);
    g.bond_area.push_back(ell * thickness);
    g.bond_facet_center.push_back(mid + 0.5 * (s1 - s2) * edge.m1);
    g.bond_facet_inertia.push_back(thickness * ell * ell * ell / 12);
    g.node_volume[p] += 0.25 * L * ell;  // triangle (node, facet): ½·ℓ·(L/2)
    g.node_volume[q] += 0.25 * L * ell;
  }
  return g;
}

/// Points and triangles of a triangular lattice of spacing h, rows j = 0..ny at y = j·h·√3/2:
/// even rows at x = i·h (i = 0..nx), odd rows at x = h/2 + i·h (i = 0..nx−1), and with
/// straight_sides also x = 0 and x = nx·h (half triangles close the rectangle
/// [0, nx·h] × [0, ny·h·√3/2]; without them every non-contour node is a regular lattice node
/// with six neighbours at distance h). Non-contour points are moved by a uniform random offset
/// in [−perturbation·h, perturbation·h]². Sets: bottom, top, left, right (each row's first and
/// last point; corners in two sets), "contour" (all of them) and "interior".
struct TriangularGrid {
  std::vector<Vec<2>> points;
  std::vector<std::array<int, 3>> triangles;
  std::map<std::string, std::vector<int>> sets;
  double width = 0, height = 0;
};

inline TriangularGrid triangular_grid(int nx, int ny, double h, double perturbation = 0,
                                      unsigned seed = 1, bool straight_sides = true) {
  TriangularGrid grid;
  const double dy = h * std::sqrt(3.0) / 2;
  grid.width = nx * h;
  grid.height = ny * dy;
  std::vector<std::vector<int>> rows(ny + 1);
  for (int j = 0; j <= ny; ++j) {
    std::vector<double> xs;
    if (j % 2 == 0)
      for (int i = 0; i <= nx; ++i) xs.push_back(i * h);
    else {
      if (straight_sides) xs.push_back(0);
      for (int i = 0; i < nx; ++i) xs.push_back(h / 2 + i * h);
      if (straight_sides) xs.push_back(nx * h);
    }
    for (double x : xs) {
      rows[j].push_back(static_cast<int>(grid.points.size()));
      grid.points.emplace_back(x, j * dy);
    }
  }
  // Zip consecutive rows into triangles, advancing along the row whose next point is nearer.
  for (int j = 0; j < ny; ++j) {
    const auto &B = rows[j], &T = rows[j + 1];
    std::size_t i = 0, k = 0;
    while (i + 1 < B.size() || k + 1 < T.size()) {
      // On a tie (the rows' last points) advance the row that lags behind: no obtuse triangle.
      bool advance_bottom = k + 1 >= T.size();
      if (i + 1 < B.size() && k + 1 < T.size()) {
        const double next_b = grid.points[B[i + 1]].x(), next_t = grid.points[T[k + 1]].x();
        advance_bottom = std::abs(next_b - next_t) < 1e-12 * h
                             ? grid.points[B[i]].x() < grid.points[T[k]].x()
                             : next_b < next_t;
      }
      if (advance_bottom) {
        grid.triangles.push_back({B[i], B[i + 1], T[k]});
        ++i;
      } else {
        grid.triangles.push_back({B[i], T[k + 1], T[k]});
        ++k;
      }
    }
  }
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-perturbation * h, perturbation * h);
  for (int j = 0; j <= ny; ++j)
    for (std::size_t i = 0; i < rows[j].size(); ++i) {
      const int a = rows[j][i];
      const bool left = i == 0, right = i + 1 == rows[j].size(), bottom = j == 0, top = j == ny;
      if (left) grid.sets["left"].push_back(a);
      if (right) grid.sets["right"].push_back(a);
      if (bottom) grid.sets["bottom"].push_back(a);
      if (top) grid.sets["top"].push_back(a);
      if (left || right || bottom || top)
        grid.sets["contour"].push_back(a);
      else {
        grid.sets["interior"].push_back(a);
        grid.points[a] += Vec<2>(offset(random), offset(random));
      }
    }
  return grid;
}

/// triangulated_lattice of a triangular_grid, with its box and its sets as boundary sets
/// ("interior" excepted).
inline LatticeGeometry<2> grid_lattice(const TriangularGrid& grid, double thickness) {
  LatticeGeometry<2> g = triangulated_lattice(grid.points, grid.triangles, thickness);
  g.box.min = Vec<2>::Zero();
  g.box.max = Vec<2>(grid.width, grid.height);
  for (const auto& [name, set] : grid.sets)
    if (name != "interior" && name != "contour") g.boundary_nodes[name] = set;
  return g;
}

}  // namespace forcechain::lattice::testing
