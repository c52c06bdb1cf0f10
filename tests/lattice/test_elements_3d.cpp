// The 3D bond elements against their closed forms (physics.md §2; frame_beam.h, facet_spring.h,
// bond_stiffness.h): Przemieniecki's 12×12 beam and its cantilever, the piecewise beam's series
// flexibility, the rigid-body–spring element against the distributed springs it stands for, and
// bond_stiffness<3> against the direct element calls.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/errors.h"
#include "lattice/bond_stiffness.h"
#include "lattice/facet_spring.h"
#include "lattice/frame_beam.h"

namespace fl = forcechain::lattice;
using forcechain::BondKind;
using forcechain::LatticeGeometry;
using forcechain::NodePhase;
using forcechain::Vec;
using Mat3 = Eigen::Matrix3d;
using M6 = Eigen::Matrix<double, 6, 6>;
using K12 = Eigen::Matrix<double, 12, 12>;
using V12 = Eigen::Matrix<double, 12, 1>;

namespace {

constexpr double E = 2.5e9, nu = 0.25, G = E / (2 * (1 + nu)), kappa = 5.0 / 6.0;
constexpr double A = 0.02, Iz = 1.7e-5, Iy = 3e-5, J = 4e-5, L = 0.7;
// Timoshenko's parameters written out (Przemieniecki 1968, ch. 5).
const double phi_y = 12 * E * Iz / (kappa * G * A * L * L);
const double phi_z = 12 * E * Iy / (kappa * G * A * L * L);

fl::BeamSection section(double shear_y, double shear_z, const Vec<3>& axis) {
  return {E, A, Iz, shear_y, Iy, J, G, shear_z, axis};
}

Mat3 cross_matrix(const Vec<3>& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// diag(R, R, R, R): a rotation acting on u and θ of both nodes.
K12 blocks(const Mat3& R) {
  K12 Q = K12::Zero();
  for (int k = 0; k < 4; ++k) Q.block<3, 3>(3 * k, 3 * k) = R;
  return Q;
}

// A rigid motion of the whole configuration, x ↦ R x + t.
struct Placement {
  Mat3 R;
  Vec<3> t;
  Vec<3> operator()(const Vec<3>& x) const { return R * x + t; }
};

std::vector<Placement> placements() {
  return {{Eigen::AngleAxisd(0.7, Vec<3>(1, 2, -0.5).normalized()).toRotationMatrix(),
           Vec<3>(0.3, -0.2, 0.5)},
          {Eigen::AngleAxisd(2.3, Vec<3>(-0.4, 0.1, 1).normalized()).toRotationMatrix(),
           Vec<3>(-1.1, 0.4, 0.2)},
          {Eigen::AngleAxisd(-1.9, Vec<3>(0.2, -1, 0.3).normalized()).toRotationMatrix(),
           Vec<3>(0.0, 2.0, -0.7)}};
}

// Translations along e_k, and rotations ω = e_k about the origin: u = ω × x, θ = ω.
Eigen::Matrix<double, 12, 6> rigid_modes(const Vec<3>& a, const Vec<3>& b) {
  Eigen::Matrix<double, 12, 6> m = Eigen::Matrix<double, 12, 6>::Zero();
  const Vec<3> x[2] = {a, b};
  for (int n = 0; n < 2; ++n)
    for (int k = 0; k < 3; ++k) {
      const Vec<3> w = Vec<3>::Unit(k);
      m(6 * n + k, k) = 1;
      m.block<3, 1>(6 * n, 3 + k) = w.cross(x[n]);
      m.block<3, 1>(6 * n + 3, 3 + k) = w;
    }
  return m;
}

// Symmetric (1e-14: the products Bᵀ D B and Qᵀ K Q round), the six rigid-body modes carry no
// force (1e-10 of ‖K‖‖u‖, as the arms' products cancel at coordinates of order 1), positive
// semidefinite and of rank 6 (eigenvalues counted above 1e-10 of the largest: the rigid modes'
// round to 1e-16 of it, the elastic ones of these sections are above 1e-4 of it).
void expect_element_properties(const K12& k, const Vec<3>& a, const Vec<3>& b) {
  EXPECT_LE((k - k.transpose()).norm(), 1e-14 * k.norm());
  const auto modes = rigid_modes(a, b);
  for (int m = 0; m < 6; ++m)
    EXPECT_LE((k * modes.col(m)).norm(), 1e-10 * k.norm() * modes.col(m).norm()) << "mode " << m;
  const Eigen::SelfAdjointEigenSolver<K12> eig(k);
  const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
  int rank = 0;
  for (int i = 0; i < 12; ++i) rank += eig.eigenvalues()[i] > 1e-10 * top;
  EXPECT_EQ(rank, 6);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-10 * top);
}

// Przemieniecki (1968) ch. 5, entry by entry, on (u, v, w, θx, θy, θz) of a then b, local frame.
K12 przemieniecki(double shear_y, double shear_z) {
  K12 k = K12::Zero();
  const auto set = [&](int i, int j, double value) { k(i, j) = k(j, i) = value; };
  const double ka = E * A / L, kt = G * J / L;
  const double cz = E * Iz / (L * L * L * (1 + shear_y)), cy = E * Iy / (L * L * L * (1 + shear_z));
  set(0, 0, ka), set(6, 6, ka), set(0, 6, -ka);
  set(3, 3, kt), set(9, 9, kt), set(3, 9, -kt);
  set(1, 1, 12 * cz), set(7, 7, 12 * cz), set(1, 7, -12 * cz);
  set(1, 5, 6 * L * cz), set(1, 11, 6 * L * cz), set(5, 7, -6 * L * cz), set(7, 11, -6 * L * cz);
  set(5, 5, (4 + shear_y) * L * L * cz), set(11, 11, (4 + shear_y) * L * L * cz);
  set(5, 11, (2 - shear_y) * L * L * cz);
  set(2, 2, 12 * cy), set(8, 8, 12 * cy), set(2, 8, -12 * cy);
  set(2, 4, -6 * L * cy), set(2, 10, -6 * L * cy), set(4, 8, 6 * L * cy), set(8, 10, 6 * L * cy);
  set(4, 4, (4 + shear_z) * L * L * cy), set(10, 10, (4 + shear_z) * L * L * cy);
  set(4, 10, (2 - shear_z) * L * L * cy);
  return k;
}

// The flexibility at b of the element clamped at a, in the local frame whose rows are `axes`:
// F = R₆ K_bb⁻¹ R₆ᵀ on (u, v, w, θx, θy, θz) against the tip load (N, V_y, V_z, T, M_y, M_z).
M6 local_tip_flexibility(const K12& k, const Mat3& axes) {
  const M6 kbb = k.bottomRightCorner<6, 6>();
  M6 R = M6::Zero();
  R.topLeftCorner<3, 3>() = R.bottomRightCorner<3, 3>() = axes;
  return R * kbb.inverse() * R.transpose();
}

// Every entry within `tol` of its scale √(F_ii F_jj) (the entries span seven decades, from the
// axial L/(EA) to the bending L³/(3EI)).
void expect_flexibility(const M6& f, const M6& reference, double tol) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_LE(std::abs(f(i, j) - reference(i, j)),
                tol * std::sqrt(reference(i, i) * reference(j, j)))
          << "entry " << i << ", " << j << ": " << f(i, j) << " against " << reference(i, j);
}

// The cantilever's closed-form flexibility of a beam whose bending planes have the compliances
// f(I) = [vv vt; vt tt] (x–y: (v, θz) with I_z; x–z: (w, θy) with I_y, θ_y = −dw/dx).
struct PlaneFlexibility {
  double vv, vt, tt;
};
M6 cantilever_flexibility(double axial, double twist, const PlaneFlexibility& xy,
                          const PlaneFlexibility& xz) {
  M6 f = M6::Zero();
  f(0, 0) = axial;
  f(3, 3) = twist;
  f(1, 1) = xy.vv, f(1, 5) = f(5, 1) = xy.vt, f(5, 5) = xy.tt;
  f(2, 2) = xz.vv, f(2, 4) = f(4, 2) = -xz.vt, f(4, 4) = xz.tt;
  return f;
}

// A planar convex polygon (a Voronoi facet), its integrals by the edge-midpoint rule on the fan
// of triangles from the first vertex, exact for quadratic integrands.
struct Polygon {
  std::vector<Vec<3>> vertices;

  double integrate(const std::function<double(const Vec<3>&)>& f) const {
    double sum = 0;
    for (std::size_t i = 1; i + 1 < vertices.size(); ++i) {
      const Vec<3>&p = vertices[0], &q = vertices[i], &r = vertices[i + 1];
      const double area = 0.5 * (q - p).cross(r - p).norm();
      sum += area / 3 * (f((p + q) / 2) + f((q + r) / 2) + f((r + p) / 2));
    }
    return sum;
  }
  double area() const {
    return integrate([](const Vec<3>&) { return 1.0; });
  }
  Vec<3> centroid() const {
    Vec<3> c;
    for (int k = 0; k < 3; ++k) c[k] = integrate([k](const Vec<3>& x) { return x[k]; }) / area();
    return c;
  }
  Mat3 second_moment() const {
    const Vec<3> c = centroid();
    Mat3 s;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        s(i, j) = integrate([&](const Vec<3>& x) { return (x - c)[i] * (x - c)[j]; });
    return s;
  }
  fl::FacetSpring<3> facet(double youngs_modulus, double alpha) const {
    return {centroid(), area(), second_moment(), youngs_modulus, alpha};
  }
};

// A pentagon in the plane x = 0.45 L across the bond (0, 0, 0)–(L, 0, 0), its centroid off the
// bond's axis, placed by `p`.
Polygon pentagon(const Placement& p) {
  const double yz[5][2] = {
      {-0.11, -0.07}, {0.09, -0.10}, {0.14, 0.03}, {0.02, 0.12}, {-0.12, 0.06}};
  Polygon polygon;
  for (const auto& v : yz) polygon.vertices.push_back(p(Vec<3>(0.45 * L, v[0], v[1])));
  return polygon;
}

// The square of side s centred at x = 0.5 L, its sides along y and z, placed by `p`.
Polygon square(double s, const Placement& p) {
  Polygon polygon;
  for (const auto& v : {Vec<3>(0, -1, -1), Vec<3>(0, 1, -1), Vec<3>(0, 1, 1), Vec<3>(0, -1, 1)})
    polygon.vertices.push_back(p(Vec<3>(0.5 * L, 0, 0) + s / 2 * v));
  return polygon;
}

V12 random_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1, 1);
  V12 u;
  for (int i = 0; i < 12; ++i) u[i] = uniform(rng);
  return u;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Frame beam

TEST(FrameBeam3d, LocalEntriesMatchPrzemieniecki) {
  // Bar along x with y the principal axis: local = global. Every one of the 144 entries, the
  // nonzero ones to 1e-12 of themselves (a few roundings), the others to 1e-12 of ‖K‖;
  // Euler–Bernoulli (φ = 0) and Timoshenko.
  for (const auto& [sy, sz] : {std::pair{0.0, 0.0}, std::pair{phi_y, phi_z}}) {
    const K12 k = fl::frame_beam_stiffness<3>(Vec<3>::Zero(), L * Vec<3>::UnitX(),
                                              section(sy, sz, Vec<3>::UnitY()));
    const K12 reference = przemieniecki(sy, sz);
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        EXPECT_LE(std::abs(k(i, j) - reference(i, j)),
                  1e-12 * (reference(i, j) != 0 ? std::abs(reference(i, j)) : reference.norm()))
            << "entry " << i << ", " << j << " (φ_y = " << sy << ")";
    expect_element_properties(k, Vec<3>::Zero(), L * Vec<3>::UnitX());
  }
}

TEST(FrameBeam3d, RotatedConfigurationIsRotatedStiffness) {
  // Moving the bond and its section's axis by x ↦ R x + t moves the stiffness to Q K Qᵀ,
  // Q = diag(R, R, R, R) (frame invariance), to 1e-12 of ‖K‖: the local matrix above carried by
  // rotations built here, independently of the library's direction cosines.
  const Vec<3> a0 = Vec<3>::Zero(), b0 = L * Vec<3>::UnitX();
  for (const auto& [sy, sz] : {std::pair{0.0, 0.0}, std::pair{phi_y, phi_z}}) {
    const K12 k0 = przemieniecki(sy, sz);
    for (const Placement& p : placements()) {
      const K12 k =
          fl::frame_beam_stiffness<3>(p(a0), p(b0), section(sy, sz, p.R * Vec<3>::UnitY()));
      const K12 Q = blocks(p.R);
      EXPECT_LE((k - Q * k0 * Q.transpose()).norm(), 1e-12 * k0.norm());
      expect_element_properties(k, p(a0), p(b0));
    }
  }
}

TEST(FrameBeam3d, AxisymmetricSectionNeedsNoAxis) {
  // I_y = I_z and φ_y = φ_z: the bending is the same about every transverse axis, so the zero
  // axis (any perpendicular) gives the stiffness of every explicit one, to 1e-12 of ‖K‖.
  const fl::BeamSection round{E, A, Iz, phi_y, Iz, J, G, phi_y, Vec<3>::Zero()};
  for (const Placement& p : placements()) {
    const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX());
    const K12 k = fl::frame_beam_stiffness<3>(a, b, round);
    for (double angle : {0.0, 0.9, 2.0}) {
      fl::BeamSection explicit_axis = round;
      explicit_axis.principal_axis = p.R * Vec<3>(0, std::cos(angle), std::sin(angle));
      EXPECT_LE((fl::frame_beam_stiffness<3>(a, b, explicit_axis) - k).norm(), 1e-12 * k.norm());
    }
    expect_element_properties(k, a, b);
  }
  fl::BeamSection oblique = round;
  oblique.principal_axis = Vec<3>(1, 1, 0);
  EXPECT_THROW(fl::frame_beam_stiffness<3>(Vec<3>::Zero(), Vec<3>::UnitX(), oblique),
               std::invalid_argument);  // the axis must be ⟂ the bond
  fl::BeamSection no_torsion = round;
  no_torsion.torsion_constant = 0;
  EXPECT_THROW(fl::frame_beam_stiffness<3>(Vec<3>::Zero(), Vec<3>::UnitX(), no_torsion),
               std::invalid_argument);
}

TEST(FrameBeam3d, CantileverMatchesBeamTheory) {
  // Node a clamped, b loaded, on a bond in a general direction: tip deflection P L³/(3EI)
  // (+ P L/(κGA) Timoshenko) along y and z, tip rotation P L²/(2EI) (θ_y = −dw/dx: −),
  // the end moment's rotation M L/(EI), the twist T L/(GJ), the stretch N L/(EA). Each entry to
  // 1e-12 of its scale √(F_ii F_jj) (inverting K_bb loses a few digits to the spread of its
  // entries, axial EA/L against bending EI/L³).
  for (bool timoshenko : {false, true}) {
    const double sy = timoshenko ? phi_y : 0, sz = timoshenko ? phi_z : 0;
    const double shear = timoshenko ? L / (kappa * G * A) : 0;
    const auto plane = [&](double I) {
      return PlaneFlexibility{L * L * L / (3 * E * I) + shear, L * L / (2 * E * I), L / (E * I)};
    };
    const M6 reference = cantilever_flexibility(L / (E * A), L / (G * J), plane(Iz), plane(Iy));
    for (const Placement& p : placements()) {
      const K12 k = fl::frame_beam_stiffness<3>(p(Vec<3>::Zero()), p(L * Vec<3>::UnitX()),
                                                section(sy, sz, p.R * Vec<3>::UnitY()));
      expect_flexibility(local_tip_flexibility(k, p.R.transpose()), reference, 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Piecewise frame beam

TEST(PiecewiseFrameBeam3d, OneSegmentIsTheFrameBeam) {
  // The flexibility form against the closed-form element, Euler–Bernoulli and Timoshenko, in a
  // general direction: to 1e-12 of ‖K‖.
  for (const Placement& p : placements()) {
    const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX()), y = p.R * Vec<3>::UnitY();
    const fl::BeamSectionAxes axes{Iy, J, y};
    const K12 eb = fl::frame_beam_stiffness<3>(a, b, section(0, 0, y));
    const K12 eb_pieces =
        fl::piecewise_frame_beam_stiffness<3>(a, b, A, Iz, kappa, {{L, E, 0, G}}, {}, axes);
    EXPECT_LE((eb_pieces - eb).norm(), 1e-12 * eb.norm());
    const K12 tb = fl::frame_beam_stiffness<3>(a, b, section(phi_y, phi_z, y));
    const K12 tb_pieces =
        fl::piecewise_frame_beam_stiffness<3>(a, b, A, Iz, kappa, {{L, E, G, G}}, {}, axes);
    EXPECT_LE((tb_pieces - tb).norm(), 1e-12 * tb.norm());
  }
}

TEST(PiecewiseFrameBeam3d, TwoMaterialsAndAJointMatchTheSeriesFlexibility) {
  // ℓ₁ of (E₁, G₁) from a, ℓ₂ of (E₂, G₂) to b, Timoshenko; clamped at a and loaded at b:
  //   u/N = Σ ℓ/(EA) (+ 1/k_a),  θx/T = Σ ℓ/(GJ),
  //   v/V = ∫(L−x)²/EI + Σ ℓ/(κGA) (+ 1/k_s),  θ/V = ∫(L−x)/EI,  θ/M = ∫1/EI,
  // per plane (I_z, I_y). Each entry to 1e-12 of its scale √(F_ii F_jj).
  const double E1 = 7e10, G1 = E1 / 2.4, E2 = 2e9, G2 = E2 / 2.6, l1 = 0.4 * L, l2 = L - l1;
  const std::vector<fl::BeamSegment> segments = {{l1, E1, G1, G1}, {l2, E2, G2, G2}};
  const double ka = 3e9, ks = 2e5;  // [N/m]; k_s soft enough to matter beside the bending
  const auto plane = [&](double I, double joint) {
    return PlaneFlexibility{
        (L * L * L - l2 * l2 * l2) / (3 * E1 * I) + l2 * l2 * l2 / (3 * E2 * I) +
            l1 / (kappa * G1 * A) + l2 / (kappa * G2 * A) + joint,
        (L * L - l2 * l2) / (2 * E1 * I) + l2 * l2 / (2 * E2 * I), l1 / (E1 * I) + l2 / (E2 * I)};
  };
  const double axial = l1 / (E1 * A) + l2 / (E2 * A), twist = l1 / (G1 * J) + l2 / (G2 * J);
  const M6 reference = cantilever_flexibility(axial, twist, plane(Iz, 0), plane(Iy, 0));
  const M6 reference_joint =
      cantilever_flexibility(axial + 1 / ka, twist, plane(Iz, 1 / ks), plane(Iy, 1 / ks));
  for (const Placement& p : placements()) {
    const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX());
    const fl::BeamSectionAxes axes{Iy, J, p.R * Vec<3>::UnitY()};
    const K12 k = fl::piecewise_frame_beam_stiffness<3>(a, b, A, Iz, kappa, segments, {}, axes);
    expect_flexibility(local_tip_flexibility(k, p.R.transpose()), reference, 1e-12);
    const K12 kj =
        fl::piecewise_frame_beam_stiffness<3>(a, b, A, Iz, kappa, segments, {{ka, ks}}, axes);
    const M6 fj = local_tip_flexibility(kj, p.R.transpose());
    expect_flexibility(fj, reference_joint, 1e-12);
    EXPECT_GT(fj(2, 2) / reference(2, 2) - 1, 1e-4);  // the joint matters at these stiffnesses
    expect_element_properties(kj, a, b);
  }
}

// ---------------------------------------------------------------------------------------------
// Facet spring

TEST(FacetSpring3d, EnergyIsThatOfTheDistributedSprings) {
  // ½ uᵀ K u against ½ ∫ jᵀ (E/L)(n⊗n + α P) j dA over the facet, j(p) the jump of the two rigid
  // motions at p (exact quadrature of a quadratic), for arbitrary motions of the nodes, an
  // off-axis pentagon and a general direction: to 1e-12 relative (the element is exact).
  std::mt19937 rng(7);
  for (double alpha : {0.0, 0.3, 1.0}) {
    for (const Placement& p : placements()) {
      const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX()), n = (b - a) / L;
      const Polygon facet = pentagon(p);
      const K12 k = fl::facet_spring_stiffness<3>(a, b, facet.facet(E, alpha));
      const Mat3 D0 = E / L * (n * n.transpose() + alpha * (Mat3::Identity() - n * n.transpose()));
      for (int trial = 0; trial < 4; ++trial) {
        const V12 u = random_motion(rng);
        const auto jump = [&](const Vec<3>& x) {
          const Vec<3> ua = u.segment<3>(0), ta = u.segment<3>(3), ub = u.segment<3>(6),
                       tb = u.segment<3>(9);
          return Vec<3>((ub + tb.cross(x - b)) - (ua + ta.cross(x - a)));
        };
        const double springs =
            0.5 * facet.integrate([&](const Vec<3>& x) { return jump(x).dot(D0 * jump(x)); });
        EXPECT_NEAR(0.5 * u.dot(k * u) / springs, 1, 1e-12) << "α = " << alpha;
      }
    }
  }
}

TEST(FacetSpring3d, SquareFacetHasTheClosedFormStiffnesses) {
  // Square facet of side s: S = s⁴/12 P; relative translation (node a fixed): k_n = E s²/L,
  // k_s = α E s²/L; a rotation about the centroid (δ = 0): bending E s⁴/(12L) about every
  // in-plane axis, torsion α E s⁴/(6L) (J = s⁴/6). To 1e-12 relative.
  const double s = 0.15, alpha = 0.6;
  for (const Placement& p : placements()) {
    const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX()), n = p.R * Vec<3>::UnitX();
    const Polygon facet = square(s, p);
    const Mat3 P = Mat3::Identity() - n * n.transpose();
    EXPECT_LE((facet.second_moment() - std::pow(s, 4) / 12 * P).norm(), 1e-14 * std::pow(s, 4));
    const K12 k = fl::facet_spring_stiffness<3>(a, b, facet.facet(E, alpha));
    const Mat3 translation = k.block<3, 3>(6, 6);
    const Vec<3> e1 = p.R * Vec<3>::UnitY(), e2 = p.R * Vec<3>::UnitZ();
    EXPECT_NEAR(n.dot(translation * n) / (E * s * s / L), 1, 1e-12);
    for (const Vec<3>& t : {e1, e2, Vec<3>((e1 - 2 * e2).normalized())})
      EXPECT_NEAR(t.dot(translation * t) / (alpha * E * s * s / L), 1, 1e-12);
    EXPECT_LE(std::abs(n.dot(translation * e1)), 1e-12 * E * s * s / L);

    const Vec<3> c = facet.centroid();
    const auto rotation_energy = [&](const Vec<3>& w) {  // 2 × energy of θ_b = w about c
      V12 u = V12::Zero();
      u.segment<3>(6) = w.cross(b - c);
      u.segment<3>(9) = w;
      return u.dot(k * u);
    };
    for (const Vec<3>& w : {e1, e2, Vec<3>((e1 + 3 * e2).normalized())})
      EXPECT_NEAR(rotation_energy(w) / (E * std::pow(s, 4) / (12 * L)), 1, 1e-12);
    EXPECT_NEAR(rotation_energy(n) / (alpha * E * std::pow(s, 4) / (6 * L)), 1, 1e-12);
  }
}

TEST(FacetSpring3d, UniformStrainGivesTheFacetTraction) {
  // u = (ε + W) x, θ = ω with W x = ω × x: the jump at the centroid is L ε n and the facet
  // carries the normal force E (n·ε n) A and the shear force α E (P ε n) A, at the centroid
  // (moment at b: (c − b) × f), equal and opposite at a: with α = 1, the traction E ε n of the
  // uniform strain of a ν = 0 solid (physics.md §2). To 1e-12 of E |ε| A.
  Mat3 strain;
  strain << 2e-3, -5e-4, 7e-4, -5e-4, -1e-3, 3e-4, 7e-4, 3e-4, 1.5e-3;
  const Vec<3> omega(4e-4, -9e-4, 2e-4);
  for (double alpha : {1.0, 0.4}) {
    for (const Placement& p : placements()) {
      const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX()), n = (b - a) / L;
      const Polygon facet = pentagon(p);
      const double area = facet.area();
      const K12 k = fl::facet_spring_stiffness<3>(a, b, facet.facet(E, alpha));
      V12 u;
      const Mat3 gradient = strain + cross_matrix(omega);
      u << gradient * a, omega, gradient * b, omega;
      const V12 f = k * u;
      const Vec<3> fb = f.segment<3>(6), sn = strain * n;
      const double scale = E * strain.norm() * area;
      EXPECT_LE(std::abs(n.dot(fb) - E * n.dot(sn) * area), 1e-12 * scale);
      const Mat3 P = Mat3::Identity() - n * n.transpose();
      EXPECT_LE((P * fb - alpha * E * area * P * sn).norm(), 1e-12 * scale);
      EXPECT_LE((f.segment<3>(0) + fb).norm(), 1e-12 * scale);
      EXPECT_LE((f.segment<3>(9) - (facet.centroid() - b).cross(fb)).norm(), 1e-12 * scale * L);
    }
  }
}

TEST(FacetSpring3d, RotatedConfigurationIsRotatedStiffness) {
  // Moving nodes and facet by x ↦ R x + t (S ↦ R S Rᵀ) moves the stiffness to Q K Qᵀ, to 1e-12
  // of ‖K‖; symmetric, rigid modes free with the off-axis centroid, rank 6 for α > 0.
  const Placement identity{Mat3::Identity(), Vec<3>::Zero()};
  for (double alpha : {0.3, 1.0}) {
    const K12 k0 = fl::facet_spring_stiffness<3>(Vec<3>::Zero(), L * Vec<3>::UnitX(),
                                                 pentagon(identity).facet(E, alpha));
    for (const Placement& p : placements()) {
      const Vec<3> a = p(Vec<3>::Zero()), b = p(L * Vec<3>::UnitX());
      const K12 k = fl::facet_spring_stiffness<3>(a, b, pentagon(p).facet(E, alpha));
      const K12 Q = blocks(p.R);
      EXPECT_LE((k - Q * k0 * Q.transpose()).norm(), 1e-12 * k0.norm());
      expect_element_properties(k, a, b);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// bond_stiffness<3>

namespace {

// One bond a → b in a general direction, its facet a rectangle s₁ × s₂ (s₁ < s₂, sides along
// e₁ and e₂ ⟂ the bond) centred off the axis; node a in a particle, b in the matrix, the outline
// crossed at a distance s from a.
struct RectangleBond {
  Vec<3> a{0.3, -0.2, 0.5}, b = a + L * Vec<3>(1, 2, -0.7).normalized();
  Vec<3> e1 = (b - a).cross(Vec<3>(0, 0, 1)).normalized(), e2 = (b - a).normalized().cross(e1);
  double s1 = 0.12, s2 = 0.2, s = 0.3 * L;
  Vec<3> center = (a + b) / 2 + 0.02 * e1 - 0.03 * e2;

  double area() const { return s1 * s2; }
  double inertia_z() const { return s2 * s1 * s1 * s1 / 12; }  // ∫(r·e₁)² dA: e₁ is the axis y
  double inertia_y() const { return s1 * s2 * s2 * s2 / 12; }

  LatticeGeometry<3> lattice() const {
    LatticeGeometry<3> g;
    g.node_position = {a, b};
    g.node_phase = {NodePhase::particle, NodePhase::matrix};
    g.node_particle = {0, -1};
    g.bond_nodes = {{0, 1}};
    g.bond_kind = {BondKind::interface};
    g.bond_is_contact = {false};
    g.bond_length = {L};
    g.bond_area = {area()};
    g.bond_facet_center = {center};
    g.bond_facet_second_moment = {inertia_z() * e1 * e1.transpose() +
                                  inertia_y() * e2 * e2.transpose()};
    g.bond_facet_inertia = {inertia_z()};
    g.bond_particle_length = {{s, 0.0}};
    return g;
  }
};

}  // namespace

TEST(BondStiffness3d, EachElementIsTheDirectElementCall) {
  // The interface phase's modulus over the whole bond (phase model); the facet's own section
  // (A, principal moments, J = I_y + I_z, axis e₁) or the square h × h of h = 0.2 L
  // (J = 0.1406 h⁴); G = E/(2(1+ν)), κ = 5/6. To 1e-12 of ‖K‖ (the eigen-decomposition of S).
  const RectangleBond bond;
  const LatticeGeometry<3> g = bond.lattice();
  fl::LemModel model;
  model.interface = {7e8, 0.2, 0};
  model.matrix.youngs_modulus = model.particle.youngs_modulus = 1;  // must not be used
  const double Ei = 7e8, Gi = Ei / 2.4, L2 = L * L;
  const auto expect_equal = [&](const K12& reference, const char* what) {
    EXPECT_LE((fl::bond_stiffness(g, 0, model) - reference).norm(), 1e-12 * reference.norm())
        << what;
  };

  model.element = fl::BondElement::facet_spring;
  model.shear_ratio = 0.5;
  expect_equal(
      fl::facet_spring_stiffness<3>(
          bond.a, bond.b, {bond.center, bond.area(), g.bond_facet_second_moment[0], Ei, 0.5}),
      "facet spring");

  const double Af = bond.area(), Izf = bond.inertia_z(), Iyf = bond.inertia_y();
  model.element = fl::BondElement::euler_bernoulli_beam;
  expect_equal(
      fl::frame_beam_stiffness<3>(bond.a, bond.b, {Ei, Af, Izf, 0, Iyf, Iyf + Izf, Gi, 0, bond.e1}),
      "Euler–Bernoulli, facet section");
  model.element = fl::BondElement::timoshenko_beam;
  expect_equal(
      fl::frame_beam_stiffness<3>(bond.a, bond.b,
                                  {Ei, Af, Izf, 12 * Ei * Izf / (kappa * Gi * Af * L2), Iyf,
                                   Iyf + Izf, Gi, 12 * Ei * Iyf / (kappa * Gi * Af * L2), bond.e1}),
      "Timoshenko, facet section");

  model.beam_height_ratio = 0.2;
  const double h = 0.2 * L, Ah = h * h, Ih = h * h * h * h / 12, Jh = 0.1406 * h * h * h * h;
  const double phi_h = 12 * Ei * Ih / (kappa * Gi * Ah * L2);
  expect_equal(
      fl::frame_beam_stiffness<3>(bond.a, bond.b, {Ei, Ah, Ih, phi_h, Ih, Jh, Gi, phi_h, bond.e2}),
      "Timoshenko, square section");
  model.element = fl::BondElement::euler_bernoulli_beam;
  expect_equal(fl::frame_beam_stiffness<3>(bond.a, bond.b, {Ei, Ah, Ih, 0, Ih, Jh, Gi, 0, bond.e2}),
               "Euler–Bernoulli, square section");
}

TEST(BondStiffness3d, SeriesInterfaceBondsArePiecewise) {
  // Series bonds: s of the particle's (E_p, ν_p) from a, L − s of the matrix's, one outline
  // crossed with the adherence k_i per unit area (k_i A axially, k_i A/(2(1+ν_i)) in shear).
  // Facet springs take the series modulus L/E = s/E_p + (L − s)/E_m + 1/k_i, beams the piecewise
  // beam of the facet's section. To 1e-12 of ‖K‖.
  const RectangleBond bond;
  const LatticeGeometry<3> g = bond.lattice();
  fl::LemModel model;
  model.interface_bonds = fl::InterfaceBonds::series;
  model.particle = {7e10, 0.2, 0};
  model.matrix = {2e9, 0.3, 0};
  model.interface = {5e8, 0.25, 0};
  model.interface_stiffness = 4e12;  // [Pa/m]
  const double Ep = 7e10, Em = 2e9, ki = 4e12, s = bond.s;
  const auto expect_equal = [&](const K12& reference, const char* what) {
    EXPECT_LE((fl::bond_stiffness(g, 0, model) - reference).norm(), 1e-12 * reference.norm())
        << what;
  };

  model.element = fl::BondElement::facet_spring;
  const double Es = L / (s / Ep + (L - s) / Em + 1 / ki);
  expect_equal(
      fl::facet_spring_stiffness<3>(
          bond.a, bond.b,
          {bond.center, bond.area(), g.bond_facet_second_moment[0], Es, model.shear_ratio}),
      "facet spring");

  const double Af = bond.area(), Gp = Ep / 2.4, Gm = Em / 2.6;
  const fl::BeamSectionAxes axes{bond.inertia_y(), bond.inertia_y() + bond.inertia_z(), bond.e1};
  const std::vector<fl::BeamJoint> joint = {{ki * Af, ki * Af / 2.5}};
  model.element = fl::BondElement::euler_bernoulli_beam;
  expect_equal(
      fl::piecewise_frame_beam_stiffness<3>(bond.a, bond.b, Af, bond.inertia_z(), kappa,
                                            {{s, Ep, 0, Gp}, {L - s, Em, 0, Gm}}, joint, axes),
      "Euler–Bernoulli");
  model.element = fl::BondElement::timoshenko_beam;
  expect_equal(
      fl::piecewise_frame_beam_stiffness<3>(bond.a, bond.b, Af, bond.inertia_z(), kappa,
                                            {{s, Ep, Gp, Gp}, {L - s, Em, Gm, Gm}}, joint, axes),
      "Timoshenko");
}

TEST(BondStiffness3d, LatticeWithoutFacetSecondMomentsIsAnInputError) {
  // The facet springs and the beams of the facet's own section need S; the square section
  // (Beam height ratio > 0) does not.
  LatticeGeometry<3> g = RectangleBond().lattice();
  g.bond_facet_second_moment.clear();
  fl::LemModel model;
  for (auto element : {fl::BondElement::facet_spring, fl::BondElement::euler_bernoulli_beam,
                       fl::BondElement::timoshenko_beam}) {
    model.element = element;
    try {
      fl::bond_stiffness(g, 0, model);
      ADD_FAILURE() << "no InputError for element " << int(element);
    } catch (const forcechain::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bond_facet_second_moment holds 0 for 1 bonds"),
                std::string::npos)
          << e.what();
    }
  }
  model.beam_height_ratio = 0.2;
  EXPECT_NO_THROW(fl::bond_stiffness(g, 0, model));
}
