// Effective elastic moduli of the regular triangular lattice (physics.md §2), computed by solving
// a finite patch under an affine contour displacement and reading the interior node stresses.
//
// Derivation of the reference (physics.md §2). Under a uniform strain ε with node rotations 0,
// a bond of direction n (s = ẑ×n, length L) carries on node a the force
//   f = k_n L (n·εn) n + k_s L (s·εn) s,
// with k_n = E·A/L and, for a facet spring, k_s = α k_n; for a frame beam whose ends do not
// rotate, the end shear is 12EI/L³ times the transverse offset, so α = 12I/(A L²) = h̄² with
// h̄ = h/L (Timoshenko: 12EI/(L³(1+φ_T)), α = h̄²/(1+φ_T)). The six bonds of a node come in
// opposite pairs, so the forces cancel; their end moments are ∝ Σ s·εn = 0 for symmetric ε:
// the affine field is an exact equilibrium. With V = (√3/2) L² and r = (L/2) n,
//   σ = (1/(V t)) Σ r ⊗ f  ⇒  C11 = (√3/4)(3+α) k_n/t,  C12 = (√3/4)(1−α) k_n/t,
//   ν = C12/C11 = (1−α)/(3+α),  E = C11 (1−ν²) = 2 E0 (1+α)/(3+α),  E0 = √3 k_n/t.
// Facet springs: ℓ = L/√3, k_n = E ℓ t/L ⇒ E0 = E. Beams: k_n = E_b h t/L ⇒ E0 = √3 E_b h̄, so
//   E = 2√3 E_b h̄ (1+h̄²)/(3+h̄²),  ν = (1−h̄²)/(3+h̄²).
#include <gtest/gtest.h>

#include <cmath>

#include "reference_solver.h"

namespace fl = forcechain::lattice;
namespace ft = forcechain::lattice::testing;
using forcechain::Mat;
using forcechain::Vec;

namespace {

struct Moduli {
  double youngs_modulus, poisson_ratio;
  double c22_over_c11;  // isotropy check: 1
  double spread;  // max over interior nodes of ‖σ^a − σ̄‖ / ‖σ̄‖ (affine exactness)
};

// Interior node stress of the 10×8 regular patch (spacing 1) under u = ε x on the contour.
Mat<2> interior_stress(const fl::LemModel& model, const Mat<2>& strain, double& spread) {
  const auto grid = ft::triangular_grid(10, 8, 1.0, 0, 1, false);  // every interior node regular
  const auto lattice = ft::grid_lattice(grid, 0.1);
  std::map<int, double> fixed;
  ft::fix_affine(lattice, grid.sets.at("contour"), strain, fixed);
  const auto s = ft::reference_solve(lattice, model, fixed,
                                     Eigen::VectorXd::Zero(3 * static_cast<int>(lattice.nodes())));
  Mat<2> mean = Mat<2>::Zero();
  const auto& interior = grid.sets.at("interior");
  for (int a : interior) mean += s.node_stress[a] / static_cast<double>(interior.size());
  spread = 0;
  for (int a : interior) spread = std::max(spread, (s.node_stress[a] - mean).norm() / mean.norm());
  return mean;
}

Moduli effective_moduli(const fl::LemModel& model) {
  double spread_x = 0, spread_y = 0;
  const Mat<2> sx = interior_stress(model, Vec<2>(1e-3, 0).asDiagonal(), spread_x);
  const Mat<2> sy = interior_stress(model, Vec<2>(0, 1e-3).asDiagonal(), spread_y);
  const double c11 = sx(0, 0) / 1e-3, c12 = sx(1, 1) / 1e-3;
  const double nu = c12 / c11;
  return {c11 * (1 - nu * nu), nu, sy(1, 1) / sx(0, 0), std::max(spread_x, spread_y)};
}

fl::LemModel model_of(fl::BondElement element) {
  fl::LemModel model;
  model.element = element;
  model.matrix.youngs_modulus = 3e9;
  model.matrix.poisson_ratio = 0.25;
  return model;
}

}  // namespace

TEST(TriangularLattice, FacetSpringModuliMatchUniformStrainTheory) {
  // ν = (1 − α)/(3 + α), E = 2E(1 + α)/(3 + α): exact on the regular lattice (physics.md §2).
  for (double alpha : {0.0, 1.0 / 3.0, 1.0, 2.0}) {
    auto model = model_of(fl::BondElement::facet_spring);
    model.shear_ratio = alpha;
    const Moduli m = effective_moduli(model);
    const double E0 = model.matrix.youngs_modulus;
    EXPECT_NEAR(m.poisson_ratio, (1 - alpha) / (3 + alpha), 1e-8) << "alpha " << alpha;
    EXPECT_NEAR(m.youngs_modulus / (2 * E0 * (1 + alpha) / (3 + alpha)), 1, 1e-8)
        << "alpha " << alpha;
    EXPECT_NEAR(m.c22_over_c11, 1, 1e-8);
    EXPECT_LE(m.spread, 1e-8);
  }
}

TEST(TriangularLattice, EulerBernoulliBeamModuliMatchTheory) {
  // α = h̄²: E = 2√3 E_b h̄ (1 + h̄²)/(3 + h̄²), ν = (1 − h̄²)/(3 + h̄²) (physics.md §2).
  for (double hbar : {0.1, 0.3, 0.5}) {
    auto model = model_of(fl::BondElement::euler_bernoulli_beam);
    model.beam_height_ratio = hbar;
    const Moduli m = effective_moduli(model);
    const double a = hbar * hbar, Eb = model.matrix.youngs_modulus;
    EXPECT_NEAR(m.poisson_ratio, (1 - a) / (3 + a), 1e-8) << "hbar " << hbar;
    EXPECT_NEAR(m.youngs_modulus / (2 * std::sqrt(3.0) * Eb * hbar * (1 + a) / (3 + a)), 1, 1e-8)
        << "hbar " << hbar;
    EXPECT_NEAR(m.c22_over_c11, 1, 1e-8);
    EXPECT_LE(m.spread, 1e-8);
  }
}

TEST(TriangularLattice, TimoshenkoBeamModuliMatchTheory) {
  // h̄² → h̄²/(1 + φ_T), φ_T = 12EI/(κGAL²) = 2(1 + ν_b) h̄²/κ with κ = 5/6 (physics.md §2).
  for (double hbar : {0.1, 0.3, 0.5}) {
    auto model = model_of(fl::BondElement::timoshenko_beam);
    model.beam_height_ratio = hbar;
    const Moduli m = effective_moduli(model);
    const double phi = 2 * (1 + model.matrix.poisson_ratio) * hbar * hbar / (5.0 / 6.0);
    const double a = hbar * hbar / (1 + phi), Eb = model.matrix.youngs_modulus;
    EXPECT_NEAR(m.poisson_ratio, (1 - a) / (3 + a), 1e-8) << "hbar " << hbar;
    EXPECT_NEAR(m.youngs_modulus / (2 * std::sqrt(3.0) * Eb * hbar * (1 + a) / (3 + a)), 1, 1e-8)
        << "hbar " << hbar;
    EXPECT_LE(m.spread, 1e-8);
  }
}
