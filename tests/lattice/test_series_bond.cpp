// Bonds in series across particle outlines (lattice/series_bond.h, the piecewise frame beam of
// frame_beam.h, bond_stiffness with LemModel::InterfaceBonds::series): the pieces of a bond,
// the bar of two materials, the piecewise beam against the assembly of its pieces, and a
// bilayer whose exact continuum solution the series lattice reproduces.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "core/errors.h"
#include "lattice/frame_beam.h"
#include "lattice/series_bond.h"
#include "reference_solver.h"

namespace fl = forcechain::lattice;
namespace ft = forcechain::lattice::testing;
using forcechain::BondKind;
using forcechain::LatticeGeometry;
using forcechain::NodePhase;
using forcechain::Vec;
using K6 = Eigen::Matrix<double, 6, 6>;

namespace {

constexpr double Ep = 7e10, Em = 2e9, Ei = 5e8, L = 0.3;

fl::LemModel two_phase_model(fl::BondElement element) {
  fl::LemModel model;
  model.element = element;
  model.interface_bonds = fl::InterfaceBonds::series;
  model.particle = {Ep, 0.2, 0};
  model.matrix = {Em, 0.3, 0};
  model.interface = {Ei, 0.25, 0};
  model.shear_ratio = 1;
  return model;
}

double total_length(const std::vector<fl::BondPiece>& pieces) {
  double sum = 0;
  for (const auto& p : pieces) sum += p.length;
  return sum;
}

// One bond a = (0, 0) → b = (L, 0) from a particle node to a matrix node, the outline crossed
// at x = s; its facet (length ℓ) at the midpoint.
LatticeGeometry<2> one_interface_bond(double s, double facet = 0.05, double thickness = 0.1) {
  LatticeGeometry<2> g;
  g.thickness = thickness;
  g.node_position = {Vec<2>(0, 0), Vec<2>(L, 0)};
  g.node_phase = {NodePhase::particle, NodePhase::matrix};
  g.node_particle = {0, -1};
  g.bond_nodes = {{0, 1}};
  g.bond_kind = {BondKind::interface};
  g.bond_is_contact = {false};
  g.bond_length = {L};
  g.bond_area = {facet * thickness};
  g.bond_facet_center = {Vec<2>(L / 2, 0)};
  g.bond_facet_inertia = {thickness * facet * facet * facet / 12};
  g.bond_particle_length = {{s, 0.0}};
  return g;
}

// Static condensation of the middle node of two 6×6 elements (a–m, m–b) onto a and b.
K6 condense_middle(const K6& first, const K6& second) {
  Eigen::Matrix<double, 9, 9> k = Eigen::Matrix<double, 9, 9>::Zero();
  k.topLeftCorner<6, 6>() += first;       // DOFs a (0–2), m (3–5)
  k.bottomRightCorner<6, 6>() += second;  // DOFs m (3–5), b (6–8)
  const int outer[6] = {0, 1, 2, 6, 7, 8};
  Eigen::Matrix<double, 6, 6> koo;
  Eigen::Matrix<double, 6, 3> kom;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) koo(i, j) = k(outer[i], outer[j]);
    for (int j = 0; j < 3; ++j) kom(i, j) = k(outer[i], 3 + j);
  }
  const Eigen::Matrix3d kmm = k.block<3, 3>(3, 3);
  return koo - kom * kmm.ldlt().solve(kom.transpose());
}

// The lattice of `grid` with the nodes below y₀ in one "particle" (a half-plane): its bonds
// across y₀ are interface bonds cut at the exact crossing; `crossing` counts them.
LatticeGeometry<2> bilayer_lattice(const ft::TriangularGrid& grid, double y0, int& crossing) {
  auto lattice = ft::grid_lattice(grid, 0.1);
  for (std::size_t n = 0; n < lattice.nodes(); ++n)
    if (lattice.node_position[n].y() < y0) {
      lattice.node_phase[n] = NodePhase::particle;
      lattice.node_particle[n] = 0;
    }
  crossing = 0;
  lattice.bond_particle_length.assign(lattice.bonds(), {0.0, 0.0});
  for (std::size_t k = 0; k < lattice.bonds(); ++k) {
    const auto [a, b] = lattice.bond_nodes[k];
    const Vec<2> xa = lattice.node_position[a], xb = lattice.node_position[b];
    const bool pa = xa.y() < y0, pb = xb.y() < y0;
    lattice.bond_kind[k] = pa && pb ? BondKind::particle : pa || pb ? BondKind::interface
                                                                     : BondKind::matrix;
    if (pa != pb) {
      ++crossing;
      // The part of the bond below y₀, from the particle node to the crossing.
      const double below =
          std::abs((y0 - (pa ? xa : xb).y()) / (xb.y() - xa.y())) * (xb - xa).norm();
      lattice.bond_particle_length[k] = {pa ? below : 0.0, pb ? below : 0.0};
    } else if (pa) {
      lattice.bond_particle_length[k] = {(xb - xa).norm(), (xb - xa).norm()};
    }
  }
  return lattice;
}

}  // namespace

TEST(BondPieces, InterfaceContactAndLensAreCutAtTheOutlines) {
  const auto model = two_phase_model(fl::BondElement::facet_spring);
  int crossings = -1;
  // Particle node a, matrix node b, outline at 0.3 L: particle then matrix, one crossing.
  auto p = fl::bond_pieces(L, {true, false}, {0.3 * L, 0}, model, crossings);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].length, 0.3 * L);
  EXPECT_EQ(p[0].youngs_modulus, Ep);
  EXPECT_EQ(p[1].youngs_modulus, Em);
  EXPECT_NEAR(total_length(p), L, 1e-15 * L);
  EXPECT_EQ(crossings, 1);
  // Matrix node a, particle node b: the particle piece comes last.
  p = fl::bond_pieces(L, {false, true}, {0.0, 0.6 * L}, model, crossings);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].youngs_modulus, Em);
  EXPECT_NEAR(p[1].length, 0.6 * L, 1e-15 * L);
  // Two particles with a gap: particle, matrix, particle; two outlines crossed.
  p = fl::bond_pieces(L, {true, true}, {0.4 * L, 0.5 * L}, model, crossings);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[1].length, 0.1 * L, 1e-15 * L);
  EXPECT_EQ(p[1].youngs_modulus, Em);
  EXPECT_EQ(crossings, 2);
  // Overlapping outlines: the lens (covered by both lengths) takes the interface's modulus.
  p = fl::bond_pieces(L, {true, true}, {0.6 * L, 0.5 * L}, model, crossings);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].length, 0.5 * L, 1e-15 * L);
  EXPECT_NEAR(p[1].length, 0.1 * L, 1e-15 * L);
  EXPECT_EQ(p[1].youngs_modulus, Ei);
  EXPECT_NEAR(p[2].length, 0.4 * L, 1e-15 * L);
  EXPECT_NEAR(total_length(p), L, 1e-15 * L);
  // Node b inside a's outline too (a deep lens): only b's outline is crossed.
  p = fl::bond_pieces(L, {true, true}, {L, 0.3 * L}, model, crossings);
  EXPECT_EQ(crossings, 1);
  EXPECT_NEAR(total_length(p), L, 1e-15 * L);
}

TEST(SeriesBond, BarOfTwoMaterialsIsExact) {
  // A bar of length L, ℓ₁ of E₁ and ℓ₂ of E₂ in series: k = A/(ℓ₁/E₁ + ℓ₂/E₂); an adherence layer
  // of stiffness k_i per unit area adds 1/(k_i A) per outline. Every element gives it axially.
  const double s = 0.35 * L, facet = 0.05, t = 0.1, A = facet * t;
  const double exact = A / (s / Ep + (L - s) / Em);
  auto g = one_interface_bond(s, facet, t);
  for (auto element : {fl::BondElement::facet_spring, fl::BondElement::euler_bernoulli_beam,
                       fl::BondElement::timoshenko_beam}) {
    auto model = two_phase_model(element);
    const K6 k = fl::bond_stiffness(g, 0, model);
    EXPECT_NEAR(k(3, 3) / exact, 1, 1e-13) << int(element);
    EXPECT_NEAR(k(0, 3) / exact, -1, 1e-13) << int(element);
    model.interface_stiffness = 4e12;  // [Pa/m]
    const double with_adherence = A / (s / Ep + (L - s) / Em + 1 / model.interface_stiffness);
    EXPECT_NEAR(fl::bond_stiffness(g, 0, model)(3, 3) / with_adherence, 1, 1e-13) << int(element);
    // The phase model: the interface's modulus over the whole bond, E_i A / L.
    model.interface_bonds = fl::InterfaceBonds::phase;
    EXPECT_NEAR(fl::bond_stiffness(g, 0, model)(3, 3) / (Ei * A / L), 1, 1e-13) << int(element);
  }
  // The series modulus of the facet springs: L/E = Σ ℓ/E.
  EXPECT_NEAR(fl::series_youngs_modulus({{s, Ep, 0.2}, {L - s, Em, 0.3}}, 1, 0) /
                  (L / (s / Ep + (L - s) / Em)),
              1, 1e-14);
  EXPECT_THROW(fl::series_youngs_modulus({}, 0, 0), std::invalid_argument);
}

TEST(SeriesBond, LatticeWithoutOutlineLengthsIsAnInputError) {
  auto g = one_interface_bond(0.3 * L);
  g.bond_particle_length.clear();
  EXPECT_THROW(fl::bond_stiffness(g, 0, two_phase_model(fl::BondElement::facet_spring)),
               forcechain::InputError);
}

TEST(PiecewiseFrameBeam, OneSegmentIsTheFrameBeam) {
  // The flexibility form against the closed-form element (Przemieniecki), Euler–Bernoulli and
  // Timoshenko, on a rotated bond: to 1e-12 of the matrix norm.
  const double A = 0.02, I = 3e-5, G = Em / 2.6, kappa = 5.0 / 6.0;
  const Vec<2> a(0.2, -0.4), b = a + L * Vec<2>(std::cos(0.7), std::sin(0.7));
  const K6 eb = fl::frame_beam_stiffness<2>(a, b, {Em, A, I, 0});
  const K6 eb_pieces = fl::piecewise_frame_beam_stiffness<2>(a, b, A, I, kappa, {{L, Em, 0}}, {});
  EXPECT_LE((eb_pieces - eb).norm(), 1e-12 * eb.norm());
  const double phi = fl::timoshenko_shear_parameter({Em, A, I, 0}, L, G, kappa);
  const K6 tb = fl::frame_beam_stiffness<2>(a, b, {Em, A, I, phi});
  const K6 tb_pieces = fl::piecewise_frame_beam_stiffness<2>(a, b, A, I, kappa, {{L, Em, G}}, {});
  EXPECT_LE((tb_pieces - tb).norm(), 1e-12 * tb.norm());
}

TEST(PiecewiseFrameBeam, TwoSegmentsAndAJointEqualTheCondensedAssembly) {
  // The beam a–m–b of two uniform elements (E_p over ℓ₁, E_m over ℓ₂, Timoshenko), with and
  // without a zero-length spring at m (axial k_a, transverse k_s, rotation continuous), its
  // middle node condensed: an independent reference, to 1e-10 of the matrix norm.
  const double A = 0.02, I = 3e-5, kappa = 5.0 / 6.0, l1 = 0.4 * L, l2 = L - l1;
  const double Gp = Ep / 2.4, Gm = Em / 2.6;
  const Vec<2> a(0, 0), m(l1, 0), b(L, 0);
  const auto element = [&](const Vec<2>& x, const Vec<2>& y, double E, double G) {
    const double l = (y - x).norm();
    return K6(fl::frame_beam_stiffness<2>(
        x, y, {E, A, I, fl::timoshenko_shear_parameter({E, A, I, 0}, l, G, kappa)}));
  };
  const K6 reference = condense_middle(element(a, m, Ep, Gp), element(m, b, Em, Gm));
  const std::vector<fl::BeamSegment> segments = {{l1, Ep, Gp}, {l2, Em, Gm}};
  const K6 k = fl::piecewise_frame_beam_stiffness<2>(a, b, A, I, kappa, segments, {});
  EXPECT_LE((k - reference).norm(), 1e-10 * reference.norm());

  // The joint: node m split into m and m' joined by the spring diag(k_a, k_s, ∞) (the rotation
  // tied by a penalty 1e6 times the bending stiffness, condensed away with m).
  const double ka = 3e9, ks = 1e9, tie = 1e6 * Ep * I / L;
  K6 spring = K6::Zero();
  const double diag[3] = {ka, ks, tie};
  for (int i = 0; i < 3; ++i) {
    spring(i, i) = spring(i + 3, i + 3) = diag[i];
    spring(i, i + 3) = spring(i + 3, i) = -diag[i];
  }
  const K6 first_with_joint = condense_middle(element(a, m, Ep, Gp), spring);
  const K6 reference_joint = condense_middle(first_with_joint, element(m, b, Em, Gm));
  const K6 kj = fl::piecewise_frame_beam_stiffness<2>(a, b, A, I, kappa, segments, {{ka, ks}});
  EXPECT_LE((kj - reference_joint).norm(), 1e-6 * reference_joint.norm());  // the penalty's 1e-6
  EXPECT_GT((kj - k).norm(), 1e-3 * k.norm());  // the joint matters at these stiffnesses
}

TEST(PiecewiseFrameBeam, RigidBodyMotionsCarryNoForce) {
  const double A = 0.02, I = 3e-5;
  const Vec<2> a(0.3, 0.1), b(0.5, 0.35);
  const K6 k = fl::piecewise_frame_beam_stiffness<2>(
      a, b, A, I, 5.0 / 6.0, {{0.1, Ep, Ep / 2.4}, {(b - a).norm() - 0.1, Em, Em / 2.6}},
      {{2e9, 1e9}});
  EXPECT_LE((k - k.transpose()).norm(), 1e-13 * k.norm());
  const Vec<2> x[2] = {a, b};
  Eigen::Matrix<double, 6, 3> modes = Eigen::Matrix<double, 6, 3>::Zero();
  for (int n = 0; n < 2; ++n) {
    modes(3 * n, 0) = modes(3 * n + 1, 1) = modes(3 * n + 2, 2) = 1;
    modes(3 * n, 2) = -x[n].y();
    modes(3 * n + 1, 2) = x[n].x();
  }
  for (int c = 0; c < 3; ++c)
    EXPECT_LE((k * modes.col(c)).norm(), 1e-12 * k.norm() * modes.col(c).norm()) << c;
}

TEST(SeriesBond, BilayerUnderNormalStressIsExactOnAnIrregularLattice) {
  // Two half-planes y < y₀ (E_p, the "particle") and y > y₀ (E_m), facet springs with α = 1
  // (each phase elastically uniform, ν = 0), under σ_yy = σ: the continuum's solution is
  // u = (0, ∫σ/E(y) dy), uniform σ_yy = σ in both layers. With series bonds it is an exact
  // equilibrium of the lattice (a bond across y₀ stretches by σ·n_y·Σℓ/E and carries σ·n_y·A,
  // the facet's traction), so the interior nodes get it to the solver's round-off (1e-9); the
  // phase model (E_m over the whole crossing bond) misses it by far more.
  const auto grid = ft::triangular_grid(14, 12, 1.0, 0.15, 3);
  const double y0 = 0.5 * grid.height + 0.137, sigma = -2e6;
  int crossing = 0;
  const auto lattice = bilayer_lattice(grid, y0, crossing);
  ASSERT_GT(crossing, 20);
  const auto exact_u = [&](const Vec<2>& x) {
    const double y = x.y();
    return Vec<2>(0, y < y0 ? sigma / Ep * y : sigma / Ep * y0 + sigma / Em * (y - y0));
  };
  std::map<int, double> fixed;
  for (int a : grid.sets.at("contour")) {
    const Vec<2> u = exact_u(lattice.node_position[a]);
    fixed[ft::dof<2>(a, 0)] = u.x();
    fixed[ft::dof<2>(a, 1)] = u.y();
    fixed[ft::dof<2>(a, 2)] = 0;
  }
  const Eigen::VectorXd no_load = Eigen::VectorXd::Zero(3 * static_cast<int>(lattice.nodes()));
  const auto error = [&](fl::InterfaceBonds option) {
    auto model = two_phase_model(fl::BondElement::facet_spring);
    model.interface = model.matrix;  // no lens here
    model.interface_bonds = option;
    const auto s = ft::reference_solve(lattice, model, fixed, no_load);
    double u_error = 0, stress_error = 0;
    const double u_scale = std::abs(sigma / Em) * grid.height;
    for (int a : grid.sets.at("interior")) {
      u_error = std::max(u_error,
                         (s.displacement[a] - exact_u(lattice.node_position[a])).norm() / u_scale);
      Eigen::Matrix2d exact_stress;
      exact_stress << 0, 0, 0, sigma;
      stress_error =
          std::max(stress_error, (s.node_stress[a] - exact_stress).norm() / std::abs(sigma));
    }
    return std::pair{u_error, stress_error};
  };
  const auto [u_series, stress_series] = error(fl::InterfaceBonds::series);
  EXPECT_LE(u_series, 1e-9);
  EXPECT_LE(stress_series, 1e-9);
  const auto [u_phase, stress_phase] = error(fl::InterfaceBonds::phase);
  EXPECT_GT(stress_phase, 1e-2);
  EXPECT_GT(u_phase, 1e-3);
}

TEST(SeriesBond, PatchTestStaysExactInOnePhase) {
  // The bilayer's lattice with one modulus for every phase: series bonds are then the bonds of
  // one phase, and a uniform strain (with a rotation) is the facet springs' exact solution at
  // α = 1 (physics.md §2), σ = E ε with ν = 0, to round-off.
  const auto grid = ft::triangular_grid(14, 12, 1.0, 0.15, 5);
  int crossing = 0;
  const auto lattice = bilayer_lattice(grid, 0.5 * grid.height + 0.137, crossing);
  ASSERT_GT(crossing, 20);
  auto model = two_phase_model(fl::BondElement::facet_spring);
  model.particle = model.interface = model.matrix;
  forcechain::Mat<2> G;
  G << 1e-3, 4e-4, -2e-4, -5e-4;
  std::map<int, double> fixed;
  ft::fix_affine(lattice, grid.sets.at("contour"), G, fixed);
  const auto s = ft::reference_solve(lattice, model, fixed,
                                     Eigen::VectorXd::Zero(3 * static_cast<int>(lattice.nodes())));
  const forcechain::Mat<2> applied = Em * 0.5 * (G + G.transpose());
  double error = 0;
  for (int a : grid.sets.at("interior"))
    error = std::max(error, (s.node_stress[a] - applied).norm() / applied.norm());
  EXPECT_LE(error, 1e-9);
}
