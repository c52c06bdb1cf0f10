// Run with mpirun -np 2: the distributed solve (each rank assembles its own block of nodes)
// equals a serial direct solve that each rank computes alone on MPI_COMM_SELF.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_solver_lattice.h"

namespace forcechain::lattice {
namespace {

using test::beam_model;
using test::compression;
using test::triangular_lattice;

int ranks() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

TEST(LemSolverMpi, DistributedEqualsSerialDirect) {
  ASSERT_GE(ranks(), 2) << "run under mpirun -np 2";
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (double contrast : {1.0, 1e2, 1e4}) {
    const auto g = triangular_lattice(50, 50, 1.0, 25.0);
    const auto model = beam_model(contrast);
    const auto bcs = compression(-1e-3, 1e5);
    Timings timings;
    SolverParameters direct;
    direct.solver = "direct";
    const auto serial = solve_lem(g, model, bcs, direct, MPI_COMM_SELF, timings, Reporter(true));
    SolverParameters cg;
    cg.tolerance = 1e-10;
    const auto parallel = solve_lem(g, model, bcs, cg, MPI_COMM_WORLD, timings, Reporter(true));
    // CG to 1e-10 relative residual; the error is at most cond·1e-10 (see the serial test).
    const double error = test::relative_difference(test::dofs_of(parallel), test::dofs_of(serial));
    EXPECT_LT(error, 1e-6) << contrast;
    EXPECT_TRUE(parallel.converged);
    EXPECT_LE(parallel.relative_residual, cg.tolerance);
    // The parallel hierarchy is the serial one with its coarse levels on one rank (KLU2 is
    // right there), so CG takes the serial iteration count, give or take the aggregates that
    // differ at the rank boundary; an iterative coarse solve took 10x more at contrast 10^6.
    const auto serial_cg = solve_lem(g, model, bcs, cg, MPI_COMM_SELF, timings, Reporter(true));
    EXPECT_LE(parallel.iterations, serial_cg.iterations + 3) << contrast;
    // Amesos2 with several ranks goes through rank 0 (design.md pitfalls): same as serial.
    const auto gathered = solve_lem(g, model, bcs, direct, MPI_COMM_WORLD, timings, Reporter(true));
    EXPECT_LT(test::relative_difference(test::dofs_of(gathered), test::dofs_of(serial)), 1e-10)
        << contrast;
    EXPECT_LE(gathered.relative_residual, 1e-12);
    if (rank == 0)
      std::printf(
          "[ contrast %g, np %d ] CG+MueLu %d iterations (serial %d), true residual %.2e, error "
          "vs serial %.2e\n",
          contrast, ranks(), parallel.iterations, serial_cg.iterations, parallel.relative_residual,
          error);
  }
}

// As LemSolver.StrengthGraphEqualsMueLus, on two ranks: the node column Map of the ghost
// columns, and the rotated local rows of build_matrix.
TEST(LemSolverMpi, StrengthGraphEqualsMueLus) {
  ASSERT_GE(ranks(), 2) << "run under mpirun -np 2";
  const auto [ours, muelus] = test::solve_with_both_graphs(100, MPI_COMM_WORLD);
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus)), 1e-13);
}

// As LemSolver.NodeBlockFineLevelEqualsMueLus, on two ranks: the ghost entries of the node
// blocks, imported before every product.
TEST(LemSolverMpi, NodeBlockFineLevelEqualsMueLus) {
  ASSERT_GE(ranks(), 2) << "run under mpirun -np 2";
  const auto [ours, muelus] = test::solve_with_both_fine_levels(100, MPI_COMM_WORLD);
  EXPECT_NE(ours.solver_description.find("finest level on 3x3 node blocks"), std::string::npos)
      << ours.solver_description;
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus)), 1e-10);
}

// As LemSolver.NodeBlockFineLevelIn3dEqualsMueLus, on two ranks: the ghost entries of the
// 6 × 6 node blocks.
TEST(LemSolverMpi, NodeBlockFineLevelIn3dEqualsMueLus) {
  ASSERT_GE(ranks(), 2) << "run under mpirun -np 2";
  const auto [ours, muelus] = test::solve_3d_with_both_fine_levels(12, MPI_COMM_WORLD);
  EXPECT_NE(ours.solver_description.find("finest level on 6x6 node blocks"), std::string::npos)
      << ours.solver_description;
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus), 3), 1e-10);
}

TEST(LemSolverMpi, EveryRankGetsTheWholeSolution) {
  const auto g = triangular_lattice(20, 20);
  Timings timings;
  const auto s =
      solve_lem(g, beam_model(), compression(-1e-3), {}, MPI_COMM_WORLD, timings, Reporter(true));
  ASSERT_EQ(s.displacement.size(), g.nodes());
  const auto u = test::dofs_of(s);
  Eigen::VectorXd root = u;
  MPI_Bcast(root.data(), static_cast<int>(root.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_EQ((u - root).norm(), 0.0);
}

}  // namespace
}  // namespace forcechain::lattice
