// Unit tests of solve_lem's input checks, special cases and parameter handling.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/errors.h"
#include "test_solver_lattice.h"

namespace forcechain::lattice {
namespace {

using test::beam_model;
using test::compression;
using test::triangular_lattice;

LatticeSolution<2> solve(const LatticeGeometry<2>& g, const std::vector<BoundaryCondition>& bcs,
                         const SolverParameters& p = {}, Timings* timings = nullptr) {
  Timings local;
  return solve_lem(g, beam_model(), bcs, p, MPI_COMM_SELF, timings ? *timings : local,
                   Reporter(true));
}

TEST(LemSolver, UnknownBoundarySetIsInputErrorNamingIt) {
  const auto g = triangular_lattice(8, 8);
  auto bcs = compression(-1e-3);
  bcs.push_back({"upper", 1, LoadKind::displacement, 0.0});
  try {
    solve(g, bcs);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"upper\""), std::string::npos) << e.what();
  }
}

TEST(LemSolver, ComponentOutOfRangeIsInputError) {
  const auto g = triangular_lattice(8, 8);
  for (int component : {-1, 3}) {
    auto bcs = compression(-1e-3);
    bcs.push_back({"top", component, LoadKind::force, 1.0});
    EXPECT_THROW(solve(g, bcs), InputError) << component;
  }
}

TEST(LemSolver, UnknownSolverOrPreconditionerIsInputError) {
  const auto g = triangular_lattice(8, 8);
  SolverParameters p;
  p.solver = "gmres";
  EXPECT_THROW(solve(g, compression(-1e-3), p), InputError);
  p = {};
  p.preconditioner = "ilu";
  EXPECT_THROW(solve(g, compression(-1e-3), p), InputError);
  p = {};
  p.initial_guess = "previous";
  EXPECT_THROW(solve(g, compression(-1e-3), p), InputError);
  p.initial_guess = "zero";
  EXPECT_NE(solve(g, compression(-1e-3), p).solver_description.find("from zero"),
            std::string::npos);
}

TEST(LemSolver, ZeroLoadGivesZeroWithoutDividingByZero) {
  const auto g = triangular_lattice(8, 8);
  const auto s = solve(g, compression(0.0));
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.relative_residual, 0.0);
  for (std::size_t i = 0; i < g.nodes(); ++i) {
    EXPECT_EQ(s.displacement[i].norm(), 0.0);
    EXPECT_EQ(s.rotation[i].norm(), 0.0);
  }
}

TEST(LemSolver, NotConvergedIsNumericalErrorUnlessAllowed) {
  const auto g = triangular_lattice(16, 16);
  SolverParameters p;
  p.preconditioner = "none";
  p.max_iterations = 3;
  EXPECT_THROW(solve(g, compression(-1e-3), p), NumericalError);
  p.allow_unconverged = true;
  const auto s = solve(g, compression(-1e-3), p);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 3);
  EXPECT_GT(s.relative_residual, p.tolerance);
}

TEST(LemSolver, DisplacementConditionsHoldExactly) {
  const auto g = triangular_lattice(10, 10);
  const auto s = solve(g, compression(-2e-3, 1e5));
  for (int n : g.boundary_nodes.at("top")) EXPECT_NEAR(s.displacement[n][1], -2e-3, 1e-15);
  for (int n : g.boundary_nodes.at("bottom")) EXPECT_NEAR(s.displacement[n][1], 0.0, 1e-15);
  EXPECT_NEAR(s.displacement[0][0], 0.0, 1e-15);
  EXPECT_NEAR(s.rotation[0][0], 0.0, 1e-15);
}

TEST(LemSolver, AffineInitialGuessFitsThePrescribedDisplacements) {
  // u = a + G x prescribed on the bottom and top rows is fitted exactly at every node, with
  // the field's rotation θ = ½(∂u_y/∂x − ∂u_x/∂y); on the bottom row alone the fit is the
  // minimum-norm one (no y-dependence: the field along that row); with nothing prescribed it is
  // zero; a prescribed value stays exactly as given. Tolerance: 1e-12 of |G|·size.
  const auto g = triangular_lattice(7, 6, 0.5);
  const long long nodes = static_cast<long long>(g.nodes());
  Mat<2> G;
  G << 1e-3, 4e-4, -2e-4, -5e-4;
  const Vec<2> a(3e-4, -1e-4);
  const double scale = G.norm() * g.box.extent().norm();
  auto prescribe = [&](const std::vector<std::string>& sets, std::vector<char>& fixed,
                       std::vector<double>& value) {
    fixed.assign(3 * nodes, 0);
    value.assign(3 * nodes, 0.0);
    for (const auto& set : sets)
      for (int n : g.boundary_nodes.at(set))
        for (int c = 0; c < 2; ++c) {
          fixed[3 * n + c] = 1;
          value[3 * n + c] = (a + G * g.node_position[n])[c];
        }
  };
  std::vector<char> fixed;
  std::vector<double> value;
  prescribe({"bottom", "top"}, fixed, value);
  const auto guess = detail::affine_initial_guess<2>(g.node_position, fixed, value, 0, nodes);
  ASSERT_EQ(guess.size(), std::size_t(3 * nodes));
  for (long long n = 0; n < nodes; ++n) {
    const Vec<2> u = a + G * g.node_position[n];
    EXPECT_NEAR(guess[3 * n], u[0], 1e-12 * scale) << n;
    EXPECT_NEAR(guess[3 * n + 1], u[1], 1e-12 * scale) << n;
    EXPECT_NEAR(guess[3 * n + 2], 0.5 * (G(1, 0) - G(0, 1)), 1e-12 * G.norm()) << n;
  }
  // One rank's block of nodes gets the same rows.
  const auto block = detail::affine_initial_guess<2>(g.node_position, fixed, value, 10, 12);
  ASSERT_EQ(block.size(), 36u);
  for (std::size_t i = 0; i < block.size(); ++i) EXPECT_EQ(block[i], guess[30 + i]) << i;

  prescribe({"bottom"}, fixed, value);
  const auto row = detail::affine_initial_guess<2>(g.node_position, fixed, value, 0, nodes);
  for (long long n = 0; n < nodes; ++n) {
    const Vec<2> u = a + G.col(0) * g.node_position[n][0];  // the bottom row lies at y = 0
    EXPECT_NEAR(row[3 * n], u[0], 1e-12 * scale) << n;
    EXPECT_NEAR(row[3 * n + 1], u[1], 1e-12 * scale) << n;
  }

  fixed.assign(3 * nodes, 0);
  fixed[3 * 5 + 1] = 1;
  value.assign(3 * nodes, 0.0);
  value[3 * 5 + 1] = 0.25;
  fixed[3 * 9 + 2] = 1;
  value[3 * 9 + 2] = -0.5;  // a rotation: prescribed, not fitted
  const auto few = detail::affine_initial_guess<2>(g.node_position, fixed, value, 0, nodes);
  EXPECT_EQ(few[3 * 5 + 1], 0.25);
  EXPECT_EQ(few[3 * 9 + 2], -0.5);
  EXPECT_NEAR(few[3 * 20 + 1], 0.25, 1e-15);  // one point: the constant through it
  EXPECT_EQ(few[3 * 20], 0.0);                // nothing prescribed in x

  fixed.assign(3 * nodes, 0);
  for (double v : detail::affine_initial_guess<2>(g.node_position, fixed, value, 0, nodes))
    EXPECT_EQ(v, 0.0);
}

TEST(LemSolver, UniformStrainOfFacetSpringsIsSolvedByTheAffineStart) {
  // With α = 1 a uniform strain is an exact equilibrium of the facet springs (physics.md §2),
  // so with the contour displaced by u = a + G x (and turned by the field's rotation ω, the
  // clipped facets of the box's rows being off-centre) the affine start is the solution: no CG
  // iteration, and the solver says where it started.
  const auto g = triangular_lattice(12, 10, 0.5);
  LemModel model;
  model.element = BondElement::facet_spring;
  model.shear_ratio = 1;
  model.matrix.youngs_modulus = model.interface.youngs_modulus = model.particle.youngs_modulus =
      1e9;
  Mat<2> G;
  G << 1e-3, 4e-4, -2e-4, -5e-4;
  const Vec<2> a(3e-4, -1e-4);
  std::vector<BoundaryCondition> bcs;
  const double omega = 0.5 * (G(1, 0) - G(0, 1));
  for (const char* set : {"bottom", "top", "left", "right"}) {
    for (int c = 0; c < 2; ++c)
      bcs.push_back({set, c, LoadKind::displacement, a[c], {G(c, 0), G(c, 1)}});
    bcs.push_back({set, 2, LoadKind::displacement, omega});  // as the patch test of postprocess
  }
  Timings timings;
  const auto s = solve_lem(g, model, bcs, {}, MPI_COMM_SELF, timings, Reporter(true));
  EXPECT_EQ(s.iterations, 0);
  EXPECT_LE(s.relative_residual, 1e-12);
  EXPECT_NE(s.solver_description.find("from the affine field"), std::string::npos)
      << s.solver_description;
  for (std::size_t n = 0; n < g.nodes(); ++n) {
    EXPECT_NEAR((s.displacement[n] - a - G * g.node_position[n]).norm(), 0, 1e-12 * G.norm());
    EXPECT_NEAR(s.rotation[n][0], omega, 1e-12 * G.norm());
  }
}

TEST(LemSolver, StartsFromAGivenLooserSolution) {
  // Solving to 1e-10 from a 1e-4 solution takes fewer iterations than from the usual start and
  // gives the same field (to 1e-8, both residuals being ≤ 1e-10 of ‖b‖ on a well-conditioned
  // system); a start of another lattice's size is an input error.
  const auto g = triangular_lattice(16, 14);
  SolverParameters loose, tight;
  loose.tolerance = 1e-4;
  tight.tolerance = 1e-10;
  const auto first = solve(g, compression(-1e-3, 1e5), loose);
  Timings timings;
  const auto cold = solve(g, compression(-1e-3, 1e5), tight);
  const auto warm = solve_lem(g, beam_model(), compression(-1e-3, 1e5), tight, MPI_COMM_SELF,
                              timings, Reporter(true), &first);
  EXPECT_NE(warm.solver_description.find("from the given solution"), std::string::npos)
      << warm.solver_description;
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_LE(warm.relative_residual, 1e-10);
  EXPECT_LT(test::relative_difference(test::dofs_of(warm), test::dofs_of(cold)), 1e-8);
  const auto other = solve(triangular_lattice(8, 8), compression(-1e-3), loose);
  EXPECT_THROW(solve_lem(g, beam_model(), compression(-1e-3), tight, MPI_COMM_SELF, timings,
                         Reporter(true), &other),
               InputError);
}

TEST(LemSolver, CornerIsDerivedWhenTheLatticeHasNone) {
  auto g = triangular_lattice(10, 10);
  const auto with = solve(g, compression(-1e-3));
  g.boundary_nodes.erase("corner");
  const auto without = solve(g, compression(-1e-3));
  EXPECT_LT(test::relative_difference(test::dofs_of(without), test::dofs_of(with)), 1e-12);
}

// forcechain's amalgamation and strength graph (lattice/muelu_preconditioner.cpp) against
// MueLu's own CoalesceDrop/Amalgamation factories: a different graph would give different
// aggregates, another preconditioner and iterates that differ at the CG tolerance (1e-10
// here), so the two solves must agree to round-off, in the same number of iterations. Half
// particle, half matrix at contrast 100, so that the drop tolerance cuts the interface; 67k
// DOFs, over 30 times the 2000-row coarse limit, so that the coarse levels (MueLu's matrices,
// with their strided maps) are aggregated by our graph too.
TEST(LemSolver, StrengthGraphEqualsMueLus) {
  const auto [ours, muelus] = test::solve_with_both_graphs(150, MPI_COMM_SELF);
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);  // a real multigrid solve, not the affine start
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus)), 1e-13);
}

// The finest multigrid level on 3 × 3 node blocks (lattice/detail/fine_level.h) is MueLu's
// V-cycle to round-off: Ifpack2's Chebyshev recurrence with MueLu's λ_max, ratio and degree,
// and CG's products on the same blocks (one triangle stored, so the products differ from
// Tpetra's in the last bits: 2e-12 between the solutions). Another polynomial changes the
// iterates at the 1e-10 tolerance: one Chebyshev degree less or more gave 26 or 19 iterations
// against 20, and solutions 1.4e-8 and 2.6e-8 apart.
TEST(LemSolver, NodeBlockFineLevelEqualsMueLus) {
  const auto [ours, muelus] = test::solve_with_both_fine_levels(150, MPI_COMM_SELF);
  EXPECT_NE(ours.solver_description.find("finest level on 3x3 node blocks"), std::string::npos)
      << ours.solver_description;
  EXPECT_EQ(muelus.solver_description.find("node blocks"), std::string::npos);
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus)), 1e-10);
}

// The same in 3D: the finest level and CG's products on 6 × 6 node blocks (6 DOFs per node),
// not MueLu's scalar fine level, and still MueLu's V-cycle to round-off (tolerance as above).
// 12³ nodes (10k DOFs, five times the 2000-row coarse limit: two levels at least), half of
// them 100 times stiffer (cubic_bonds: a stand-in stiffness with the 3D DOFs and null space).
TEST(LemSolver, NodeBlockFineLevelIn3dEqualsMueLus) {
  const auto [ours, muelus] = test::solve_3d_with_both_fine_levels(12, MPI_COMM_SELF);
  EXPECT_NE(ours.solver_description.find("finest level on 6x6 node blocks"), std::string::npos)
      << ours.solver_description;
  EXPECT_NE(ours.solver_description.find("6 equations per node"), std::string::npos);
  EXPECT_EQ(muelus.solver_description.find("node blocks"), std::string::npos);
  EXPECT_EQ(ours.iterations, muelus.iterations);
  EXPECT_GT(ours.iterations, 5);
  EXPECT_LT(test::relative_difference(test::dofs_of(ours), test::dofs_of(muelus), 3), 1e-10);

  // Against the Eigen reference (sparse LDLᵀ of the same stiffness): CG stops at a relative
  // residual of 1e-10, so ‖u − u_ref‖/‖u_ref‖ ≤ κ·1e-10 = 4e-6, with κ = 4.0e4 the condition
  // number of the free DOFs' stiffness (power and inverse iteration).
  const auto g = test::cubic_lattice(12);
  const Eigen::VectorXd reference =
      test::reference_solution<3>(g, test::cubic_bonds(g, 100), test::cubic_compression());
  EXPECT_LT((test::dofs_of(ours) - reference).norm() / reference.norm(), 4e-6);
}

TEST(LemSolver, TimesEachStep) {
  const auto g = triangular_lattice(8, 8);
  Timings timings;
  solve(g, compression(-1e-3), {}, &timings);
  for (const char* step : {"lem.assemble", "lem.setup", "lem.solve", "lem.postprocess"})
    EXPECT_EQ(timings.seconds().count(step), 1u) << step;
}

TEST(LemSolver, XmlFileOverridesMueLuAndRejectsUnknownSublists) {
  const auto g = triangular_lattice(12, 12);
  const std::string path = ::testing::TempDir() + "lem_solver_test.xml";
  {
    std::ofstream xml(path);
    xml << "<ParameterList>\n <ParameterList name=\"MueLu\">\n"
           "  <Parameter name=\"smoother: type\" type=\"string\" value=\"RELAXATION\"/>\n"
           "  <ParameterList name=\"smoother: params\">\n"
           "   <Parameter name=\"relaxation: type\" type=\"string\" value=\"Symmetric "
           "Gauss-Seidel\"/>\n"
           "  </ParameterList>\n </ParameterList>\n"
           " <ParameterList name=\"Belos\">\n"
           "  <Parameter name=\"Maximum Iterations\" type=\"int\" value=\"500\"/>\n"
           " </ParameterList>\n</ParameterList>\n";
  }
  SolverParameters p;
  p.xml_file = path;
  const auto s = solve(g, compression(-1e-3), p);
  EXPECT_TRUE(s.converged);
  EXPECT_NE(s.solver_description.find("RELAXATION"), std::string::npos) << s.solver_description;
  EXPECT_NE(s.solver_description.find("500 iterations"), std::string::npos) << s.solver_description;
  {
    std::ofstream xml(path);
    xml << "<ParameterList>\n <ParameterList name=\"Ifpack2\"/>\n</ParameterList>\n";
  }
  EXPECT_THROW(solve(g, compression(-1e-3), p), InputError);
  p.xml_file = path + ".missing";
  EXPECT_THROW(solve(g, compression(-1e-3), p), InputError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace forcechain::lattice
