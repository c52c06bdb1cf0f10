#pragma once
// The FCC lattice's moduli in closed form (physics.md §2): its stiffness under a uniform strain
// is cubic, and the isotropic projection of it is the uniform-strain bound of an isotropic bond
// distribution, E = E0 (2 + 3α)/(4 + α), ν = (1 − α)/(4 + α). Shared by the lattice's and the
// calibration's tests.
#include <cmath>

namespace forcechain::test {

struct FccModuli {
  double youngs_modulus;  // [Pa]
  double poisson_ratio;
};

inline FccModuli fcc_moduli(double e0, double alpha) {
  return {e0 * (2 + 3 * alpha) / (4 + alpha), (1 - alpha) / (4 + alpha)};
}

/// The FCC lattice's cubic stiffness under a uniform strain (θ = 0; Voigt, engineering shear),
/// from σ = (1/V) Σ L n ⊗ f over the bonds, f = k_n[(n·δ)n + α(δ − (n·δ)n)], δ = εLn: with a
/// node's six bond directions (±1, ±1, 0)/√2 …, Σ n_x⁴ = 1, Σ n_x² n_y² = 1/2, Σ n_i n_k = 2δ_ik,
/// C11 = E0 (1 + α)/2, C12 = E0 (1 − α)/4, C44 = E0 (1 + α)/4 (isotropic only at α = 1; their
/// isotropic projection, K = (C11 + 2C12)/3, μ = (C11 − C12 + 3C44)/5, is fcc_moduli).
struct CubicStiffness {
  double c11, c12, c44;  // [Pa]
};

inline CubicStiffness fcc_cubic_stiffness(double e0, double alpha) {
  return {e0 * (1 + alpha) / 2, e0 * (1 - alpha) / 4, e0 * (1 + alpha) / 4};
}

/// Facet springs of shear ratio α and modulus E: E0 = E.
inline FccModuli fcc_facet_spring_moduli(double youngs_modulus, double alpha) {
  return fcc_moduli(youngs_modulus, alpha);
}

/// Frame beams of square section h × h, h = h̄L: k_n = E h²/L and k_s = 12EI/L³ = h̄² k_n act as
/// α = h̄², and E0 = E h²/A_f = 2√2 E h̄² over the FCC facet A_f = L²/(2√2).
inline FccModuli fcc_square_beam_moduli(double youngs_modulus, double height_ratio) {
  const double a = height_ratio * height_ratio;
  return fcc_moduli(2 * std::sqrt(2.0) * youngs_modulus * a, a);
}

}  // namespace forcechain::test
