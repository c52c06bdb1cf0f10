#pragma once
// Shared by the FEM tests: the material and the manufactured problem's errors on a mesh.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/fem_elasticity.h"
#include "coupling/fem_verification.h"

namespace forcechain::coupling::test {

using closed_form::pi;

inline FemMaterial material() {
  FemMaterial m;
  m.youngs_modulus = 2e9;
  m.poisson_ratio = 0.3;
  return m;
}

inline closed_form::Manufactured manufactured() {
  closed_form::Manufactured m;
  m.material = material();
  return m;
}

struct Errors {
  double u, sigma;
  long long dofs;
};

inline Errors manufactured_errors(FemCellShape shape, int degree, int refinements, MPI_Comm comm) {
  const closed_form::Manufactured m = manufactured();
  FemElasticity<2> fem(manufactured_problem(m, shape, degree, refinements), comm);
  Timings timings;
  const FemReport& r = fem.run(timings);
  EXPECT_TRUE(r.converged);
  return {fem.displacement_l2_error([&m](const Vec<2>& x) { return m.u(x); }),
          fem.stress_l2_error([&m](const Vec<2>& x) { return m.stress(x); }), r.dofs};
}

}  // namespace forcechain::coupling::test
