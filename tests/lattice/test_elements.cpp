// 2D element stiffnesses against their closed forms (physics.md §2; frame_beam.h, facet_spring.h);
// the 3D ones: test_elements_3d.cpp.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "lattice/bond_stiffness.h"
#include "lattice/facet_spring.h"
#include "lattice/frame_beam.h"

namespace fl = forcechain::lattice;
using forcechain::Vec;
using K6 = Eigen::Matrix<double, 6, 6>;
using V6 = Eigen::Matrix<double, 6, 1>;

namespace {

constexpr double E = 2.5e9, A = 0.02, I = 3e-5, L = 0.7;

// u_local = R u_global for a bar at angle φ, written out independently of the library.
K6 rotation(double phi) {
  Eigen::Matrix3d r;
  r << std::cos(phi), std::sin(phi), 0, -std::sin(phi), std::cos(phi), 0, 0, 0, 1;
  K6 R = K6::Zero();
  R.block<3, 3>(0, 0) = r;
  R.block<3, 3>(3, 3) = r;
  return R;
}

// Translations along x and y and a rotation about the origin of the two nodes at a, b.
Eigen::Matrix<double, 6, 3> rigid_modes(const Vec<2>& a, const Vec<2>& b) {
  Eigen::Matrix<double, 6, 3> m = Eigen::Matrix<double, 6, 3>::Zero();
  const Vec<2> x[2] = {a, b};
  for (int n = 0; n < 2; ++n) {
    m(3 * n, 0) = 1;
    m(3 * n + 1, 1) = 1;
    m(3 * n, 2) = -x[n].y();
    m(3 * n + 1, 2) = x[n].x();
    m(3 * n + 2, 2) = 1;
  }
  return m;
}

// Symmetric, three rigid-body modes with zero force (1e-12 relative), rank 3.
void expect_element_properties(const K6& k, const Vec<2>& a, const Vec<2>& b) {
  EXPECT_LE((k - k.transpose()).norm(), 1e-14 * k.norm());
  const auto modes = rigid_modes(a, b);
  for (int m = 0; m < 3; ++m)
    EXPECT_LE((k * modes.col(m)).norm(), 1e-12 * k.norm() * modes.col(m).norm()) << "mode " << m;
  const Eigen::SelfAdjointEigenSolver<K6> eig(k);
  int rank = 0;
  for (int i = 0; i < 6; ++i)
    rank += eig.eigenvalues()[i] > 1e-10 * eig.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_EQ(rank, 3);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-10 * eig.eigenvalues().maxCoeff());  // semidefinite
}

}  // namespace

TEST(FrameBeam, LocalEntriesMatchEulerBernoulliClosedForm) {
  // Bar along x: local = global. Przemieniecki (1968) ch. 5 with φ = 0.
  const K6 k = fl::frame_beam_stiffness<2>(Vec<2>(0, 0), Vec<2>(L, 0), {E, A, I, 0});
  const double tol = 1e-13;
  EXPECT_NEAR(k(0, 0) / (E * A / L), 1, tol);
  EXPECT_NEAR(k(0, 3) / (E * A / L), -1, tol);
  EXPECT_NEAR(k(1, 1) / (12 * E * I / (L * L * L)), 1, tol);
  EXPECT_NEAR(k(1, 4) / (12 * E * I / (L * L * L)), -1, tol);
  EXPECT_NEAR(k(1, 2) / (6 * E * I / (L * L)), 1, tol);
  EXPECT_NEAR(k(2, 4) / (6 * E * I / (L * L)), -1, tol);
  EXPECT_NEAR(k(2, 2) / (4 * E * I / L), 1, tol);
  EXPECT_NEAR(k(5, 5) / (4 * E * I / L), 1, tol);
  EXPECT_NEAR(k(2, 5) / (2 * E * I / L), 1, tol);
  EXPECT_EQ(k(0, 1), 0);  // axial and bending uncoupled
  EXPECT_EQ(k(0, 2), 0);
  expect_element_properties(k, Vec<2>(0, 0), Vec<2>(L, 0));
}

TEST(FrameBeam, TimoshenkoEntriesMatchClosedForm) {
  // φ = 12EI/(κGAL²); bending block scaled by 1/(1+φ), θθ entries (4+φ) and (2−φ).
  const double G = E / (2 * 1.25), phi = fl::timoshenko_shear_parameter({E, A, I, 0}, L, G);
  EXPECT_NEAR(phi, 12 * E * I / (5.0 / 6.0 * G * A * L * L), 1e-15 * phi);
  const K6 k = fl::frame_beam_stiffness<2>(Vec<2>(0, 0), Vec<2>(L, 0), {E, A, I, phi});
  const double c = E * I / (L * L * L * (1 + phi)), tol = 1e-13;
  EXPECT_NEAR(k(0, 0) / (E * A / L), 1, tol);
  EXPECT_NEAR(k(1, 1) / (12 * c), 1, tol);
  EXPECT_NEAR(k(1, 2) / (6 * c * L), 1, tol);
  EXPECT_NEAR(k(2, 2) / ((4 + phi) * c * L * L), 1, tol);
  EXPECT_NEAR(k(2, 5) / ((2 - phi) * c * L * L), 1, tol);
  expect_element_properties(k, Vec<2>(0, 0), Vec<2>(L, 0));
}

TEST(FrameBeam, RotatedBarIsRotatedStiffness) {
  // K(φ) = Rᵀ K(0) R for a bar at angle φ (frame invariance), to 1e-13 relative.
  const K6 k0 = fl::frame_beam_stiffness<2>(Vec<2>(0, 0), Vec<2>(L, 0), {E, A, I, 0.3});
  for (double phi : {0.3, 1.2, 2.5, -2.0}) {
    const Vec<2> a(0.4, -1.1), b = a + L * Vec<2>(std::cos(phi), std::sin(phi));
    const K6 k = fl::frame_beam_stiffness<2>(a, b, {E, A, I, 0.3});
    const K6 R = rotation(phi);
    EXPECT_LE((k - R.transpose() * k0 * R).norm(), 1e-13 * k0.norm()) << "angle " << phi;
    expect_element_properties(k, a, b);
  }
}

TEST(FacetSpring, LocalEntriesMatchRigidBodySpringClosedForm) {
  // Facet at the midpoint (regular lattice): k_n = EA/L on u, k_s = αEA/L on v,
  // θθ: k_s L²/4 ± k_θ, vθ: ±k_s L/2, with A = ℓt, k_θ = E(tℓ³/12)/L (physics.md §2).
  const double ell = 0.4, t = 0.05, alpha = 0.7;
  const Vec<2> a(0, 0), b(L, 0), c(L / 2, 0);
  const K6 k = fl::facet_spring_stiffness<2>(a, b, {c, ell, t, E, alpha});
  const double kn = E * ell * t / L, ks = alpha * kn, kt = E * t * ell * ell * ell / 12 / L,
               tol = 1e-13;
  EXPECT_NEAR(k(0, 0) / kn, 1, tol);
  EXPECT_NEAR(k(0, 3) / kn, -1, tol);
  EXPECT_NEAR(k(1, 1) / ks, 1, tol);
  EXPECT_NEAR(k(1, 4) / ks, -1, tol);
  EXPECT_NEAR(k(1, 2) / (ks * L / 2), 1, tol);
  EXPECT_NEAR(k(1, 5) / (ks * L / 2), 1, tol);
  EXPECT_NEAR(k(2, 2) / (ks * L * L / 4 + kt), 1, tol);
  EXPECT_NEAR(k(2, 5) / (ks * L * L / 4 - kt), 1, tol);
  EXPECT_EQ(k(0, 1), 0);
  EXPECT_EQ(k(0, 2), 0);
  expect_element_properties(k, a, b);
}

TEST(FacetSpring, OffCentreFacetCouplesNormalSpringToRotation) {
  // Facet centroid offset by τ across the bond: θ_a = 1 moves a's arm end by (−τ, L/2), so
  // K_θaθa = k_n τ² + k_s L²/4 + k_θ; the normal spring stretches by τ and pulls node a
  // towards b with k_n τ, so K_uaθa = −k_n τ (K u is minus the element's force on the node).
  const double ell = 0.4, t = 0.05, alpha = 1.0, tau = 0.13;
  const Vec<2> a(0, 0), b(L, 0), c(L / 2, tau);
  const K6 k = fl::facet_spring_stiffness<2>(a, b, {c, ell, t, E, alpha});
  const double kn = E * ell * t / L, ks = alpha * kn, kt = E * t * ell * ell * ell / 12 / L;
  EXPECT_NEAR(k(2, 2) / (kn * tau * tau + ks * L * L / 4 + kt), 1, 1e-13);
  EXPECT_NEAR(k(0, 2) / (-kn * tau), 1, 1e-13);
  expect_element_properties(k, a, b);
}

TEST(FacetSpring, RotatedBondIsRotatedStiffness) {
  const double ell = 0.4, t = 0.05, alpha = 1.0 / 3.0;
  const K6 k0 = fl::facet_spring_stiffness<2>(Vec<2>(0, 0), Vec<2>(L, 0),
                                              {Vec<2>(0.3, 0.05), ell, t, E, alpha});
  for (double phi : {0.3, 1.2, 2.5, -2.0}) {
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(phi).toRotationMatrix();
    const Vec<2> a(0.4, -1.1), b = a + r * Vec<2>(L, 0), c = a + r * Vec<2>(0.3, 0.05);
    const K6 k = fl::facet_spring_stiffness<2>(a, b, {c, ell, t, E, alpha});
    const K6 R = rotation(phi);
    EXPECT_LE((k - R.transpose() * k0 * R).norm(), 1e-13 * k0.norm()) << "angle " << phi;
    expect_element_properties(k, a, b);
  }
}

TEST(BondStiffness, DispatchesOnElementAndPhase) {
  // One interface bond of length L with facet ℓ: h = ℓ (ratio 0) or ratio·L; A = h t, I = t h³/12.
  forcechain::LatticeGeometry<2> g;
  g.thickness = 0.05;
  g.node_position = {Vec<2>(0, 0), Vec<2>(0, L)};
  g.bond_nodes = {{0, 1}};
  g.bond_kind = {forcechain::BondKind::interface};
  g.bond_length = {L};
  const double ell = 0.3;
  g.bond_area = {ell * g.thickness};
  g.bond_facet_center = {Vec<2>(0, L / 2)};
  fl::LemModel model;
  model.interface.youngs_modulus = 7e8;
  model.interface.poisson_ratio = 0.2;
  model.matrix.youngs_modulus = 1;  // must not be used

  EXPECT_EQ(&fl::bond_phase(g, 0, model), &model.interface);
  const double t = g.thickness, Ei = 7e8;
  model.element = fl::BondElement::euler_bernoulli_beam;
  EXPECT_LE((fl::bond_stiffness(g, 0, model) -
             fl::frame_beam_stiffness<2>(g.node_position[0], g.node_position[1],
                                         {Ei, ell * t, t * ell * ell * ell / 12, 0}))
                .norm(),
            1e-14 * Ei);
  model.beam_height_ratio = 0.2;
  const double h = 0.2 * L, Ab = h * t, Ib = t * h * h * h / 12;
  EXPECT_LE((fl::bond_stiffness(g, 0, model) -
             fl::frame_beam_stiffness<2>(g.node_position[0], g.node_position[1], {Ei, Ab, Ib, 0}))
                .norm(),
            1e-14 * Ei);
  model.element = fl::BondElement::timoshenko_beam;
  const double G = Ei / (2 * 1.2), phi = 12 * Ei * Ib / (5.0 / 6.0 * G * Ab * L * L);
  EXPECT_LE((fl::bond_stiffness(g, 0, model) -
             fl::frame_beam_stiffness<2>(g.node_position[0], g.node_position[1], {Ei, Ab, Ib, phi}))
                .norm(),
            1e-14 * Ei);
  model.element = fl::BondElement::facet_spring;
  model.shear_ratio = 0.5;
  EXPECT_LE((fl::bond_stiffness(g, 0, model) -
             fl::facet_spring_stiffness<2>(g.node_position[0], g.node_position[1],
                                           {Vec<2>(0, L / 2), ell, t, Ei, 0.5}))
                .norm(),
            1e-14 * Ei);
}
