// The continuum on a given simplex mesh with per-cell materials (the composite of particles
// and matrix, coupling/fem_elasticity.h): two layers in series and in parallel under vertical
// compression, whose piecewise-linear solutions P1 reproduces exactly (ν = 0: no lateral
// mismatch at the interface); the KS distance of two weighted samples.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/timings.h"
#include "coupling/fem_elasticity.h"
#include "coupling/lattice_comparison.h"

using namespace forcechain;
using namespace forcechain::coupling;

namespace {

constexpr double E1 = 1e9, E2 = 5e10, strain = 1e-3;

// [0, 1]² in n × n squares, each split into two counter-clockwise triangles; material 1 where
// the centroid's coordinate `axis` is below 0.5, else 2.
FemProblem<2> two_layers(int n, int axis) {
  FemProblem<2> p;
  p.mesh.domain = FemDomainKind::given;
  p.mesh.shape = FemCellShape::simplex;
  p.mesh.box_min = Vec<3>(0, 0, 0);
  p.mesh.box_max = Vec<3>(1, 1, 0);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.mesh.vertices.push_back(Vec<3>(double(i) / n, double(j) / n, 0));
  const auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double centre = ((axis == 0 ? i : j) + 0.5) / n;
      const int material = centre < 0.5 ? 1 : 2;
      for (const std::array<int, 4>& c :
           {std::array<int, 4>{v(i, j), v(i + 1, j), v(i + 1, j + 1), -1},
            std::array<int, 4>{v(i, j), v(i + 1, j + 1), v(i, j + 1), -1}}) {
        p.mesh.cells_of_mesh.push_back(c);
        p.mesh.cell_material.push_back(material);
      }
    }
  p.materials = {{1, {E1, 0.0}}, {2, {E2, 0.0}}};
  p.plane = PlaneModel::stress;
  const auto constant = [](Vec<2> u) { return [u](const Vec<2>&) { return u; }; };
  p.dirichlet.push_back({"bottom", {false, true}, constant(Vec<2>::Zero())});
  p.dirichlet.push_back({"top", {false, true}, constant(Vec<2>(0, -strain))});
  p.point_constraints.push_back({Vec<2>(0, 0), 0, 0.0});
  p.solver.tolerance = 1e-12;
  return p;
}

}  // namespace

TEST(FemComposite, LayersInSeriesCarryOneStress) {
  FemElasticity<2> fem(two_layers(8, 1));
  Timings timings;
  fem.run(timings);
  // σ_yy = −ε / (½/E1 + ½/E2) in both layers; u_y(½) = σ_yy ½ / E1.
  const double sigma = -strain / (0.5 / E1 + 0.5 / E2);
  const auto stress = fem.stress_at({Vec<2>(0.3, 0.2), Vec<2>(0.7, 0.8), Vec<2>(0.5, 0.5)});
  for (const auto& s : stress) {
    EXPECT_NEAR(s(1, 1) / sigma, 1, 1e-9);
    EXPECT_NEAR(s(0, 0) / sigma, 0, 1e-9);
  }
  const auto u = fem.displacement_at({Vec<2>(0.4, 0.5)});
  EXPECT_NEAR(u[0][1] / (0.5 * sigma / E1), 1, 1e-9);
  EXPECT_NEAR(fem.mean_stress()(1, 1) / sigma, 1, 1e-9);
}

TEST(FemComposite, LayersInParallelEachAtItsModulus) {
  FemElasticity<2> fem(two_layers(8, 0));
  Timings timings;
  fem.run(timings);
  // Each strip at −E_k ε (the stress of the cell holding the point, not an average across the
  // interface); the mean over the box, and half the mean over twice the box.
  const auto stress = fem.stress_at({Vec<2>(0.2, 0.6), Vec<2>(0.8, 0.3)});
  EXPECT_NEAR(stress[0](1, 1) / (-E1 * strain), 1, 1e-9);
  EXPECT_NEAR(stress[1](1, 1) / (-E2 * strain), 1, 1e-9);
  EXPECT_NEAR(fem.mean_stress()(1, 1) / (-0.5 * (E1 + E2) * strain), 1, 1e-9);
  auto p = two_layers(8, 0);
  p.mean_stress_volume = 2;
  FemElasticity<2> halved(p);
  halved.run(timings);
  EXPECT_NEAR(halved.mean_stress()(1, 1) / (-0.25 * (E1 + E2) * strain), 1, 1e-9);
  // The energy: ½ Σ E_k ε² V_k.
  EXPECT_NEAR(fem.report().elastic_energy / (0.25 * (E1 + E2) * strain * strain), 1, 1e-9);
}

TEST(FemComposite, BadGivenMeshIsNamed) {
  auto p = two_layers(2, 1);
  p.materials.erase(2);
  try {
    FemElasticity<2> fem(p);
    FAIL() << "a material id without a material accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("material id 2"), std::string::npos) << e.what();
  }
  p = two_layers(2, 1);
  p.mesh.cells_of_mesh[3][1] = 99;
  EXPECT_THROW(FemElasticity<2>{p}, InputError);
  p = two_layers(2, 1);
  p.mesh.shape = FemCellShape::hypercube;
  EXPECT_THROW(FemElasticity<2>{p}, InputError);
}

// The Kolmogorov–Smirnov distance of the σ_yy distributions (coupling/lattice_comparison.h)
// against hand counts.
TEST(WeightedKsDistance, EqualDisjointAndWeightedSamples) {
  const std::vector<std::pair<double, double>> a{{1, 1}, {2, 1}, {3, 1}, {4, 1}};
  EXPECT_DOUBLE_EQ(weighted_ks_distance(a, a), 0);
  auto shifted = a;
  for (auto& x : shifted) x.first += 10;
  EXPECT_DOUBLE_EQ(weighted_ks_distance(a, shifted), 1);
  // F_a(0) = 1/2, F_b(0) = 3/4: the weights count, not the number of samples.
  EXPECT_DOUBLE_EQ(weighted_ks_distance({{0, 1}, {1, 1}}, {{0, 3}, {1, 1}}), 0.25);
  // Interleaved: {1, 3} against {2, 4}: after 1 and after 3 the functions differ by 1/2.
  EXPECT_DOUBLE_EQ(weighted_ks_distance({{3, 1}, {1, 1}}, {{2, 1}, {4, 1}}), 0.5);
}
