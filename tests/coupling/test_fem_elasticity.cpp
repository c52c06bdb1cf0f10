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

// Kirsch: an infinite plate under uniaxial tension S along x with a traction-free hole of
// radius a (Timoshenko & Goodier §35), in polar coordinates, turned to Cartesian.
Mat<2> kirsch_stress(const Vec<2>& x, double S, double a) {
  const double r = x.norm(), t = std::atan2(x[1], x[0]);
  const double q = a * a / (r * r), q2 = q * q;
  const double rr = S / 2 * (1 - q) + S / 2 * (1 - 4 * q + 3 * q2) * std::cos(2 * t);
  const double tt = S / 2 * (1 + q) - S / 2 * (1 + 3 * q2) * std::cos(2 * t);
  const double rt = -S / 2 * (1 + 2 * q - 3 * q2) * std::sin(2 * t);
  const double c = std::cos(t), s = std::sin(t);
  Mat<2> out;
  out(0, 0) = rr * c * c + tt * s * s - 2 * rt * s * c;
  out(1, 1) = rr * s * s + tt * c * c + 2 * rt * s * c;
  out(0, 1) = out(1, 0) = (rr - tt) * s * c + rt * (c * c - s * s);
  return out;
}

struct KirschResult {
  double concentration, stress_l2;
};

KirschResult kirsch(FemCellShape shape, int degree, int refinements) {
  const double S = 1e6, a = 0.1, L = 0.5;
  FemProblem<2> p;
  p.mesh.domain = FemDomainKind::plate_with_hole;
  p.mesh.shape = shape;
  p.mesh.degree = degree;
  p.mesh.refinements = refinements;
  p.mesh.box_min = Vec<3>(-L, -L, 0);
  p.mesh.box_max = Vec<3>(L, L, 1);
  p.mesh.hole_radius = a;
  p.material = material();
  p.plane = PlaneModel::stress;
  // The exact solution's tractions on the plate's faces: the FEM solves the Kirsch field on the
  // finite plate, with no truncation error.
  const std::pair<const char*, Vec<2>> faces[] = {{"left", Vec<2>(-1, 0)},
                                                  {"right", Vec<2>(1, 0)},
                                                  {"bottom", Vec<2>(0, -1)},
                                                  {"top", Vec<2>(0, 1)}};
  for (const auto& [face, n] : faces)
    p.traction.push_back(
        {face, [n = n, S, a](const Vec<2>& x) { return Vec<2>(kirsch_stress(x, S, a) * n); }});
  // Statically determinate supports: no reaction under the self-equilibrated tractions.
  p.point_constraints = {{Vec<2>(0, L), 0, 0}, {Vec<2>(L, 0), 1, 0}, {Vec<2>(-L, 0), 1, 0}};
  FemElasticity<2> fem(p);
  Timings timings;
  fem.run(timings);
  const double concentration = fem.stress_at({Vec<2>(0, a)})[0](0, 0) / S;
  const double l2 = fem.stress_l2_error([S, a](const Vec<2>& x) { return kirsch_stress(x, S, a); });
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

namespace {

// Brazilian disk of diameter D, thickness t, two opposite point loads P along y: the classical
// solution on the horizontal diameter (Frocht; Jaeger & Cook §10.7), σ_xx tensile,
//   σ_xx(x, 0) = 2P/(πDt) ((D² − 4x²)/(D² + 4x²))²,  σ_yy(x, 0) = −2P/(πDt) (4D⁴/(D² + 4x²)² − 1),
// at the centre 2P/(πDt) and −6P/(πDt).
Mat<2> brazilian_horizontal(double x, double P, double D, double t) {
  const double s = 2 * P / (pi * D * t), w = D * D + 4 * x * x;
  Mat<2> out = Mat<2>::Zero();
  out(0, 0) = s * std::pow((D * D - 4 * x * x) / w, 2);
  out(1, 1) = -s * (4 * std::pow(D, 4) / (w * w) - 1);
  return out;
}

}  // namespace

TEST(FemBrazilian, CentreAndHorizontalDiameterMatchThePointLoadSolution) {
  const double R = 0.025, t = 0.01, P = 1e4;  // 50 mm disk, 10 mm thick, 10 kN
  // The load as a radial pressure p(φ) = p0 cos²(πφ/2α) within α = 6° of the vertical, smooth
  // so that the face quadrature takes it whole; p0 from its vertical resultant
  // P/t = R p0 ∫ cos²(πφ/2α) cos φ dφ (Simpson, 2000 intervals).
  const double alpha = 6 * pi / 180;
  const auto shape = [alpha](double phi) { return std::pow(std::cos(pi * phi / (2 * alpha)), 2); };
  double integral = 0;
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double phi = -alpha + 2 * alpha * k / n;
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    integral += w * shape(phi) * std::cos(phi);
  }
  integral *= 2 * alpha / n / 3;
  FemProblem<2> p;
  p.mesh.domain = FemDomainKind::disk;
  p.mesh.shape = FemCellShape::hypercube;
  p.mesh.degree = 2;
  p.mesh.refinements = 5;
  p.mesh.radius = R;
  p.material = material();
  p.plane = PlaneModel::stress;
  p.thickness = t;
  const double p0 = P / t / (R * integral);
  p.traction.push_back({"boundary", [=](const Vec<2>& x) {
                          const double from_vertical = std::acos(std::abs(x[1]) / x.norm());
                          return from_vertical < alpha
                                     ? Vec<2>(-p0 * shape(from_vertical) * x / x.norm())
                                     : Vec<2>(Vec<2>::Zero());
                        }});
  p.point_constraints = {{Vec<2>(0, R), 0, 0}, {Vec<2>(R, 0), 1, 0}, {Vec<2>(-R, 0), 1, 0}};
  FemElasticity<2> fem(p);
  Timings timings;
  const FemReport& r = fem.run(timings);
  EXPECT_TRUE(r.converged);
  const double scale = 2 * P / (pi * 2 * R * t);
  for (double x : {0.0, 0.25 * R, 0.5 * R}) {
    const Mat<2> exact = brazilian_horizontal(x, P, 2 * R, t);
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
