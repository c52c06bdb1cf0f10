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

TEST(LemSolver, CornerIsDerivedWhenTheLatticeHasNone) {
  auto g = triangular_lattice(10, 10);
  const auto with = solve(g, compression(-1e-3));
  g.boundary_nodes.erase("corner");
  const auto without = solve(g, compression(-1e-3));
  EXPECT_LT(test::relative_difference(test::dofs_of(without), test::dofs_of(with)), 1e-12);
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
