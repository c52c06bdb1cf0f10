// The LEM solver against an independent direct solve (Eigen LDLᵀ of the same bonds) and
// against Amesos2; the true residual; stiffness contrast between two halves and between
// stiff disks and a soft matrix (bounded iterations up to contrast 10^6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_solver_lattice.h"

namespace forcechain::lattice {
namespace {

using test::beam_model;
using test::compression;
using test::triangular_lattice;

LatticeSolution<2> solve(const LatticeGeometry<2>& g, const LemModel& model,
                         const std::vector<BoundaryCondition>& bcs, const SolverParameters& p) {
  Timings timings;
  return solve_lem(g, model, bcs, p, MPI_COMM_SELF, timings, Reporter(true));
}

TEST(LemSolverVerification, CgMueLuEqualsAmesos2AndReference) {
  // 50 × 50 nodes (the size where Chebyshev with a short λ_max estimate broke CG down),
  // compression plus a shear force on the top. CG stops at ‖r‖/‖b‖ ≤ 1e-10, so
  // the error is bounded by cond·1e-10; 1e-6 leaves room for the condition number (~1e4).
  const auto g = triangular_lattice(50, 50);
  const auto model = beam_model();
  const auto bcs = compression(-1e-3, 2e5);
  SolverParameters cg;
  cg.tolerance = 1e-10;
  SolverParameters direct = cg;
  direct.solver = "direct";
  const auto u_cg = test::dofs_of(solve(g, model, bcs, cg));
  const auto u_direct = test::dofs_of(solve(g, model, bcs, direct));
  const auto u_reference = test::reference_solution(g, model, bcs);
  EXPECT_LT(test::relative_difference(u_direct, u_reference), 1e-9);
  EXPECT_LT(test::relative_difference(u_cg, u_direct), 1e-6);
}

TEST(LemSolverVerification, TrueResidualIsBelowTolerance) {
  // Recompute ‖b − A u‖/‖b‖ of the eliminated system independently: A from bond_stiffness in
  // Eigen; constrained rows carry K_ii (u_i − g_i), b_i = K_ii g_i (lem_solver.cpp).
  const auto g = triangular_lattice(30, 30);
  const auto model = beam_model(100);
  const auto bcs = compression(-1e-3, 1e5);
  for (const char* preconditioner : {"muelu", "jacobi"}) {
    SolverParameters p;
    p.preconditioner = preconditioner;
    p.tolerance = 1e-8;
    const auto s = solve(g, model, bcs, p);
    ASSERT_TRUE(s.converged) << preconditioner;
    EXPECT_LE(s.relative_residual, p.tolerance) << preconditioner;

    const int n = 3 * static_cast<int>(g.nodes());
    const Eigen::VectorXd u = test::dofs_of(s);
    std::vector<char> fixed(n, 0);
    Eigen::VectorXd gvals = Eigen::VectorXd::Zero(n), f = Eigen::VectorXd::Zero(n);
    for (const auto& bc : bcs)
      for (int node : g.boundary_nodes.at(bc.set)) {
        const int d = 3 * node + bc.component;
        if (bc.kind == LoadKind::displacement)
          fixed[d] = 1, gvals[d] = bc.value;
        else
          f[d] += bc.value / g.boundary_nodes.at(bc.set).size();
      }
    Eigen::VectorXd Au = Eigen::VectorXd::Zero(n), b = f, diag = Eigen::VectorXd::Zero(n);
    for (std::size_t bond = 0; bond < g.bonds(); ++bond) {
      const auto k = bond_stiffness(g, bond, model);
      int dof[6];
      for (int e = 0; e < 2; ++e)
        for (int c = 0; c < 3; ++c) dof[3 * e + c] = 3 * g.bond_nodes[bond][e] + c;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          if (i == j) diag[dof[i]] += k(i, j);
          if (fixed[dof[i]]) continue;
          if (fixed[dof[j]])
            b[dof[i]] -= k(i, j) * gvals[dof[j]];
          else
            Au[dof[i]] += k(i, j) * u[dof[j]];
        }
    }
    for (int d = 0; d < n; ++d)
      if (fixed[d]) Au[d] = diag[d] * u[d], b[d] = diag[d] * gvals[d];
    const double residual = (b - Au).norm() / b.norm();
    EXPECT_LE(residual, p.tolerance) << preconditioner;
    EXPECT_NEAR(residual, s.relative_residual, 1e-3 * p.tolerance) << preconditioner;
  }
}

TEST(LemSolverVerification, StiffnessContrastBetweenHalvesConverges) {
  // Left half particle (E^p = contrast·E^m), right half matrix; 60 × 60 nodes (10 800 DOF).
  const double h = 1.0;
  for (double contrast : {1.0, 1e2, 1e4}) {
    const auto g = triangular_lattice(60, 60, h, 30 * h);
    const auto model = beam_model(contrast);
    const auto bcs = compression(-1e-3, 1e5);
    SolverParameters p;
    p.tolerance = 1e-8;
    const auto s = solve(g, model, bcs, p);
    EXPECT_TRUE(s.converged) << contrast;
    EXPECT_LE(s.relative_residual, p.tolerance) << contrast;
    const double error =
        test::relative_difference(test::dofs_of(s), test::reference_solution(g, model, bcs));
    EXPECT_LT(error, 1e-4) << contrast;
    std::printf("[ contrast %g ] CG+MueLu: %d iterations, true residual %.2e, error vs LDLT %.2e\n",
                contrast, s.iterations, s.relative_residual, error);
    ::testing::Test::RecordProperty(
        "iterations_contrast_" + std::to_string(static_cast<long>(contrast)), s.iterations);
  }
}


// A cemented-like lattice: stiff disks (particles) on a square pattern in a soft matrix, bonds
// labelled by phase (particle bonds only inside one disk). This is the structure on which plain
// smoothed aggregation degraded with contrast (design.md pitfalls).
LatticeGeometry<2> disks_in_matrix(int n, double h, double pitch, double radius) {
  auto g = triangular_lattice(n, n, h);
  for (std::size_t a = 0; a < g.nodes(); ++a) {
    const Vec<2>& x = g.node_position[a];
    const long i = std::lround(x[0] / pitch - 0.5), j = std::lround(x[1] / pitch - 0.5);
    const Vec<2> c((i + 0.5) * pitch, (j + 0.5) * pitch);
    const bool inside = (x - c).norm() < radius;
    g.node_phase[a] = inside ? NodePhase::particle : NodePhase::matrix;
    g.node_particle[a] = inside ? static_cast<int>(i * 1000 + j) : -1;
  }
  for (std::size_t b = 0; b < g.bonds(); ++b) {
    const int pa = g.node_particle[g.bond_nodes[b][0]], pb = g.node_particle[g.bond_nodes[b][1]];
    g.bond_kind[b] = pa >= 0 && pa == pb
                         ? BondKind::particle
                         : (pa < 0 && pb < 0 ? BondKind::matrix : BondKind::interface);
  }
  return g;
}

TEST(LemSolverVerification, CementedDisksConvergeInBoundedIterationsUpToContrast1e6) {
  // 70 × 70 nodes (14 700 DOF), 49 disks of radius 4.4 h with a pitch of 10 h: matrix bridges
  // about one bond wide. Iterations with the solver defaults (measured, CG to 1e-8):
  // 9 at every contrast from 1 to 10^6; with the former defaults (no drop tolerance, filtered
  // prolongator smoothing, Chebyshev degree 2) 12, 26, 150 and 455 at 1, 10^2, 10^4, 10^6.
  // The bound leaves room for platform differences, not for a return of the contrast
  // dependence.
  const double h = 1.0;
  const auto g = disks_in_matrix(70, h, 10 * h, 4.4 * h);
  for (double contrast : {1.0, 1e2, 1e4, 1e6}) {
    const auto model = beam_model(contrast);
    const auto bcs = compression(-1e-3);
    SolverParameters p;
    p.tolerance = 1e-8;
    const auto s = solve(g, model, bcs, p);
    EXPECT_TRUE(s.converged) << contrast;
    EXPECT_LE(s.relative_residual, p.tolerance) << contrast;
    EXPECT_LE(s.iterations, 25) << contrast;
    std::printf("[ cemented disks, contrast %g ] CG+MueLu: %d iterations, true residual %.2e\n",
                contrast, s.iterations, s.relative_residual);
    ::testing::Test::RecordProperty(
        "cemented_iterations_contrast_" + std::to_string(static_cast<long>(contrast)),
        s.iterations);
  }
}

}  // namespace
}  // namespace forcechain::lattice
