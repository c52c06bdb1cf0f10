// The capillary law of physics.md §5 against its formula, and the liquid distribution.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "dem/capillary.h"
#include "dem/contact_geometry.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

// The §5 formula written out independently of the law's code.
double formula(double gamma, double theta, double gap, double ri, double rj, double v) {
  const double kappa = 2 * M_PI * gamma * std::cos(theta), R = std::sqrt(ri * rj);
  const double dmax = (1 + theta / 2) * std::pow(v, 1.0 / 3.0);
  const double lambda =
      0.9 / std::sqrt(2.0) * std::sqrt((1 / ri + 1 / rj) * v / std::max(ri / rj, rj / ri));
  if (gap < 0) return -kappa * R;
  if (gap <= dmax) return -kappa * R * std::exp(-gap / lambda);
  return 0;
}

double sum_volumes(const std::vector<LiquidBridge>& pairs) {
  double s = 0;
  for (const auto& p : pairs) s += p.volume;
  return s;
}

}  // namespace

TEST(CapillaryLaw, ForceMatchesFormula) {
  const double gamma = 0.072, ri = 1e-3, rj = 2.5e-3, v = 2e-11;  // water, mm grains
  for (double theta : {0.0, 0.3, 1.0}) {
    const CapillaryLaw law(gamma, theta);
    EXPECT_DOUBLE_EQ(law.kappa(), 2 * M_PI * gamma * std::cos(theta));
    const double dmax = law.debonding_distance(v);
    EXPECT_DOUBLE_EQ(dmax, (1 + theta / 2) * std::cbrt(v));
    for (double x : {-0.5, -1e-3, 0.0, 0.1, 0.25, 0.5, 0.9, 0.999, 1.0, 1.001, 2.0}) {
      const double gap = x * dmax, expected = formula(gamma, theta, gap, ri, rj, v);
      EXPECT_NEAR(law.force(gap, ri, rj, v), expected, 1e-13 * std::abs(expected) + 1e-300)
          << "θ = " << theta << ", δ_n/δ_max = " << x;
    }
  }
}

TEST(CapillaryLaw, ContinuousAtContactZeroBeyondRupture) {
  const double ri = 1e-3, rj = 1.4e-3, v = 5e-12;
  const CapillaryLaw law(0.072);
  const double f0 = -law.kappa() * std::sqrt(ri * rj);
  EXPECT_DOUBLE_EQ(law.force(-1e-12, ri, rj, v), f0);
  EXPECT_DOUBLE_EQ(law.force(0.0, ri, rj, v), f0);
  EXPECT_NEAR(law.force(1e-15, ri, rj, v) / f0, 1, 1e-9);  // δ_n/λ ~ 1e-10: both sides −κR
  const double dmax = law.debonding_distance(v);
  EXPECT_LT(law.force(dmax, ri, rj, v), 0);                       // still attached at δ_max ...
  EXPECT_EQ(law.force(std::nextafter(dmax, 1.0), ri, rj, v), 0);  // ... ruptured beyond
  EXPECT_EQ(law.force(10 * dmax, ri, rj, v), 0);
}

TEST(CapillaryLaw, ContactForceIndependentOfVolume) {
  const CapillaryLaw law(0.05, 0.2);
  const double ri = 2e-3, rj = 0.7e-3;
  for (double v : {1e-14, 1e-12, 1e-10})
    for (double gap : {-1e-4, 0.0})
      EXPECT_DOUBLE_EQ(law.force(gap, ri, rj, v), -law.kappa() * std::sqrt(ri * rj));
}

template <int dim>
void geometry_overload() {
  const CapillaryLaw law(0.072);
  const Vec<dim> ci = Vec<dim>::Zero(), cj = 2.01e-3 * Vec<dim>::UnitX();
  const AngularVec<dim> w = AngularVec<dim>::Zero();
  const ContactGeometry<dim> g =
      pair_geometry<dim>(ci, cj, 1e-3, 1e-3, Vec<dim>::Zero(), Vec<dim>::Zero(), w, w, 1, 1, 1e-6);
  EXPECT_DOUBLE_EQ(law.force<dim>(g, 1e-9), law.force(g.gap(), 1e-3, 1e-3, 1e-9));
  EXPECT_LT(law.force<dim>(g, 1e-9), 0);
}
TEST(CapillaryLaw, FromThePairView2D) { geometry_overload<2>(); }
TEST(CapillaryLaw, FromThePairView3D) { geometry_overload<3>(); }

TEST(DistributeLiquid, SharesInProportionToReducedDiameterAndConserves) {
  const CapillaryLaw law(0.072);
  const double total = 1e-10;  // m³
  // Two contacts, two near pairs, one pair far beyond any debonding distance.
  std::vector<LiquidBridge> pairs = {{1e-3, 1e-3, -1e-6},
                                     {1e-3, 3e-3, 0.0},
                                     {2e-3, 2e-3, 1e-5},
                                     {0.5e-3, 1e-3, 2e-5},
                                     {1e-3, 1e-3, 1e-2}};
  const LiquidBalance b =
      distribute_liquid(pairs, total, law, BridgeFormation::within_debonding_distance);
  EXPECT_EQ(b.bridges, 4u);
  EXPECT_EQ(b.formed, 4u);
  EXPECT_FALSE(pairs[4].bridged);
  EXPECT_EQ(pairs[4].volume, 0);
  double dsum = 0;
  for (int p = 0; p < 4; ++p) dsum += reduced_diameter(pairs[p].radius_i, pairs[p].radius_j);
  for (int p = 0; p < 4; ++p) {
    const double d = reduced_diameter(pairs[p].radius_i, pairs[p].radius_j);
    EXPECT_NEAR(pairs[p].volume / (total * d / dsum), 1, 1e-12) << p;
    EXPECT_LE(pairs[p].gap, law.debonding_distance(pairs[p].volume)) << p;
  }
  EXPECT_NEAR(sum_volumes(pairs) / total, 1, 1e-12);
  EXPECT_NEAR(b.bridged_volume / total, 1, 1e-12);
  EXPECT_EQ(b.free_volume, 0);

  // Pair 2 opens beyond its δ_max: it ruptures, its liquid goes to the other bridges.
  pairs[2].gap = 1.01 * law.debonding_distance(pairs[2].volume);
  const LiquidBalance after = distribute_liquid(pairs, total, law, BridgeFormation::at_contact);
  EXPECT_EQ(after.ruptured, 1u);
  EXPECT_EQ(after.bridges, 3u);
  EXPECT_FALSE(pairs[2].bridged);
  EXPECT_EQ(pairs[2].volume, 0);
  EXPECT_NEAR(sum_volumes(pairs) / total, 1, 1e-12);
  const double d2 = reduced_diameter(2e-3, 2e-3);
  for (int p : {0, 1, 3}) {
    const double d = reduced_diameter(pairs[p].radius_i, pairs[p].radius_j);
    EXPECT_NEAR(pairs[p].volume / (total * d / (dsum - d2)), 1, 1e-12) << p;
  }

  // During a run a new bridge forms on contact only: the far pair comes closer (not enough),
  // then touches.
  pairs[4].gap = 1e-9;
  EXPECT_EQ(distribute_liquid(pairs, total, law, BridgeFormation::at_contact).formed, 0u);
  pairs[4].gap = -1e-9;
  const LiquidBalance touched = distribute_liquid(pairs, total, law, BridgeFormation::at_contact);
  EXPECT_EQ(touched.formed, 1u);
  EXPECT_EQ(touched.bridges, 4u);
  EXPECT_NEAR(sum_volumes(pairs) / total, 1, 1e-12);

  // Every bridge ruptures: the liquid is kept as free liquid, none is lost.
  for (auto& p : pairs) p.gap = 1;
  const LiquidBalance dry = distribute_liquid(pairs, total, law, BridgeFormation::at_contact);
  EXPECT_EQ(dry.bridges, 0u);
  EXPECT_EQ(dry.ruptured, 4u);
  EXPECT_EQ(dry.free_volume, total);
  EXPECT_EQ(dry.bridged_volume + dry.free_volume, total);
}

TEST(DistributeLiquid, DropsPairsBeyondTheirShareUntilConsistent) {
  // Many near pairs share little liquid: the share's δ_max is below some gaps; those are
  // dropped and the rest re-shared until every bridge holds.
  const CapillaryLaw law(0.072);
  std::vector<LiquidBridge> pairs;
  for (int p = 0; p < 50; ++p) pairs.push_back({1e-3, 1e-3, p * 2e-6});
  const double total = 1e-13;  // V^(1/3) ≈ 1e-5 m for the whole volume
  const LiquidBalance b =
      distribute_liquid(pairs, total, law, BridgeFormation::within_debonding_distance);
  EXPECT_GT(b.bridges, 1u);
  EXPECT_LT(b.bridges, 50u);
  for (const auto& p : pairs) {
    if (p.bridged) {
      EXPECT_LE(p.gap, law.debonding_distance(p.volume));
    }
  }
  EXPECT_NEAR(sum_volumes(pairs) / total, 1, 1e-12);
  EXPECT_TRUE(pairs[0].bridged);  // the contact always keeps its bridge
}

TEST(DistributeLiquid, WaterContent) {
  EXPECT_DOUBLE_EQ(liquid_volume_from_water_content(0.02, 3.0), 0.02 * 3.0 / 1000);
}
