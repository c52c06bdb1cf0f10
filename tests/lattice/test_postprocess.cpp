// Post-processing (lattice/postprocess.h) on solved hand-built lattices: patch test, volume
// average against boundary reactions, cantilever beams, energy, overstressed bonds.
#include <gtest/gtest.h>

#include <cmath>

#include "reference_solver.h"

namespace fl = forcechain::lattice;
namespace ft = forcechain::lattice::testing;
using forcechain::BondKind;
using forcechain::LatticeGeometry;
using forcechain::Mat;
using forcechain::Vec;

namespace {

Eigen::VectorXd no_load(const LatticeGeometry<2>& g) {
  return Eigen::VectorXd::Zero(3 * static_cast<int>(g.nodes()));
}

}  // namespace

TEST(PatchTest, FacetSpringsWithAlphaOneReproduceUniformStrainOnIrregularLattice) {
  // physics.md §2: with α = 1 a uniform strain is an exact equilibrium on any Voronoi lattice,
  // with stress σ = E ε (ν = 0). Affine u = G x, θ = ω on the contour; G has a rotation part.
  // Tolerance 1e-8 relative: the LDLT solve is exact to ~1e-13 here.
  const auto grid = ft::triangular_grid(12, 10, 1.0, 0.15, 7);
  fl::LemModel model;
  model.element = fl::BondElement::facet_spring;
  model.shear_ratio = 1;
  model.matrix.youngs_modulus = 5e9;
  const auto lattice = ft::grid_lattice(grid, 0.2);
  Mat<2> G;
  G << 1e-3, 4e-4, -2e-4, -5e-4;
  std::map<int, double> fixed;
  ft::fix_affine(lattice, grid.sets.at("contour"), G, fixed);
  const auto s = ft::reference_solve(lattice, model, fixed, no_load(lattice));

  const Mat<2> strain = 0.5 * (G + G.transpose());
  const Mat<2> applied = model.matrix.youngs_modulus * strain;
  const double omega = 0.5 * (G(1, 0) - G(0, 1)), size = std::hypot(grid.width, grid.height);
  double max_u = 0, max_theta = 0, max_sigma = 0;
  for (int a : grid.sets.at("interior")) {
    max_u = std::max(max_u,
                     (s.displacement[a] - G * lattice.node_position[a]).norm() / (G.norm() * size));
    max_theta = std::max(max_theta, std::abs(s.rotation[a][0] - omega) / G.norm());
    max_sigma = std::max(max_sigma, (s.node_stress[a] - applied).norm() / applied.norm());
  }
  EXPECT_LE(max_u, 1e-8);
  EXPECT_LE(max_theta, 1e-8);
  EXPECT_LE(max_sigma, 1e-8);
  EXPECT_GT(grid.sets.at("interior").size(), 80u);
}

TEST(MeanStress, VolumeAverageEqualsBoundaryReactionsOverArea) {
  // Σ_a V^a σ^a = Σ_a x_a ⊗ R^a / t exactly (bond forces cancel in pairs), so with rollers on
  // the four sides of the box: σ̄_xx = R_right,x/(H t), σ̄_yy = R_top,y/(W t). Irregular lattice,
  // α = 0.5 (non-affine solution). Also ½ uᵀKu = ½ Σ (prescribed u)·R. Tolerance 1e-10.
  const auto grid = ft::triangular_grid(12, 10, 1.0, 0.15, 3);
  for (auto element : {fl::BondElement::facet_spring, fl::BondElement::euler_bernoulli_beam}) {
    fl::LemModel model;
    model.element = element;
    model.shear_ratio = 0.5;
    model.matrix.youngs_modulus = 5e9;
    const auto lattice = ft::grid_lattice(grid, 0.2);
    const double dx = 2e-3, dy = -1e-3, W = grid.width, H = grid.height, t = lattice.thickness;
    std::map<int, double> fixed;
    for (int a : grid.sets.at("left")) fixed[ft::dof<2>(a, 0)] = 0;
    for (int a : grid.sets.at("bottom")) fixed[ft::dof<2>(a, 1)] = 0;
    for (int a : grid.sets.at("right")) fixed[ft::dof<2>(a, 0)] = dx;
    for (int a : grid.sets.at("top")) fixed[ft::dof<2>(a, 1)] = dy;
    const auto s = ft::reference_solve(lattice, model, fixed, no_load(lattice));

    double volume = 0;
    for (double V : lattice.node_volume) volume += V;
    EXPECT_NEAR(volume / (W * H), 1, 1e-12);
    const Vec<2> right = s.reaction_force.at("right"), left = s.reaction_force.at("left");
    const Vec<2> top = s.reaction_force.at("top"), bottom = s.reaction_force.at("bottom");
    EXPECT_NEAR(s.mean_stress(0, 0) / (right.x() / (H * t)), 1, 1e-10);
    EXPECT_NEAR(s.mean_stress(1, 1) / (top.y() / (W * t)), 1, 1e-10);
    EXPECT_NEAR(left.x() / -right.x(), 1, 1e-10);
    EXPECT_NEAR(bottom.y() / -top.y(), 1, 1e-10);
    EXPECT_GT(s.mean_stress(0, 0), 0);  // stretched along x: tension positive
    EXPECT_NEAR(s.elastic_energy / (0.5 * (dx * right.x() + dy * top.y())), 1, 1e-10);
  }
}

namespace {

// A straight chain of `n` bonds of total length `length` at angle `angle`, node 0 in set "root",
// the last node in "tip". Beams take h from the facet width: bond_area = h·t.
LatticeGeometry<2> chain(int n, double length, double angle, double h, double t) {
  LatticeGeometry<2> g;
  g.thickness = t;
  const Vec<2> e(std::cos(angle), std::sin(angle));
  for (int i = 0; i <= n; ++i) {
    g.node_position.push_back(e * (length * i / n));
    g.node_phase.push_back(forcechain::NodePhase::matrix);
    g.node_particle.push_back(-1);
    g.node_volume.push_back(0);
  }
  for (int i = 0; i < n; ++i) {
    g.bond_nodes.push_back({i, i + 1});
    g.bond_kind.push_back(BondKind::matrix);
    g.bond_is_contact.push_back(false);
    g.bond_length.push_back(length / n);
    g.bond_area.push_back(h * t);
    g.bond_facet_center.push_back(e * (length * (i + 0.5) / n));
    g.bond_facet_inertia.push_back(t * h * h * h / 12);
  }
  g.boundary_nodes["root"] = {0};
  g.boundary_nodes["tip"] = {n};
  return g;
}

}  // namespace

TEST(Cantilever, BeamChainTipDeflectionMatchesBeamTheory) {
  // Point load P at the tip of a clamped chain of 5 beams (length L, at 30°):
  //   Euler–Bernoulli v = P L³/(3EI), θ = P L²/(2EI): cubic shape functions are exact for
  //   end loads; Timoshenko adds P L/(κ G A) to v, θ unchanged. Tolerance 1e-10 relative.
  const double L = 2, h = 0.15, t = 0.1, E = 2e9, nu = 0.3, P = 100, angle = M_PI / 6;
  const double I = t * h * h * h / 12, A = h * t, G = E / (2 * (1 + nu)), kappa = 5.0 / 6.0;
  const auto lattice = chain(5, L, angle, h, t);
  const Vec<2> e(std::cos(angle), std::sin(angle)), perp(-e.y(), e.x());
  Eigen::VectorXd load = no_load(lattice);
  load.segment<2>(ft::dof<2>(5, 0)) = P * perp;
  const std::map<int, double> fixed{{0, 0.0}, {1, 0.0}, {2, 0.0}};
  for (auto element : {fl::BondElement::euler_bernoulli_beam, fl::BondElement::timoshenko_beam}) {
    fl::LemModel model;
    model.element = element;
    model.matrix.youngs_modulus = E;
    model.matrix.poisson_ratio = nu;
    const auto s = ft::reference_solve(lattice, model, fixed, load);
    double v = P * L * L * L / (3 * E * I);
    if (element == fl::BondElement::timoshenko_beam) v += P * L / (kappa * G * A);
    EXPECT_NEAR(s.displacement[5].dot(perp) / v, 1, 1e-10);
    EXPECT_NEAR(s.displacement[5].dot(e) / v, 0, 1e-10);
    EXPECT_NEAR(s.rotation[5][0] / (P * L * L / (2 * E * I)), 1, 1e-10);
    // The clamp holds the load: reaction −P; the force of bond 0 on the root is −P too.
    EXPECT_LE((s.reaction_force.at("root") + P * perp).norm(), 1e-10 * P);
    EXPECT_LE((s.reaction_force.at("tip") - P * perp).norm(), 1e-10 * P);  // the applied load
    EXPECT_LE((s.bond_force[0] - P * perp).norm(), 1e-10 * P);             // bond 0 on node 0: +P
    EXPECT_NEAR(s.bond_moment[0][0] / (P * L), 1, 1e-10);                  // root moment P·L
    EXPECT_NEAR(s.elastic_energy / (0.5 * P * s.displacement[5].dot(perp)), 1, 1e-10);
  }
}

TEST(Overstress, BondsAboveTheirPhaseStrengthAreListed) {
  // Axial tip force 100 N on a 3-bond chain: every normal force is −100 N (tension negative).
  auto lattice = chain(3, 1.5, 0.4, 0.1, 0.1);
  lattice.bond_kind = {BondKind::particle, BondKind::matrix, BondKind::interface};
  fl::LemModel model;
  model.beam_height_ratio = 0.1;
  model.particle.strength = 50;  // exceeded
  model.matrix.strength = 200;   // not exceeded
  model.interface.strength = 0;  // no check
  const Vec<2> e(std::cos(0.4), std::sin(0.4));
  Eigen::VectorXd load = no_load(lattice);
  load.segment<2>(ft::dof<2>(3, 0)) = 100 * e;
  const auto s = ft::reference_solve(lattice, model, {{0, 0.0}, {1, 0.0}, {2, 0.0}}, load);
  for (std::size_t b = 0; b < 3; ++b) EXPECT_NEAR(fl::bond_normal_force(lattice, s, b), -100, 1e-9);
  EXPECT_EQ(fl::overstressed_bonds(lattice, model, s), std::vector<std::size_t>{0});
}
