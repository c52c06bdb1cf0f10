// The deal.II continuum model against closed forms: a manufactured solution with the orders of
// Q1/P1 (2 in the L2 norm of u, 1 in σ) and Q2/P2 (3 and 2); the patch test (a uniform strain is
// exact) in 2D and 3D; Kirsch's plate with a hole under the exact far-field tractions (the
// stress concentration 3 at the hole); the Brazilian disk against the point-load solution at and
// near its centre; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/errors.h"
#include "coupling/fem_elasticity.h"
#include "fem_test_problems.h"

using namespace forcechain;
using namespace forcechain::coupling;
using namespace forcechain::coupling::test;

namespace {

// Observed orders over three meshes halving h: both successive ratios within the band.
void expect_orders(FemCellShape shape, int degree) {
  Errors e[3];
  for (int r = 0; r < 3; ++r) e[r] = manufactured_errors(shape, degree, 2 + r, MPI_COMM_WORLD);
  for (int r = 0; r < 2; ++r) {
    const double order_u = std::log2(e[r].u / e[r + 1].u);
    const double order_sigma = std::log2(e[r].sigma / e[r + 1].sigma);
    EXPECT_NEAR(order_u, degree + 1, 0.2)
        << "meshes " << r << "/" << r + 1 << ", " << e[r + 1].dofs << " DOF";
    EXPECT_NEAR(order_sigma, degree, 0.25) << "meshes " << r << "/" << r + 1;
    std::printf("%s%d, %lld DOF: order of u %.3f, of sigma %.3f\n",
                shape == FemCellShape::simplex ? "P" : "Q", degree, e[r + 1].dofs, order_u,
                order_sigma);
  }
}

}  // namespace

TEST(FemManufactured, Q1OrderTwoInDisplacementOneInStress) {
  expect_orders(FemCellShape::hypercube, 1);
}
TEST(FemManufactured, Q2OrderThreeInDisplacementTwoInStress) {
  expect_orders(FemCellShape::hypercube, 2);
}
TEST(FemManufactured, P1OrderTwoInDisplacementOneInStress) {
  expect_orders(FemCellShape::simplex, 1);
}
TEST(FemManufactured, P2OrderThreeInDisplacementTwoInStress) {
  expect_orders(FemCellShape::simplex, 2);
}

namespace {

// A uniform strain, imposed on the whole boundary, is reproduced exactly: the stress at any
// point is σ(ε) to the solver's tolerance.
template <int dim>
void patch_test(FemCellShape shape) {
  Mat<dim> strain;
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b) strain(a, b) = 1e-3 * (1 + a + 2 * b) * (a == b ? 1 : 0.5);
  strain = 0.5 * (strain + strain.transpose()).eval();
  FemProblem<dim> p;
  p.mesh.shape = shape;
  p.mesh.cells = {3, 2, 2};
  p.mesh.box_max = Vec<3>(2, 1, 1);
  p.material = material();
  p.plane = PlaneModel::stress;
  std::vector<std::string> faces = {"left", "right", "bottom", "top"};
  if (dim == 3) faces.insert(faces.end(), {"front", "back"});
  std::array<bool, dim> all;
  all.fill(true);
  for (const auto& face : faces)
    p.dirichlet.push_back(
        {face, all, [strain](const Vec<dim>& x) { return Vec<dim>(strain * x); }});
  FemElasticity<dim> fem(p);
  Timings timings;
  fem.run(timings);
  // Hooke's law written out (not the library's isotropic_stress): plane stress in 2D,
  // E/(1 − ν²) [ε_xx + ν ε_yy, ε_yy + ν ε_xx, (1 − ν) ε_xy]; λ tr ε I + 2 μ ε in 3D.
  const double E = p.material.youngs_modulus, nu = p.material.poisson_ratio;
  Mat<dim> exact;
  if constexpr (dim == 2) {
    const double c = E / (1 - nu * nu);
    exact(0, 0) = c * (strain(0, 0) + nu * strain(1, 1));
    exact(1, 1) = c * (strain(1, 1) + nu * strain(0, 0));
    exact(0, 1) = exact(1, 0) = c * (1 - nu) * strain(0, 1);
  } else {
    const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
    exact = lambda * strain.trace() * Mat<dim>::Identity() + 2 * mu * strain;
  }
  std::vector<Vec<dim>> points;
  for (double s : {0.13, 0.5, 0.91}) {
    Vec<dim> x = Vec<dim>::Constant(s);
    x[0] *= 2;
    points.push_back(x);
  }
  const auto stress = fem.stress_at(points);
  for (const auto& s : stress) EXPECT_LT((s - exact).norm(), 1e-7 * exact.norm());
  const auto u = fem.displacement_at(points);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_LT((u[i] - strain * points[i]).norm(), 1e-8 * (strain * points[i]).norm());
}

}  // namespace

TEST(FemPatchTest, UniformStrainExactOnQuadrilaterals2D) { patch_test<2>(FemCellShape::hypercube); }
TEST(FemPatchTest, UniformStrainExactOnTriangles2D) { patch_test<2>(FemCellShape::simplex); }
TEST(FemPatchTest, UniformStrainExactOnHexahedra3D) { patch_test<3>(FemCellShape::hypercube); }
TEST(FemPatchTest, UniformStrainExactOnTetrahedra3D) { patch_test<3>(FemCellShape::simplex); }

namespace {

struct KirschResult {
  double concentration, stress_l2;
};

KirschResult kirsch(FemCellShape shape, int degree, int refinements) {
  const double S = 1e6, a = 0.1, L = 0.5;
  const FemProblem<2> p = kirsch_problem(shape, degree, refinements, S, a, L);
  FemElasticity<2> fem(p);
  Timings timings;
  fem.run(timings);
  const double concentration = fem.stress_at({Vec<2>(0, a)})[0](0, 0) / S;
  const double l2 =
      fem.stress_l2_error([S, a](const Vec<2>& x) { return closed_form::kirsch_stress(x, S, a); });
  return {concentration, l2};
}

}  // namespace

TEST(FemKirsch, StressConcentrationThreeAtTheHole) {
  for (FemCellShape shape : {FemCellShape::hypercube, FemCellShape::simplex}) {
    const KirschResult coarse = kirsch(shape, 2, 3), fine = kirsch(shape, 2, 4);
    // σ_xx(0, a) = 3 S; the quadratic elements on the curved mapping get it to < 2 % at the
    // finer mesh, and the stress error falls by more than 2.5 when h halves (order 2: 4; the
    // generator's cells stretch from the hole to the plate's edge, so these meshes are not
    // yet asymptotic: 3.0 and 3.2 measured).
    EXPECT_NEAR(fine.concentration, 3.0, 0.06) << (shape == FemCellShape::simplex ? "P2" : "Q2");
    EXPECT_LT(std::abs(fine.concentration - 3), std::abs(coarse.concentration - 3) + 1e-3);
    EXPECT_GT(coarse.stress_l2 / fine.stress_l2, 2.5);
    std::printf("Kirsch %s: sigma_xx(0, a)/S %.4f and %.4f, stress L2 error ratio %.2f\n",
                shape == FemCellShape::simplex ? "P2" : "Q2", coarse.concentration,
                fine.concentration, coarse.stress_l2 / fine.stress_l2);
  }
}

TEST(FemBrazilian, CentreAndHorizontalDiameterMatchThePointLoadSolution) {
  const double R = 0.025, t = 0.01, P = 1e4;  // 50 mm disk, 10 mm thick, 10 kN
  // The load spread as p0 cos²(πφ/2α) within α = 6° of the poles (smooth, so that the face
  // quadrature takes it whole).
  const FemProblem<2> p = brazilian_problem(2, 5, R, t, P, 6 * pi / 180);
  FemElasticity<2> fem(p);
  Timings timings;
  const FemReport& r = fem.run(timings);
  EXPECT_TRUE(r.converged);
  const double scale = 2 * P / (pi * 2 * R * t);
  for (double x : {0.0, 0.25 * R, 0.5 * R}) {
    const Mat<2> exact = closed_form::brazilian_horizontal_stress(x, P, 2 * R, t);
    const Mat<2> s = fem.stress_at({Vec<2>(x, 0)})[0];
    // The spread load differs from the point load by O(α²) at the centre (< 1 % here); 2 % of
    // the centre's tension (and of 3× it for σ_yy).
    EXPECT_NEAR(s(0, 0), exact(0, 0), 0.02 * scale) << "x = " << x;
    EXPECT_NEAR(s(1, 1), exact(1, 1), 0.06 * scale) << "x = " << x;
    EXPECT_NEAR(s(0, 1), 0, 0.01 * scale) << "x = " << x;
    std::printf("Brazilian x/R = %.2f: sigma_xx %.4f, sigma_yy %.4f of the point-load solution\n",
                x / R, s(0, 0) / exact(0, 0), s(1, 1) / exact(1, 1));
  }
}

TEST(FemInput, BadDegreeBoundaryAndMaterialAreNamed) {
  FemProblem<2> p;
  p.mesh.degree = 3;
  try {
    FemElasticity<2> fem(p);
    FAIL() << "degree 3 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Degree = 3"), std::string::npos) << e.what();
  }
  p.mesh.degree = 1;
  p.dirichlet.push_back(
      {"hole", {true, true}, [](const Vec<2>&) { return Vec<2>(Vec<2>::Zero()); }});
  try {
    FemElasticity<2> fem(p);
    FAIL() << "a hole on a box accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"hole\""), std::string::npos) << e.what();
  }
  p.dirichlet.clear();
  p.material.poisson_ratio = 0.5;
  EXPECT_THROW(FemElasticity<2>{p}, InputError);
}
