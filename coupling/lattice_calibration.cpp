#include "coupling/lattice_calibration.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "lattice/lem_solver.h"

namespace forcechain::coupling {

namespace {

// Voigt index I → tensor indices (i, j): the normal components first, then the shears.
template <int dim>
std::array<int, 2> voigt_pair(int I) {
  if (I < dim) return {I, I};
  if (dim == 2) return {0, 1};
  static constexpr std::array<std::array<int, 2>, 3> shear{{{0, 1}, {1, 2}, {0, 2}}};
  return shear[std::size_t(I - dim)];
}

}  // namespace

template <int dim>
void isotropic_moduli(double bulk_modulus, double shear_modulus, double& youngs_modulus,
                      double& poisson_ratio) {
  const double k = bulk_modulus, mu = shear_modulus;
  if (dim == 2) {  // in-plane: C = 2k J + 2μ K, ν = λ/(λ + 2μ)
    youngs_modulus = 4 * k * mu / (k + mu);
    poisson_ratio = (k - mu) / (k + mu);
  } else {
    youngs_modulus = 9 * k * mu / (3 * k + mu);
    poisson_ratio = (3 * k - 2 * mu) / (2 * (3 * k + mu));
  }
}

template <int dim>
LatticeCalibration<dim> calibrate_lattice(const LatticeGeometry<dim>& lattice,
                                          const lattice::LemModel& model,
                                          const lattice::SolverParameters& solver, MPI_Comm comm,
                                          Timings& timings, const Reporter& reporter, double strain,
                                          bool hold_contour_rotations) {
  constexpr int n = LatticeCalibration<dim>::components;
  require_input(std::isfinite(strain) && strain > 0 && strain < 0.1,
                "calibration: the strain must lie in (0, 0.1), not " + std::to_string(strain));
  const auto start = std::chrono::steady_clock::now();
  // The whole contour, a hole's too: the patch test measures the material, not the holed plate.
  std::vector<std::string> contour;
  for (const char* set : {"bottom", "top", "left", "right", "front", "back", "hole", "rim"}) {
    const auto it = lattice.boundary_nodes.find(set);
    if (it != lattice.boundary_nodes.end() && !it->second.empty()) contour.push_back(set);
  }
  require_input(!contour.empty(), "calibration: the lattice has no boundary sets");

  LatticeCalibration<dim> c;
  c.strain = strain;
  c.contour_rotations_held = hold_contour_rotations;
  c.stiffness.setZero();
  Timings own;  // the patch solves are not the lem stage's solve
  for (int J = 0; J < n; ++J) {
    const auto [k, l] = voigt_pair<dim>(J);
    Mat<dim> eps = Mat<dim>::Zero();  // unit normal strain, or engineering shear γ = 1
    eps(k, l) += k == l ? strain : 0.5 * strain;
    if (k != l) eps(l, k) += 0.5 * strain;
    std::vector<lattice::BoundaryCondition> conditions;
    for (const auto& set : contour)
      for (int i = 0; i < dim; ++i) {
        lattice::BoundaryCondition bc{set, i, lattice::LoadKind::displacement, 0.0, {}};
        for (int m = 0; m < dim; ++m) bc.gradient.push_back(eps(i, m));
        conditions.push_back(bc);
      }
    // The strain states are symmetric: the affine field's rotation is zero.
    if (hold_contour_rotations)
      for (const auto& set : contour)
        for (int r = dim; r < lattice::dofs_per_node<dim>; ++r)
          conditions.push_back({set, r, lattice::LoadKind::displacement, 0.0, {}});
    const auto s = lattice::solve_lem(lattice, model, conditions, solver, comm, own,
                                      Reporter(true, reporter.is_root()));
    c.iterations += s.iterations;
    c.max_relative_residual = std::max(c.max_relative_residual, s.relative_residual);
    for (int I = 0; I < n; ++I) {
      const auto [i, j] = voigt_pair<dim>(I);
      c.stiffness(I, J) = s.mean_stress(i, j) / strain;
    }
  }

  // Isotropic projection: C_iso = a J + b K with J = δδ/d, K = I_s − J; a = C_iikk/d,
  // b = (C_ijij − C_iikk/d)/(d(d+1)/2 − 1); then bulk a/d and shear b/2.
  double c_iikk = 0, c_ijij = 0;
  for (int I = 0; I < dim; ++I) {
    for (int J = 0; J < dim; ++J) c_iikk += c.stiffness(I, J);
    c_ijij += c.stiffness(I, I);
  }
  for (int I = dim; I < n; ++I) c_ijij += 2 * c.stiffness(I, I);
  const double a = c_iikk / dim, b = (c_ijij - c_iikk / dim) / (n - 1);
  c.bulk_modulus = a / dim;
  c.shear_modulus = b / 2;
  isotropic_moduli<dim>(c.bulk_modulus, c.shear_modulus, c.youngs_modulus, c.poisson_ratio);
  // Frobenius norms over the fourth-order tensors: a shear Voigt index stands for two entries.
  double diff = 0, norm = 0;
  for (int I = 0; I < n; ++I)
    for (int J = 0; J < n; ++J) {
      const double multiplicity = (I < dim ? 1.0 : 2.0) * (J < dim ? 1.0 : 2.0);
      double iso = 0;
      if (I < dim && J < dim) iso = a / dim + b * ((I == J ? 1.0 : 0.0) - 1.0 / dim);
      if (I >= dim && I == J) iso = b / 2;
      diff += multiplicity * std::pow(c.stiffness(I, J) - iso, 2);
      norm += multiplicity * std::pow(c.stiffness(I, J), 2);
    }
  c.anisotropy = norm > 0 ? std::sqrt(diff / norm) : 0;
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timings.add("calibration.solve", c.seconds);
  if (reporter.active()) {
    std::ostringstream out;
    out << "patch tests (" << n << " strain states of " << strain << "): E = " << c.youngs_modulus
        << " Pa, ν = " << c.poisson_ratio << ", anisotropy " << c.anisotropy << ", " << c.iterations
        << " iterations, " << c.seconds << " s";
    reporter.message("calibration", out.str());
  }
  return c;
}

template void isotropic_moduli<2>(double, double, double&, double&);
template void isotropic_moduli<3>(double, double, double&, double&);
template LatticeCalibration<2> calibrate_lattice<2>(const LatticeGeometry<2>&,
                                                    const lattice::LemModel&,
                                                    const lattice::SolverParameters&, MPI_Comm,
                                                    Timings&, const Reporter&, double, bool);
template LatticeCalibration<3> calibrate_lattice<3>(const LatticeGeometry<3>&,
                                                    const lattice::LemModel&,
                                                    const lattice::SolverParameters&, MPI_Comm,
                                                    Timings&, const Reporter&, double, bool);

}  // namespace forcechain::coupling
