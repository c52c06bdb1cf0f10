// Matching of two contact networks and Pearson correlation of their forces (physics.md §7).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "analysis/network_comparison.h"

using namespace forcechain;
using namespace forcechain::analysis;

TEST(Pearson, LinearRelationGivesPlusOrMinusOne) {
  std::vector<double> x, y, z;
  for (int k = 0; k < 50; ++k) {
    x.push_back(std::sin(0.37 * k) + 0.01 * k);
    y.push_back(2.5 * x.back() + 4.0);
    z.push_back(-0.3 * x.back() + 1.0);
  }
  EXPECT_NEAR(pearson_correlation(x, y), 1.0, 1e-12);
  EXPECT_NEAR(pearson_correlation(x, z), -1.0, 1e-12);
}

TEST(Pearson, IndependentSamplesAreUncorrelatedWithinThreeSigma) {
  // For independent samples r has standard deviation ≈ 1/√n.
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> g;
  std::exponential_distribution<double> e(1.0);
  const std::size_t n = 4000;
  std::vector<double> x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = g(rng);
    y[k] = e(rng);
  }
  EXPECT_LT(std::abs(pearson_correlation(x, y)), 3 / std::sqrt(double(n)));
}

TEST(Pearson, UndefinedCasesAreNaN) {
  EXPECT_TRUE(std::isnan(pearson_correlation({1.0}, {2.0})));
  EXPECT_TRUE(std::isnan(pearson_correlation({1.0, 2.0}, {2.0, 2.0})));
  EXPECT_TRUE(std::isnan(pearson_correlation({1.0, 2.0}, {2.0, 3.0, 4.0})));
}

namespace {

ContactNetwork<3> random_network(std::mt19937_64& rng, int particles, int contacts) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, particles - 1);
  ContactNetwork<3> net;
  net.method = "lem";
  for (int c = 0; c < contacts; ++c) {
    int i = pick(rng), j = pick(rng);
    while (j == i) j = pick(rng);
    const Vec<3> n = Vec<3>(u(rng), u(rng), u(rng)).normalized();
    const Vec<3> t = n.cross(Vec<3>(u(rng), u(rng), u(rng)));
    net.add(i, j, Vec<3>::Zero(), n, n, Vec<3>(-(1.5 + u(rng)) * n + t), ContactKind::contact);
  }
  return net;
}

// The same contacts listed from the other particle: pair (j, i), normal −n, force on j.
ContactNetwork<3> reversed(const ContactNetwork<3>& a) {
  ContactNetwork<3> b;
  b.method = "md";
  for (std::size_t c = 0; c < a.size(); ++c) {
    const Vec<3> on_i = -a.normal_force[c] * a.normal[c] + a.tangential_force[c];
    b.add(a.pairs[c][1], a.pairs[c][0], a.point[c], -a.normal[c], -a.branch[c], -on_i, a.kind[c]);
  }
  return b;
}

}  // namespace

TEST(NetworkComparison, IdenticalNetworksMatchFullyWithUnitCorrelation) {
  std::mt19937_64 rng(3);
  const auto a = random_network(rng, 40, 80);
  const NetworkComparison cmp = compare_networks(a, a);
  EXPECT_EQ(cmp.matched, 80u);
  EXPECT_EQ(cmp.unmatched_first, 0u);
  EXPECT_EQ(cmp.unmatched_second, 0u);
  EXPECT_EQ(cmp.reversed, 0u);
  EXPECT_NEAR(cmp.normal_force_correlation, 1.0, 1e-12);
  EXPECT_NEAR(cmp.tangential_force_correlation, 1.0, 1e-12);
}

TEST(NetworkComparison, ReversedPairOrderStillMatchesAndCorrelates) {
  std::mt19937_64 rng(4);
  const auto a = random_network(rng, 40, 60);
  const auto b = reversed(a);
  // The split is sign-consistent: same f_n, opposite tangential vector.
  EXPECT_NEAR(b.normal_force[0], a.normal_force[0], 1e-12);
  EXPECT_LT((b.tangential_force[0] + a.tangential_force[0]).norm(), 1e-12);
  const NetworkComparison cmp = compare_networks(a, b);
  EXPECT_EQ(cmp.matched, 60u);
  EXPECT_EQ(cmp.reversed, 60u);
  EXPECT_NEAR(cmp.normal_force_correlation, 1.0, 1e-12);
  EXPECT_NEAR(cmp.tangential_force_correlation, 1.0, 1e-12);
}

TEST(NetworkComparison, PartialOverlapCountsAndLinearForces) {
  // First: pairs (k, k+1) for k < 30; second: (k, k+1) for 10 ≤ k < 40, with f_n' = 3 f_n + 1
  // and |f_t'| = 0.5 |f_t| on the common pairs: 20 matched, 10 unmatched on each side, r = 1.
  ContactNetwork<2> a, b;
  const Vec<2> x = Vec<2>::UnitX(), y = Vec<2>::UnitY();
  for (int k = 0; k < 40; ++k) {
    const double fn = 1 + std::sin(1.3 * k), ft = 0.2 + std::cos(0.7 * k) * std::cos(0.7 * k);
    if (k < 30)
      a.add(k, k + 1, Vec<2>::Zero(), x, x, Vec<2>(-fn * x + ft * y), ContactKind::contact);
    if (k >= 10)
      b.add(k + 1, k, Vec<2>::Zero(), -x, -x, Vec<2>((3 * fn + 1) * x - 0.5 * ft * y),
            ContactKind::contact);
  }
  const NetworkComparison cmp = compare_networks(a, b);
  EXPECT_EQ(cmp.first_contacts, 30u);
  EXPECT_EQ(cmp.second_contacts, 30u);
  EXPECT_EQ(cmp.matched, 20u);
  EXPECT_EQ(cmp.unmatched_first, 10u);
  EXPECT_EQ(cmp.unmatched_second, 10u);
  EXPECT_NEAR(cmp.normal_force_correlation, 1.0, 1e-12);
  EXPECT_NEAR(cmp.tangential_force_correlation, 1.0, 1e-12);
  for (const ContactMatch& m : cmp.matches) {
    EXPECT_EQ(a.pairs[m.first][0], b.pairs[m.second][1]);
    EXPECT_TRUE(m.reversed);
  }
}

TEST(NetworkComparison, UnrelatedForcesOnTheSamePairsAreUncorrelated) {
  std::mt19937_64 rng(5);
  auto a = random_network(rng, 500, 3000);
  auto b = a;
  std::uniform_real_distribution<double> u(0, 1);
  for (double& f : b.normal_force) f = u(rng);
  const NetworkComparison cmp = compare_networks(a, b);
  EXPECT_EQ(cmp.matched, 3000u);
  EXPECT_LT(std::abs(cmp.normal_force_correlation), 3 / std::sqrt(3000.0));
}

TEST(NetworkComparison, DuplicatePairsMatchOneToOne) {
  ContactNetwork<2> a, b;
  const Vec<2> x = Vec<2>::UnitX();
  a.add(0, 1, Vec<2>::Zero(), x, x, Vec<2>(-x), ContactKind::contact);
  a.add(1, 0, Vec<2>::Zero(), -x, -x, Vec<2>(2 * x), ContactKind::contact);  // second point
  b.add(0, 1, Vec<2>::Zero(), x, x, Vec<2>(-x), ContactKind::contact);
  const NetworkComparison cmp = compare_networks(a, b);
  EXPECT_EQ(cmp.matched, 1u);
  EXPECT_EQ(cmp.unmatched_first, 1u);
  EXPECT_EQ(cmp.unmatched_second, 0u);
  EXPECT_EQ(cmp.matches[0].first, 0u);
  EXPECT_TRUE(std::isnan(cmp.normal_force_correlation));  // one pair: r undefined
}
