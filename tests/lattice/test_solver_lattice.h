#pragma once
// A small 2D lattice built by hand for the solver tests: a regular triangular grid whose
// Voronoi cells are hexagons (facet ℓ = h/√3, cell area √3/2·h²), halved on the bottom and top
// rows where the cells are clipped by the box; and an independent reference solve (Eigen).
#include <Eigen/Sparse>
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

/// Independent reference: global K from bond_stiffness in Eigen, constrained DOFs eliminated,
/// sparse LDLᵀ. Returns the full DOF vector (u_x, u_y, θ per node).
inline Eigen::VectorXd reference_solution(const LatticeGeometry<2>& g, const LemModel& model,
                                          const std::vector<BoundaryCondition>& bcs) {
  const int n = static_cast<int>(g.nodes()) * 3;
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t b = 0; b < g.bonds(); ++b) {
    const auto k = bond_stiffness(g, b, model);
    const int dof[6] = {3 * g.bond_nodes[b][0],     3 * g.bond_nodes[b][0] + 1,
                        3 * g.bond_nodes[b][0] + 2, 3 * g.bond_nodes[b][1],
                        3 * g.bond_nodes[b][1] + 1, 3 * g.bond_nodes[b][1] + 2};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) entries.emplace_back(dof[i], dof[j], k(i, j));
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n), u = Eigen::VectorXd::Zero(n);
  std::vector<bool> fixed(n, false);
  for (const auto& bc : bcs)
    for (int node : g.boundary_nodes.at(bc.set)) {
      const int d = 3 * node + bc.component;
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

/// The solution's DOFs in the order of reference_solution.
inline Eigen::VectorXd dofs_of(const LatticeSolution<2>& s) {
  Eigen::VectorXd u(3 * s.displacement.size());
  for (std::size_t i = 0; i < s.displacement.size(); ++i) {
    u[3 * i] = s.displacement[i][0];
    u[3 * i + 1] = s.displacement[i][1];
    u[3 * i + 2] = s.rotation[i][0];
  }
  return u;
}

/// max |a − b| / max |b|, translations and rotations separately (they have different units).
inline double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double worst = 0;
  for (int part = 0; part < 2; ++part) {
    double diff = 0, scale = 0;
    for (int i = 0; i < a.size(); ++i) {
      const bool rotation = i % 3 == 2;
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

}  // namespace forcechain::lattice::test
