#pragma once
// A small 2D lattice built by hand for the solver tests: a regular triangular grid whose
// Voronoi cells are hexagons (facet ℓ = h/√3, cell area √3/2·h²), halved on the bottom and top
// rows where the cells are clipped by the box; and an independent reference solve (Eigen).
#include <Eigen/Sparse>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "core/lattice_geometry.h"
#include "lattice/bond_stiffness.h"
#include "lattice/lem_solver.h"

namespace forcechain::lattice::test {

/// nx × ny nodes, spacing h; nodes left of x_split (if given) are particle 0, the rest matrix.
inline LatticeGeometry<2> triangular_lattice(int nx, int ny, double h = 1.0,
                                             double x_split = -1e300) {
  LatticeGeometry<2> g;
  const double dy = h * std::sqrt(3.0) / 2, facet = h / std::sqrt(3.0), t = 1.0;
  g.thickness = t;
  auto id = [nx](int i, int j) { return j * nx + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec<2> x(i * h + (j % 2 ? h / 2 : 0.0), j * dy);
      g.node_position.push_back(x);
      const bool particle = x[0] < x_split;
      g.node_phase.push_back(particle ? NodePhase::particle : NodePhase::matrix);
      g.node_particle.push_back(particle ? 0 : -1);
      g.node_volume.push_back(dy * h * ((j == 0 || j == ny - 1) ? 0.5 : 1.0));
      g.node_bridge.push_back(-1);
    }
  g.box.min = Vec<2>(0, 0);
  g.box.max = Vec<2>((nx - 0.5) * h, (ny - 1) * dy);
  auto add = [&](int a, int b, bool clipped, double inward) {
    g.bond_nodes.push_back({a, b});
    const bool pa = g.node_phase[a] == NodePhase::particle,
               pb = g.node_phase[b] == NodePhase::particle;
    g.bond_kind.push_back(pa && pb ? BondKind::particle
                                   : (!pa && !pb ? BondKind::matrix : BondKind::interface));
    g.bond_is_contact.push_back(false);
    const Vec<2> d = g.node_position[b] - g.node_position[a];
    g.bond_length.push_back(d.norm());
    const double l = clipped ? facet / 2 : facet;
    g.bond_area.push_back(l * t);
    // A clipped facet keeps its inner half: its centroid moves inward by ℓ/4.
    g.bond_facet_center.push_back(0.5 * (g.node_position[a] + g.node_position[b]) +
                                  Vec<2>(0, clipped ? inward * facet / 4 : 0.0));
    g.bond_facet_inertia.push_back(t * l * l * l / 12);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const bool edge_row = j == 0 || j == ny - 1;
      if (i + 1 < nx) add(id(i, j), id(i + 1, j), edge_row, j == 0 ? 1.0 : -1.0);
      if (j + 1 < ny) {
        add(id(i, j), id(i, j + 1), false, 0);
        const int k = j % 2 ? i + 1 : i - 1;
        if (k >= 0 && k < nx) add(id(i, j), id(k, j + 1), false, 0);
      }
    }
  for (int i = 0; i < nx; ++i) {
    g.boundary_nodes["bottom"].push_back(id(i, 0));
    g.boundary_nodes["top"].push_back(id(i, ny - 1));
  }
  for (int j = 0; j < ny; ++j) {
    g.boundary_nodes["left"].push_back(id(0, j));
    g.boundary_nodes["right"].push_back(id(nx - 1, j));
  }
  g.boundary_nodes["corner"] = {0};
  return g;
}

/// Euler–Bernoulli beams with h = facet width; particle bonds `contrast` times stiffer.
inline LemModel beam_model(double contrast = 1) {
  LemModel model;
  model.matrix.youngs_modulus = 1e9;
  model.interface.youngs_modulus = 1e9;
  model.particle.youngs_modulus = 1e9 * contrast;
  return model;
}

/// Uniaxial compression (physics.md §2): bottom held vertically, the corner also horizontally
/// and in rotation, top displaced by −strain·H; optional total forces on the top.
inline std::vector<BoundaryCondition> compression(double top_displacement,
                                                  double top_shear_force = 0) {
  std::vector<BoundaryCondition> bc = {{"bottom", 1, LoadKind::displacement, 0.0},
                                       {"corner", 0, LoadKind::displacement, 0.0},
                                       {"corner", 2, LoadKind::displacement, 0.0},
                                       {"top", 1, LoadKind::displacement, top_displacement}};
  if (top_shear_force != 0) bc.push_back({"top", 0, LoadKind::force, top_shear_force});
  return bc;
}

/// Independent reference: global K from `stiffness` in Eigen, constrained DOFs eliminated,
/// sparse LDLᵀ. Returns the full DOF vector (u_x, u_y, θ per node in 2D; u, θ in 3D).
template <int dim>
Eigen::VectorXd reference_solution(const LatticeGeometry<dim>& g,
                                   const BondStiffnessFunction<dim>& stiffness,
                                   const std::vector<BoundaryCondition>& bcs) {
  constexpr int dpn = dofs_per_node<dim>;
  const int n = static_cast<int>(g.nodes()) * dpn;
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t b = 0; b < g.bonds(); ++b) {
    const BondMatrix<dim> k = stiffness(b);
    int dof[2 * dpn];
    for (int end = 0; end < 2; ++end)
      for (int c = 0; c < dpn; ++c) dof[end * dpn + c] = dpn * g.bond_nodes[b][end] + c;
    for (int i = 0; i < 2 * dpn; ++i)
      for (int j = 0; j < 2 * dpn; ++j) entries.emplace_back(dof[i], dof[j], k(i, j));
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n), u = Eigen::VectorXd::Zero(n);
  std::vector<bool> fixed(n, false);
  for (const auto& bc : bcs)
    for (int node : g.boundary_nodes.at(bc.set)) {
      const int d = dpn * node + bc.component;
      if (bc.kind == LoadKind::displacement) {
        fixed[d] = true;
        u[d] = bc.value;
      } else {
        f[d] += bc.value / g.boundary_nodes.at(bc.set).size();
      }
    }
  std::vector<int> free_index(n, -1);
  int nf = 0;
  for (int d = 0; d < n; ++d)
    if (!fixed[d]) free_index[d] = nf++;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  std::vector<Eigen::Triplet<double>> kff;
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      const int r = static_cast<int>(it.row()), col = static_cast<int>(it.col());
      if (fixed[r]) continue;
      if (fixed[col])
        rhs[free_index[r]] -= it.value() * u[col];
      else
        kff.emplace_back(free_index[r], free_index[col], it.value());
    }
  for (int d = 0; d < n; ++d)
    if (!fixed[d]) rhs[free_index[d]] += f[d];
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(kff.begin(), kff.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd uf = ldlt.solve(rhs);
  for (int d = 0; d < n; ++d)
    if (!fixed[d]) u[d] = uf[free_index[d]];
  return u;
}

/// The same with the bonds of `model` (bond_stiffness).
inline Eigen::VectorXd reference_solution(const LatticeGeometry<2>& g, const LemModel& model,
                                          const std::vector<BoundaryCondition>& bcs) {
  return reference_solution<2>(
      g, [&](std::size_t b) { return bond_stiffness(g, b, model); }, bcs);
}

/// The solution's DOFs in the order of reference_solution.
template <int dim>
Eigen::VectorXd dofs_of(const LatticeSolution<dim>& s) {
  constexpr int dpn = dofs_per_node<dim>;
  Eigen::VectorXd u(dpn * s.displacement.size());
  for (std::size_t i = 0; i < s.displacement.size(); ++i) {
    u.segment<dim>(dpn * i) = s.displacement[i];
    u.segment<dpn - dim>(dpn * i + dim) = s.rotation[i];
  }
  return u;
}

/// max |a − b| / max |b|, translations and rotations separately (they have different units);
/// DOFs of `dim` (2: u_x, u_y, θ per node; 3: u, θ).
inline double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int dim = 2) {
  const int dpn = dim == 2 ? 3 : 6;
  double worst = 0;
  for (int part = 0; part < 2; ++part) {
    double diff = 0, scale = 0;
    for (int i = 0; i < a.size(); ++i) {
      const bool rotation = i % dpn >= dim;
      if (rotation != (part == 1)) continue;
      diff = std::max(diff, std::abs(a[i] - b[i]));
      scale = std::max(scale, std::abs(b[i]));
    }
    if (scale > 0) worst = std::max(worst, diff / scale);
  }
  return worst;
}

/// Half particle, half matrix (split at mid-width), contrast 100, compressed and sheared,
/// solved to 1e-10 with forcechain's defaults (first) and with MueLu's own `component` (the
/// SolverParameters flag that selects it) instead (second).
inline std::pair<LatticeSolution<2>, LatticeSolution<2>> solve_ours_and_muelus(
    int n, MPI_Comm comm, bool SolverParameters::*component) {
  const auto g = triangular_lattice(n, n, 1.0, 0.5 * n);
  SolverParameters ours, muelus;
  ours.tolerance = muelus.tolerance = 1e-10;
  muelus.*component = true;
  Timings timings;
  const auto bcs = compression(-1e-3, 1e5);
  return {solve_lem(g, beam_model(100), bcs, ours, comm, timings, Reporter(true)),
          solve_lem(g, beam_model(100), bcs, muelus, comm, timings, Reporter(true))};
}

/// forcechain's strength graph (first) and MueLu's (second).
inline std::pair<LatticeSolution<2>, LatticeSolution<2>> solve_with_both_graphs(int n,
                                                                                MPI_Comm comm) {
  return solve_ours_and_muelus(n, comm, &SolverParameters::muelu_reference_graph);
}

/// forcechain's finest level on node blocks (first) and MueLu's own (second).
inline std::pair<LatticeSolution<2>, LatticeSolution<2>> solve_with_both_fine_levels(
    int n, MPI_Comm comm) {
  return solve_ours_and_muelus(n, comm, &SolverParameters::muelu_fine_level);
}

/// n × n × n nodes of a cubic lattice, spacing 1, each bonded to its neighbours along x, y and
/// z; nodes left of mid-width are particle 0, the rest matrix. Sets "bottom" (z = 0) and "top".
inline LatticeGeometry<3> cubic_lattice(int n) {
  LatticeGeometry<3> g;
  auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        g.node_position.emplace_back(i, j, k);
        const bool particle = 2 * i < n;
        g.node_phase.push_back(particle ? NodePhase::particle : NodePhase::matrix);
        g.node_particle.push_back(particle ? 0 : -1);
        g.node_volume.push_back(1.0);
        if (k == 0) g.boundary_nodes["bottom"].push_back(id(i, j, k));
        if (k == n - 1) g.boundary_nodes["top"].push_back(id(i, j, k));
      }
  g.box.max = Vec<3>::Constant(n - 1.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& [di, dj, dk] : {std::array{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) {
          if (i + di >= n || j + dj >= n || k + dk >= n) continue;
          const int a = id(i, j, k), b = id(i + di, j + dj, k + dk);
          g.bond_nodes.push_back({a, b});
          const bool pa = g.node_phase[a] == NodePhase::particle,
                     pb = g.node_phase[b] == NodePhase::particle;
          g.bond_kind.push_back(pa && pb ? BondKind::particle
                                         : (!pa && !pb ? BondKind::matrix : BondKind::interface));
          g.bond_length.push_back(1.0);
        }
  return g;
}

/// A 3D bond of energy ½ k |δu|² + ½ k_r |δθ|², δu = u_b − u_a + (x_b − x_a) × (θ_a + θ_b)/2,
/// δθ = θ_b − θ_a: zero for every rigid motion (u = t + ω × x, θ = ω: the six modes of the
/// solver's near-nullspace), positive for every other. Not an element of physics.md: a
/// stiffness with the 3D DOFs and null space of the frame elements, for the solver alone.
inline BondMatrix<3> rigid_invariant_bond(const Vec<3>& a, const Vec<3>& b, double k,
                                          double k_rotation) {
  const Vec<3> L = b - a;
  Eigen::Matrix3d cross;  // cross·v = L × v
  cross << 0, -L.z(), L.y(), L.z(), 0, -L.x(), -L.y(), L.x(), 0;
  Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  B.block<3, 3>(0, 0) = -I;
  B.block<3, 3>(0, 3) = 0.5 * cross;
  B.block<3, 3>(0, 6) = I;
  B.block<3, 3>(0, 9) = 0.5 * cross;
  B.block<3, 3>(3, 3) = -I;
  B.block<3, 3>(3, 9) = I;
  Eigen::Matrix<double, 6, 1> d;
  d << k, k, k, k_rotation, k_rotation, k_rotation;
  return B.transpose() * d.asDiagonal() * B;
}

/// The bonds of cubic_lattice: k = 1e9 N/m in the matrix, `contrast` times that where a bond
/// touches the particle; k_r = k·(0.1 m)².
inline BondStiffnessFunction<3> cubic_bonds(const LatticeGeometry<3>& g, double contrast) {
  return [&g, contrast](std::size_t bond) {
    const double k = g.bond_kind[bond] == BondKind::matrix ? 1e9 : 1e9 * contrast;
    const auto [a, b] = g.bond_nodes[bond];
    return rigid_invariant_bond(g.node_position[a], g.node_position[b], k, 1e-2 * k);
  };
}

/// The bottom held (all six components), the top compressed by 1e-3 m and pushed along x by
/// 1e5 N in total.
inline std::vector<BoundaryCondition> cubic_compression() {
  std::vector<BoundaryCondition> bc;
  for (int c = 0; c < 6; ++c) bc.push_back({"bottom", c, LoadKind::displacement, 0.0});
  bc.push_back({"top", 2, LoadKind::displacement, -1e-3});
  bc.push_back({"top", 0, LoadKind::force, 1e5});
  return bc;
}

/// cubic_lattice(n) at contrast 100 under cubic_compression, solved to 1e-10 with forcechain's
/// finest level on node blocks (first) and MueLu's own (second).
inline std::pair<LatticeSolution<3>, LatticeSolution<3>> solve_3d_with_both_fine_levels(
    int n, MPI_Comm comm) {
  const auto g = cubic_lattice(n);
  SolverParameters ours, muelus;
  ours.tolerance = muelus.tolerance = 1e-10;
  muelus.muelu_fine_level = true;
  Timings timings;
  const auto stiffness = cubic_bonds(g, 100);
  const auto bcs = cubic_compression();
  return {solve_lem_displacements(g, stiffness, bcs, ours, comm, timings, Reporter(true)),
          solve_lem_displacements(g, stiffness, bcs, muelus, comm, timings, Reporter(true))};
}

}  // namespace forcechain::lattice::test
