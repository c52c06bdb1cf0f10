// The calibration's patch tests (coupling/lattice_calibration.h) against closed forms:
// - the isotropic projection's E, ν from the bulk and shear moduli of a known material;
// - facet springs with α = 1 on a random lattice, also with a hole: a uniform strain is an
//   exact equilibrium, so E is the bonds' and ν = 0 (up to the contour nodes' free rotations);
// - the regular triangular lattice: E = 2E(1+α)/(3+α), ν = (1−α)/(3+α) (physics.md §2) after
//   removing the sample's surface effect, which is of order h/L (Richardson on h and h/2);
//   and of Euler–Bernoulli beams, as α = h̄²;
// - 3D: facet springs with α = 1 on a random lattice, the FCC lattice of facet springs and of
//   square beams against the closed forms of tests/lattice/fcc_moduli.h (physics.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "../lattice/fcc_moduli.h"
#include "core/random.h"
#include "coupling/lattice_calibration.h"
#include "mesh/lattice_builder.h"

namespace fc = forcechain::coupling;
namespace fm = forcechain::mesh;
namespace fl = forcechain::lattice;
using forcechain::Box;
using forcechain::LatticeGeometry;
using forcechain::Vec;

namespace {

constexpr double bond_modulus = 1e9;

LatticeGeometry<2> lattice(fm::LatticeType type, double h, double height,
                           fm::LatticeShape shape = fm::LatticeShape::box, double radius = 0) {
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(1, height);
  fm::LatticeParameters p;
  p.type = type;
  p.spacing = h;
  p.shape = shape;
  p.radius = radius;
  forcechain::RandomStream random(11, "lattice");
  return fm::build_lattice<2>(box, p, random, forcechain::Reporter(true));
}

template <int dim>
fc::LatticeCalibration<dim> calibrate(const LatticeGeometry<dim>& g, double alpha,
                                      double beam_height_ratio = 0, bool held = false) {
  fl::LemModel model;
  model.element =
      beam_height_ratio > 0 ? fl::BondElement::euler_bernoulli_beam : fl::BondElement::facet_spring;
  model.shear_ratio = alpha;
  model.beam_height_ratio = beam_height_ratio;
  model.matrix.youngs_modulus = bond_modulus;
  model.particle = model.interface = model.matrix;
  fl::SolverParameters solver;
  solver.tolerance = 1e-12;
  forcechain::Timings timings;
  return fc::calibrate_lattice(g, model, solver, MPI_COMM_WORLD, timings,
                               forcechain::Reporter(true), 1e-4, held);
}

LatticeGeometry<3> lattice_3d(fm::LatticeType type, double spacing, const Vec<3>& max) {
  Box<3> box;
  box.min = Vec<3>::Zero();
  box.max = max;
  fm::LatticeParameters p;
  p.type = type;
  p.spacing = spacing;
  forcechain::RandomStream random(11, "lattice");
  return fm::build_lattice<3>(box, p, random, forcechain::Reporter(true));
}

}  // namespace

TEST(IsotropicModuli, RecoverEAndNuFromBulkAndShear) {
  const double E = 3e9, nu = 0.27;
  double e = 0, n = 0;
  // In-plane (2D): k = λ + μ = E/(2(1 − ν)), μ = E/(2(1 + ν)) with λ = Eν/(1 − ν²).
  fc::isotropic_moduli<2>(E / (2 * (1 - nu)), E / (2 * (1 + nu)), e, n);
  EXPECT_NEAR(e / E, 1, 1e-14);
  EXPECT_NEAR(n, nu, 1e-14);
  // 3D: K = E/(3(1 − 2ν)).
  fc::isotropic_moduli<3>(E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu)), e, n);
  EXPECT_NEAR(e / E, 1, 1e-14);
  EXPECT_NEAR(n, nu, 1e-14);
}

TEST(LatticeCalibration, FacetSpringsWithAlphaOneAreTheBondMaterialWithNuZero) {
  const auto c = calibrate(lattice(fm::LatticeType::random, 0.03, 1.0), 1.0);
  // Exact but for the contour nodes' rotations (free), measured 1.2e-4 at L/h = 33.
  EXPECT_NEAR(c.youngs_modulus / bond_modulus, 1, 1e-3);
  EXPECT_NEAR(c.poisson_ratio, 0, 1e-3);
  EXPECT_LT(c.anisotropy, 1e-3);
  EXPECT_LT(c.max_relative_residual, 1e-11);
  // Shear: C_33 = μ = E/2 for ν = 0 (Voigt, engineering shear).
  EXPECT_NEAR(c.stiffness(2, 2) / (bond_modulus / 2), 1, 2e-3);
}

TEST(LatticeCalibration, AHolesContourIsPartOfThePatchSoTheMaterialIsMeasured) {
  // Without the hole's nodes in the patch this is the holed plate's apparent modulus: 0.82 E,
  // ν = 0.08 (measured, the hole takes 12.6 % of the area).
  const auto c = calibrate(
      lattice(fm::LatticeType::random, 0.03, 1.0, fm::LatticeShape::plate_with_hole, 0.2), 1.0);
  EXPECT_NEAR(c.youngs_modulus / bond_modulus, 1, 2e-3);
  EXPECT_NEAR(c.poisson_ratio, 0, 2e-3);
}

TEST(LatticeCalibration, RegularTriangularLatticeGivesTheClosedFormsAfterTheSurfaceEffect) {
  const double row = std::sqrt(3.0) / 2;  // rows per bond length: a 20 × 20·√3/2 sample at h
  for (double alpha : {0.0, 1.0 / 3.0, 2.0}) {
    const auto coarse = calibrate(lattice(fm::LatticeType::triangular, 0.05, row), alpha);
    const auto fine = calibrate(lattice(fm::LatticeType::triangular, 0.025, row), alpha);
    const double e_exact = 2 * bond_modulus * (1 + alpha) / (3 + alpha);
    const double nu_exact = (1 - alpha) / (3 + alpha);
    // The surface effect halves with h: the error of E is first order (measured 1.8 % at
    // h = 0.05 for α = 1/3), Richardson's 2 E(h/2) − E(h) removes it.
    const double ratio =
        std::abs(fine.youngs_modulus - e_exact) / std::abs(coarse.youngs_modulus - e_exact);
    EXPECT_NEAR(ratio, 0.5, 0.05) << "alpha " << alpha;
    EXPECT_NEAR((2 * fine.youngs_modulus - coarse.youngs_modulus) / e_exact, 1, 2e-3)
        << "alpha " << alpha;
    EXPECT_NEAR(2 * fine.poisson_ratio - coarse.poisson_ratio, nu_exact, 2e-3) << "alpha " << alpha;
    EXPECT_NEAR(fine.poisson_ratio, nu_exact, 5e-3) << "alpha " << alpha;
    EXPECT_NEAR(fine.anisotropy / coarse.anisotropy, 0.5, 0.05) << "alpha " << alpha;
  }
}

TEST(LatticeCalibration, RegularLatticeOfBeamsGivesTheBeamLatticeFormulas) {
  // Euler–Bernoulli beams of height h̄L on the triangular lattice act as α = h̄² (physics.md §2):
  // E = 2√3 E_b h̄ (1 + h̄²)/(3 + h̄²), ν = (1 − h̄²)/(3 + h̄²); Richardson on h and h/2 as above.
  const double row = std::sqrt(3.0) / 2;
  for (double hbar : {0.2, 0.5}) {
    const auto coarse = calibrate(lattice(fm::LatticeType::triangular, 0.05, row), 0, hbar);
    const auto fine = calibrate(lattice(fm::LatticeType::triangular, 0.025, row), 0, hbar);
    const double a = hbar * hbar;
    const double e_exact = 2 * std::sqrt(3.0) * bond_modulus * hbar * (1 + a) / (3 + a);
    const double nu_exact = (1 - a) / (3 + a);
    EXPECT_NEAR((2 * fine.youngs_modulus - coarse.youngs_modulus) / e_exact, 1, 2e-3)
        << "hbar " << hbar;
    EXPECT_NEAR(2 * fine.poisson_ratio - coarse.poisson_ratio, nu_exact, 2e-3) << "hbar " << hbar;
  }
}

// 3D: the patch tests with the contour's rotations held at zero are exact where u = ε x, θ = 0 is
// the interior's equilibrium (facet springs with α = 1 on any lattice; the FCC lattice, which is
// centrosymmetric with an isotropic second moment of its bond directions); with the rotations
// free (the default) the contour nodes relax, which can only soften the sample (Clapeyron:
// C_II = 2W/(V ε²), and W is minimised over more unknowns), by a surface effect that falls with
// the sample's size in bond lengths.

TEST(LatticeCalibration3D, FacetSpringsWithAlphaOneAreTheBondMaterialWithNuZero) {
  const auto unit_cube = [](double h) {
    return lattice_3d(fm::LatticeType::random, h / fm::random_mean_bond_over_spacing_3d,
                      Vec<3>(1, 1, 1));
  };
  const auto fine = unit_cube(0.1), coarse = unit_cube(0.2);  // about 3400 and 600 nodes
  // Held: E = E_b, ν = 0, C = diag(E, E, E, E/2, E/2, E/2) to rounding (physics.md §2); 1e-10
  // leaves the solves' 1e-12 residual room.
  const auto held = calibrate(fine, 1.0, 0, true);
  EXPECT_NEAR(held.youngs_modulus / bond_modulus, 1, 1e-10);
  EXPECT_NEAR(held.poisson_ratio, 0, 1e-10);
  EXPECT_LT(held.anisotropy, 1e-10);
  for (int I = 0; I < 6; ++I)
    for (int J = 0; J < 6; ++J)
      EXPECT_NEAR(held.stiffness(I, J) / bond_modulus,
                  I != J  ? 0
                  : I < 3 ? 1
                          : 0.5,
                  1e-10)
          << I << ", " << J;
  // Free: softer in every strain state, and the deficit a surface effect: at least first order
  // in h/L (the contour layer's share of the sample halves with h; measured 0.31 from
  // L/h = 5 to 10, where E is 1.2e-3 low, ten times the 2D test's 1.2e-4 at L/h = 33: a cube has
  // 6h/L of its cells on the contour, a square 4h/L).
  const auto free_fine = calibrate(fine, 1.0), free_coarse = calibrate(coarse, 1.0);
  for (int I = 0; I < 6; ++I) EXPECT_LT(free_fine.stiffness(I, I), held.stiffness(I, I)) << I;
  const double deficit_fine = 1 - free_fine.youngs_modulus / bond_modulus;
  const double deficit_coarse = 1 - free_coarse.youngs_modulus / bond_modulus;
  EXPECT_GT(deficit_fine, 0);
  EXPECT_LT(deficit_fine, 0.5 * deficit_coarse);
  EXPECT_LT(std::abs(free_fine.poisson_ratio), 0.5 * std::abs(free_coarse.poisson_ratio));
  EXPECT_LT(free_fine.anisotropy, 0.5 * free_coarse.anisotropy);
  EXPECT_LT(free_fine.max_relative_residual, 1e-11);
}

TEST(LatticeCalibration3D, FccLatticeGivesTheClosedFormsAfterTheSurfaceEffect) {
  // FCC cubes of n layers (0.1 apart, bond length 0.1√2), closed forms of fcc_moduli.h.
  const double layer = 0.1;
  const auto cube = [&](int n) {
    return lattice_3d(fm::LatticeType::fcc, layer * std::sqrt(2.0), Vec<3>::Constant(n * layer));
  };
  const auto small = cube(4), large = cube(8);  // 63 and 365 nodes
  {
    SCOPED_TRACE("facet springs");
    const auto exact = forcechain::test::fcc_facet_spring_moduli(bond_modulus, 0.5);
    // Held: u = ε x is the solution, and the box's faces halve the cells and the facets in
    // them, so the sample's bonds tile it as the infinite lattice's do: the closed forms at
    // any size, the cubic stiffness entry by entry, to 1e-8 (solves to 1e-12).
    const auto held = calibrate(small, 0.5, 0, true);
    EXPECT_NEAR(held.youngs_modulus / exact.youngs_modulus, 1, 1e-8);
    EXPECT_NEAR(held.poisson_ratio, exact.poisson_ratio, 1e-8);
    const auto cubic = forcechain::test::fcc_cubic_stiffness(bond_modulus, 0.5);
    for (int I = 0; I < 6; ++I)
      for (int J = 0; J < 6; ++J) {
        const double c =
            I < 3 && J < 3 ? (I == J ? cubic.c11 : cubic.c12) : (I == J ? cubic.c44 : 0.0);
        EXPECT_NEAR(held.stiffness(I, J) / bond_modulus, c / bond_modulus, 1e-8) << I << ", " << J;
      }
    // Free: the contour relaxes, softer in every strain state, a surface effect of at least
    // first order in 1/n (measured: E 2.5 % low at n = 4, 0.67 % at 8).
    const auto free_small = calibrate(small, 0.5), free_large = calibrate(large, 0.5);
    for (int I = 0; I < 6; ++I) EXPECT_LT(free_small.stiffness(I, I), held.stiffness(I, I)) << I;
    const double deficit_small = 1 - free_small.youngs_modulus / exact.youngs_modulus;
    const double deficit_large = 1 - free_large.youngs_modulus / exact.youngs_modulus;
    EXPECT_GT(deficit_large, 0);
    EXPECT_LT(deficit_large, 0.5 * deficit_small);
  }
  {
    SCOPED_TRACE("beams");
    // Square beams h̄ = 0.3 (α = h̄²): a bond in a face keeps its whole section h̄²L² where its
    // facet is halved, so a sample of n layers is stiffer by exactly the face layers' share,
    // E(n) = E (1 + 1/n), ν unchanged, the solution being u = ε x: Richardson on n and 2n (as the
    // 2D test on h and h/2) leaves the closed form to 1e-8.
    const auto exact = forcechain::test::fcc_square_beam_moduli(bond_modulus, 0.3);
    const auto coarse = calibrate(small, 0, 0.3, true), fine = calibrate(large, 0, 0.3, true);
    EXPECT_NEAR((2 * fine.youngs_modulus - coarse.youngs_modulus) / exact.youngs_modulus, 1, 1e-8);
    EXPECT_NEAR(fine.poisson_ratio, exact.poisson_ratio, 1e-8);
    EXPECT_NEAR(coarse.poisson_ratio, exact.poisson_ratio, 1e-8);
    const auto free_small = calibrate(small, 0, 0.3);
    for (int I = 0; I < 6; ++I) EXPECT_LT(free_small.stiffness(I, I), coarse.stiffness(I, I)) << I;
  }
}
