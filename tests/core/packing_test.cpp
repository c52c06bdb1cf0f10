// Packing queries (core/packing.h) against brute force.
#include "core/packing.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "core/errors.h"

namespace forcechain {
namespace {

// Random centres (overlaps allowed) with radii uniform in [r_min, r_max].
template <int dim>
Packing<dim> random_cloud(int n, double extent, double r_min, double r_max, unsigned seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> x(0, extent), r(r_min, r_max);
  Packing<dim> p;
  p.box.max = Vec<dim>::Constant(extent);
  for (int k = 0; k < n; ++k) {
    Vec<dim> c;
    for (int d = 0; d < dim; ++d) c[d] = x(engine);
    p.add(c, r(engine));
  }
  return p;
}

template <int dim>
void expect_near_pairs_match_brute_force(const Packing<dim>& p, double max_gap) {
  std::vector<std::tuple<int, int, double>> expected;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double gap = (p.center[i] - p.center[j]).norm() - p.radius[i] - p.radius[j];
      if (gap <= max_gap) expected.emplace_back(int(i), int(j), gap);
    }
  const auto found = near_pairs(p, max_gap);
  ASSERT_EQ(found.size(), expected.size()) << "dim " << dim << " max_gap " << max_gap;
  for (std::size_t k = 0; k < found.size(); ++k) {
    EXPECT_EQ(found[k].i, std::get<0>(expected[k]));
    EXPECT_EQ(found[k].j, std::get<1>(expected[k]));
    EXPECT_NEAR(found[k].gap, std::get<2>(expected[k]), 1e-12);
  }
}

TEST(NearPairs, MatchesBruteForce2D) {
  expect_near_pairs_match_brute_force(random_cloud<2>(1500, 40, 0.5, 0.5, 1), 0.1);
  expect_near_pairs_match_brute_force(random_cloud<2>(1500, 40, 0.1, 2.0, 2), 0.3);  // polydisperse
  expect_near_pairs_match_brute_force(random_cloud<2>(1500, 40, 0.1, 2.0, 3),
                                      -0.2);  // overlaps only
  expect_near_pairs_match_brute_force(random_cloud<2>(800, 10, 0.05, 0.5, 4), 0.0);
}

TEST(NearPairs, MatchesBruteForce3D) {
  expect_near_pairs_match_brute_force(random_cloud<3>(1500, 15, 0.5, 0.5, 5), 0.1);
  expect_near_pairs_match_brute_force(random_cloud<3>(1500, 15, 0.1, 1.5, 6), 0.25);
  expect_near_pairs_match_brute_force(random_cloud<3>(1500, 15, 0.1, 1.5, 7),
                                      2.0);  // beyond one cell
}

// Brute force with the nearest image on every periodic axis.
template <int dim>
void expect_periodic_near_pairs_match_brute_force(const Packing<dim>& p, double max_gap) {
  std::set<std::pair<int, int>> expected;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec<dim> dx = p.center[j] - p.center[i];
      for (int d = 0; d < dim; ++d)
        if (p.box.periodic[d]) dx[d] -= p.box.extent()[d] * std::round(dx[d] / p.box.extent()[d]);
      if (dx.norm() - p.radius[i] - p.radius[j] <= max_gap) expected.insert({int(i), int(j)});
    }
  std::set<std::pair<int, int>> found;
  for (const auto& pair : near_pairs(p, max_gap)) found.insert({pair.i, pair.j});
  EXPECT_EQ(found, expected) << "dim " << dim;
}

TEST(NearPairs, PeriodicAxesUseTheNearestImage) {
  // Pairs across a periodic face were missed before the grid wrapped (found by this test).
  auto p2 = random_cloud<2>(1200, 30, 0.2, 1.0, 8);
  p2.box.periodic = {true, false};
  expect_periodic_near_pairs_match_brute_force(p2, 0.2);
  p2.box.periodic = {true, true};
  expect_periodic_near_pairs_match_brute_force(p2, 0.2);
  auto p3 = random_cloud<3>(1200, 12, 0.2, 1.0, 9);
  p3.box.periodic = {false, true, true};
  expect_periodic_near_pairs_match_brute_force(p3, 0.1);
  // A periodic axis with fewer than 3 cells: every cell is a neighbour, counted once.
  auto thin = random_cloud<3>(300, 12, 0.2, 1.0, 10);
  thin.box.max.z() = 4.5;
  for (auto& c : thin.center) c.z() *= 4.5 / 12;
  thin.box.periodic = {false, false, true};
  expect_periodic_near_pairs_match_brute_force(thin, 0.1);
  // Two particles touching across the face x = 0 / x = 10.
  Packing<2> pair;
  pair.box.max = Vec<2>(10, 10);
  pair.box.periodic = {true, false};
  pair.add(Vec<2>(0.4, 5), 0.5);
  pair.add(Vec<2>(9.7, 5), 0.5);
  const auto pairs = near_pairs(pair, 0.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(pairs[0].gap, -0.3, 1e-12);
  EXPECT_EQ(find_overlaps(pair).overlapping_pairs, 1u);
}

TEST(NearPairs, DegenerateCases) {
  Packing<2> p;
  EXPECT_TRUE(near_pairs(p, 1.0).empty());
  p.add(Vec<2>(0.5, 0.5), 0.1);
  EXPECT_TRUE(near_pairs(p, 1.0).empty());
  p.add(Vec<2>(0.5, 0.5), 0.1);  // coincident centres
  const auto pairs = near_pairs(p, 0.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(pairs[0].gap, -0.2);
}

TEST(FindOverlaps, CountsAPlantedOverlap) {
  Packing<2> p;
  p.box.max = Vec<2>(10, 10);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) p.add(Vec<2>(1 + 2 * i, 1 + 2 * j), 0.9);  // gaps 0.2
  EXPECT_EQ(find_overlaps(p).overlapping_pairs, 0u);
  p.center[7].x() += 0.3;  // (3.3, 5) against particle 12 at (5, 5): gap 1.7 − 1.8 = −0.1
  const auto report = find_overlaps(p);
  EXPECT_EQ(report.overlapping_pairs, 1u);
  EXPECT_EQ(report.worst_i, 7);
  EXPECT_EQ(report.worst_j, 12);
  EXPECT_NEAR(report.max_relative_overlap, 0.1 / 0.9, 1e-12);
  // Overlapping by 1e-10 (relative 1.1e-10) is within the tolerance 1e-9.
  p.center[7].x() = 3.2 + 1e-10;
  EXPECT_EQ(find_overlaps(p, 1e-9).overlapping_pairs, 0u);
}

Packing<3> small_valid_packing() {
  Packing<3> p;
  p.box.max = Vec<3>(4, 4, 4);
  p.add(Vec<3>(1, 1, 1), 0.5);
  p.add(Vec<3>(2, 2, 2), 0.5);
  p.add(Vec<3>(3, 3, 3), 0.5);
  return p;
}

void expect_input_error_naming(const Packing<3>& p, const std::string& what) {
  try {
    validate_packing(p, "in.csv");
    ADD_FAILURE() << "no InputError for " << what;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("in.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("particle 1"), std::string::npos) << message;
  }
}

TEST(ValidatePacking, NamesTheBadParticle) {
  EXPECT_NO_THROW(validate_packing(small_valid_packing(), "in.csv"));
  auto negative = small_valid_packing();
  negative.radius[1] = -0.5;
  expect_input_error_naming(negative, "a negative radius");
  auto nan_radius = small_valid_packing();
  nan_radius.radius[1] = std::nan("");
  expect_input_error_naming(nan_radius, "a NaN radius");
  auto nan_centre = small_valid_packing();
  nan_centre.center[1].y() = std::nan("");
  expect_input_error_naming(nan_centre, "a NaN centre");
  auto outside = small_valid_packing();
  outside.center[1].z() = 4.5;
  expect_input_error_naming(outside, "a centre outside the box");
  auto short_ids = small_valid_packing();
  short_ids.id = {10, 11};  // one id missing: an error, not a read past the end
  EXPECT_THROW(validate_packing(short_ids, "in.csv"), InputError);
  auto with_ids = small_valid_packing();
  with_ids.id = {10, 11, 12};
  with_ids.radius[1] = 0;
  try {
    validate_packing(with_ids, "in.csv");
    ADD_FAILURE() << "no InputError for a zero radius";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("id 11"), std::string::npos) << e.what();
  }
  Packing<3> empty;
  EXPECT_THROW(validate_packing(empty, "in.csv"), InputError);
}

}  // namespace
}  // namespace forcechain
