#pragma once
// Shared by the FEM tests: the material and the manufactured solution on the unit square.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/fem_elasticity.h"

namespace forcechain::coupling::test {

constexpr double pi = 3.14159265358979323846;

inline FemMaterial material() {
  FemMaterial m;
  m.youngs_modulus = 2e9;
  m.poisson_ratio = 0.3;
  return m;
}

// u_x = u_y = sin πx sin πy on the unit square (zero on its boundary), plane strain:
// f = −div σ = π² [(λ + 3μ) sin πx sin πy − (λ + μ) cos πx cos πy] (1, 1).
struct Manufactured {
  double lambda, mu;
  Manufactured() {
    const FemMaterial m = material();
    mu = m.youngs_modulus / (2 * (1 + m.poisson_ratio));
    lambda =
        m.youngs_modulus * m.poisson_ratio / ((1 + m.poisson_ratio) * (1 - 2 * m.poisson_ratio));
  }
  Vec<2> u(const Vec<2>& x) const {
    const double s = std::sin(pi * x[0]) * std::sin(pi * x[1]);
    return Vec<2>(s, s);
  }
  Vec<2> f(const Vec<2>& x) const {
    const double ss = std::sin(pi * x[0]) * std::sin(pi * x[1]);
    const double cc = std::cos(pi * x[0]) * std::cos(pi * x[1]);
    const double v = pi * pi * ((lambda + 3 * mu) * ss - (lambda + mu) * cc);
    return Vec<2>(v, v);
  }
  Mat<2> sigma(const Vec<2>& x) const {
    Mat<2> e;
    e(0, 0) = pi * std::cos(pi * x[0]) * std::sin(pi * x[1]);
    e(1, 1) = pi * std::sin(pi * x[0]) * std::cos(pi * x[1]);
    // ∂_y u_x = π sin πx cos πy = ε_yy and ∂_x u_y = π cos πx sin πy = ε_xx.
    e(0, 1) = e(1, 0) = 0.5 * (e(0, 0) + e(1, 1));
    return isotropic_stress<2>(e, material(), PlaneModel::strain);
  }
};

struct Errors {
  double u, sigma;
  long long dofs;
};

inline Errors manufactured_errors(FemCellShape shape, int degree, int refinements, MPI_Comm comm) {
  const Manufactured m;
  FemProblem<2> p;
  p.mesh.shape = shape;
  p.mesh.degree = degree;
  p.mesh.cells = {2, 2, 1};
  p.mesh.refinements = refinements;
  p.material = material();
  p.plane = PlaneModel::strain;
  for (const char* side : {"left", "right", "bottom", "top"})
    p.dirichlet.push_back({side, {true, true}, [&m](const Vec<2>& x) { return m.u(x); }});
  p.body_force = [&m](const Vec<2>& x) { return m.f(x); };
  p.solver.tolerance = 1e-12;
  FemElasticity<2> fem(p, comm);
  Timings timings;
  const FemReport& r = fem.run(timings);
  EXPECT_TRUE(r.converged);
  return {fem.displacement_l2_error([&m](const Vec<2>& x) { return m.u(x); }),
          fem.stress_l2_error([&m](const Vec<2>& x) { return m.sigma(x); }), r.dofs};
}

}  // namespace forcechain::coupling::test
