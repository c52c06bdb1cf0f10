// The 3D lattice element method end to end on the lattices of mesh/lattice_builder.h, solved by
// Belos CG + MueLu on 6 × 6 node blocks: the patch test on an irregular lattice (facet springs,
// α = 1: a uniform strain is exact, physics.md §2), the FCC lattice's moduli against the
// closed forms of physics.md §2 (facet springs and square beams), and the Love–Weber identity
// Σ V^a σ^a = the boundary reactions' moment.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/random.h"
#include "core/timings.h"
#include "fcc_moduli.h"
#include "lattice/lem_solver.h"
#include "mesh/lattice_builder.h"

namespace forcechain::lattice {
namespace {

const char* const faces[] = {"left", "right", "front", "back", "bottom", "top"};

LatticeGeometry<3> box_lattice(mesh::LatticeType type, const Vec<3>& max, double spacing,
                               std::uint64_t seed) {
  Box<3> box;
  box.max = max;
  mesh::LatticeParameters p;
  p.type = type;
  p.spacing = spacing;
  RandomStream random(seed, "lattice");
  return mesh::build_lattice<3>(box, p, random, Reporter(true));
}

SolverParameters tight() {
  SolverParameters s;
  s.tolerance = 1e-12;  // the true residual: the figures below are checked to 1e-8
  s.max_iterations = 500;
  return s;
}

// u = G x on every face's nodes, and θ = ω (the rotation of G) too when `rotations`.
std::vector<BoundaryCondition> affine_contour(const Mat<3>& G, bool rotations) {
  const Vec<3> omega(0.5 * (G(2, 1) - G(1, 2)), 0.5 * (G(0, 2) - G(2, 0)),
                     0.5 * (G(1, 0) - G(0, 1)));
  std::vector<BoundaryCondition> bcs;
  for (const char* face : faces) {
    for (int c = 0; c < 3; ++c)
      bcs.emplace_back(face, c, LoadKind::displacement, 0.0,
                       std::vector<double>{G(c, 0), G(c, 1), G(c, 2)});
    if (rotations)
      for (int c = 0; c < 3; ++c) bcs.emplace_back(face, 3 + c, LoadKind::displacement, omega[c]);
  }
  return bcs;
}

LatticeSolution<3> solve(const LatticeGeometry<3>& lattice, const LemModel& model,
                         const std::vector<BoundaryCondition>& bcs) {
  Timings timings;
  return solve_lem(lattice, model, bcs, tight(), MPI_COMM_WORLD, timings, Reporter(true));
}

std::vector<bool> on_contour(const LatticeGeometry<3>& lattice) {
  std::vector<bool> contour(lattice.nodes(), false);
  for (const char* face : faces)
    for (int n : lattice.boundary_nodes.at(face)) contour[std::size_t(n)] = true;
  return contour;
}

LemModel facet_springs(double alpha) {
  LemModel model;
  model.element = BondElement::facet_spring;
  model.shear_ratio = alpha;
  model.matrix.youngs_modulus = 2e9;
  return model;
}

TEST(Lem3D, PatchTestFacetSpringsWithAlphaOneAreExactOnAnIrregularLattice) {
  // physics.md §2: with α = 1 a uniform strain is an exact equilibrium of any Voronoi lattice,
  // σ = E ε (ν = 0). u = G x and θ = ω on the six faces; G has a rotation part. Every interior
  // node must follow it: 1e-8 of |G|, the solve being converged to 1e-12.
  const auto lattice = box_lattice(mesh::LatticeType::random, Vec<3>(1, 0.8, 0.6), 0.09, 5);
  Mat<3> G;
  G << 1e-3, 4e-4, -2e-4, -5e-4, 2e-4, 3e-4, 1e-4, -6e-4, -8e-4;
  const auto model = facet_springs(1);
  const auto s = solve(lattice, model, affine_contour(G, true));
  const Mat<3> strain = 0.5 * (G + G.transpose());
  const Mat<3> applied = model.matrix.youngs_modulus * strain;
  const Vec<3> omega(0.5 * (G(2, 1) - G(1, 2)), 0.5 * (G(0, 2) - G(2, 0)),
                     0.5 * (G(1, 0) - G(0, 1)));
  const auto contour = on_contour(lattice);
  const double size = lattice.box.extent().norm();
  double max_u = 0, max_theta = 0, max_sigma = 0;
  std::size_t interior = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a) {
    if (contour[a]) continue;
    ++interior;
    max_u = std::max(max_u,
                     (s.displacement[a] - G * lattice.node_position[a]).norm() / (G.norm() * size));
    max_theta = std::max(max_theta, (s.rotation[a] - omega).norm() / G.norm());
    max_sigma = std::max(max_sigma, (s.node_stress[a] - applied).norm() / applied.norm());
  }
  EXPECT_LE(max_u, 1e-8);
  EXPECT_LE(max_theta, 1e-8);
  EXPECT_LE(max_sigma, 1e-8);
  EXPECT_GT(interior, 200u);
}

// The mean stress of the interior nodes of a FCC lattice under u = ε x, θ = 0 on its faces.
Mat<3> interior_mean_stress(const LatticeGeometry<3>& lattice, const LemModel& model,
                            const Mat<3>& strain) {
  const auto s = solve(lattice, model, affine_contour(strain, true));
  const auto contour = on_contour(lattice);
  Mat<3> sum = Mat<3>::Zero();
  double volume = 0;
  for (std::size_t a = 0; a < lattice.nodes(); ++a)
    if (!contour[a]) {
      sum += lattice.node_volume[a] * s.node_stress[a];
      volume += lattice.node_volume[a];
    }
  return sum / volume;
}

// E and ν of the isotropic projection of a cubic stiffness (C11, C12, C44): K = (C11 + 2 C12)/3,
// μ = (C11 − C12 + 3 C44)/5.
std::pair<double, double> isotropic_moduli(double c11, double c12, double c44) {
  const double K = (c11 + 2 * c12) / 3, mu = (c11 - c12 + 3 * c44) / 5;
  return {9 * K * mu / (3 * K + mu), (3 * K - 2 * mu) / (2 * (3 * K + mu))};
}

TEST(Lem3D, FccLatticeModuliAreTheClosedForms) {
  // FCC is centrosymmetric and its bond directions' second moment isotropic, so u = ε x, θ = 0
  // is an exact equilibrium of its interior nodes, whose stress is then the lattice's stiffness
  // times ε (C11, C12 from ε_zz; C44 from ε_xy). The stiffness is cubic; its isotropic
  // projection is the isotropic average of physics.md §2: E = E0 (2 + 3α)/(4 + α),
  // ν = (1 − α)/(4 + α), with E0 = E for facet springs, and for a square beam h × h
  // α = h̄² and E0 = 2√2 E h̄² (fcc_moduli.h). To 1e-8, the solve being converged to 1e-12.
  const double L = 0.1 * std::sqrt(2.0);  // layers 0.1 apart: a unit box of whole layers
  const auto lattice = box_lattice(mesh::LatticeType::fcc, Vec<3>(1, 1, 1), L, 1);
  const double e = 1e-4;
  Mat<3> axial = Mat<3>::Zero(), shear = Mat<3>::Zero();
  axial(2, 2) = e;
  shear(0, 1) = shear(1, 0) = e;
  for (const std::string element : {"facet spring", "beam"}) {
    SCOPED_TRACE(element);
    LemModel model = facet_springs(0.5);
    auto exact = test::fcc_facet_spring_moduli(model.matrix.youngs_modulus, 0.5);
    if (element == "beam") {
      model.element = BondElement::euler_bernoulli_beam;
      model.beam_height_ratio = 0.3;
      exact = test::fcc_square_beam_moduli(model.matrix.youngs_modulus, 0.3);
    }
    const Mat<3> a = interior_mean_stress(lattice, model, axial);
    const Mat<3> s = interior_mean_stress(lattice, model, shear);
    const auto [E, nu] = isotropic_moduli(a(2, 2) / e, a(0, 0) / e, s(0, 1) / (2 * e));
    EXPECT_NEAR(E / exact.youngs_modulus, 1, 1e-8);
    EXPECT_NEAR(nu, exact.poisson_ratio, 1e-8);
    EXPECT_NEAR(a(0, 0), a(1, 1), 1e-8 * std::abs(a(0, 0)));  // cubic: C12 on both axes
  }
}

TEST(Lem3D, NodeStressesAverageToTheBoundaryReactions) {
  // Love–Weber: Σ_a V^a σ^a = Σ_a x_a ⊗ R_a for an equilibrated lattice, so under vertical
  // compression (lateral faces free) the mean σ_zz is the top reaction over the top's area.
  // α = 0.5 and beams: non-affine solutions. 1e-8, the solve being converged to 1e-12.
  const auto lattice = box_lattice(mesh::LatticeType::random, Vec<3>(0.8, 0.6, 1), 0.09, 2);
  for (auto element : {BondElement::facet_spring, BondElement::timoshenko_beam}) {
    LemModel model = facet_springs(0.5);
    model.element = element;
    std::vector<BoundaryCondition> bcs = {{"bottom", 2, LoadKind::displacement, 0.0},
                                          {"top", 2, LoadKind::displacement, -1e-4}};
    for (int c : {0, 1, 3, 4, 5}) bcs.push_back({"corner", c, LoadKind::displacement, 0.0});
    bcs.push_back({"corner-right", 1, LoadKind::displacement, 0.0});
    const auto s = solve(lattice, model, bcs);
    const double area = lattice.box.extent()[0] * lattice.box.extent()[1];
    const double boundary = s.reaction_force.at("top")[2] / area;
    EXPECT_NEAR(s.mean_stress(2, 2) / boundary, 1, 1e-8);
    EXPECT_LT(boundary, 0);  // compression
    // And ½ uᵀ K u = ½ Σ (prescribed u)·R: the top's work.
    EXPECT_NEAR(s.elastic_energy / (0.5 * -1e-4 * s.reaction_force.at("top")[2]), 1, 1e-8);
  }
}

}  // namespace
}  // namespace forcechain::lattice
