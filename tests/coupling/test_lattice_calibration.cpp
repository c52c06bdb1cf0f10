// The calibration's patch tests (coupling/lattice_calibration.h) against closed forms:
// - the isotropic projection's E, ν from the bulk and shear moduli of a known material;
// - facet springs with α = 1 on a random lattice, also with a hole: a uniform strain is an
//   exact equilibrium, so E is the bonds' and ν = 0 (up to the contour nodes' free rotations);
// - the regular triangular lattice: E = 2E(1+α)/(3+α), ν = (1−α)/(3+α) (physics.md §2) after
//   removing the sample's surface effect, which is of order h/L (Richardson on h and h/2);
//   and of Euler–Bernoulli beams, as α = h̄².
#include <gtest/gtest.h>

#include <cmath>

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

fc::LatticeCalibration<2> calibrate(const LatticeGeometry<2>& g, double alpha,
                                    double beam_height_ratio = 0) {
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
                               forcechain::Reporter(true));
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
