// Random sequential addition: the rejection distance by brute force, the jamming coverage of
// RSA disks, and the two ways of drawing candidates (uniform in the box, from the list of live
// cells) against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mesh/random_sequential_addition.h"
#include "tests/mesh/mesh_test_util.h"

using namespace forcechain;
using namespace forcechain::mesh;
using namespace forcechain::mesh::test_util;

namespace {

Box<2> unit_box(double width, double height) {
  Box<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(width, height);
  return box;
}

std::vector<Vec<2>> rsa_points(const Box<2>& box, double s, std::size_t failures,
                               std::uint64_t seed, double list_below) {
  RandomSequentialAddition rsa(box, s, {1, 1}, s);
  rsa.set_list_sampling_below(list_below);
  RandomStream random(seed, "rsa-test");
  rsa.fill(failures, random);
  return rsa.points();
}

double closest_pair(const std::vector<Vec<2>>& points) {
  double closest = INFINITY;
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a + 1; b < points.size(); ++b)
      closest = std::min(closest, (points[a] - points[b]).norm());
  return closest;
}

}  // namespace

TEST(RandomSequentialAddition, SaturatesAtTheJammingCoverageOfRsaDisks) {
  // Run to saturation (the list of live cells does the late stage): the disks of diameter s
  // about the points cover θ_J = 0.547069 of the plane (Hinrichsen, Feder & Jøssang 1986),
  // measured away from the faces. 1e6 consecutive rejections leave θ_J − θ ≈ 1e-3 (Feder's
  // t^(−1/2) approach); ~1150 disks in the window give a scatter of about 0.003.
  const double s = 0.02;
  const auto points = rsa_points(unit_box(1, 1), s, 1000000, 7, 0.25);
  ASSERT_GE(closest_pair(points), s);
  std::size_t inside = 0;
  for (const auto& x : points) inside += x[0] > 0.1 && x[0] < 0.9 && x[1] > 0.1 && x[1] < 0.9;
  const double coverage = double(inside) * M_PI * s * s / 4 / 0.64;
  EXPECT_NEAR(coverage, 0.547, 0.012);
}

TEST(RandomSequentialAddition, ListSamplingHasThePlainDistribution) {
  // The same process drawn two ways: uniform in the box (plain RSA), and from the list of
  // live cells from the start, with the draws plain RSA would have spent in dead cells counted
  // as rejections. Stopping after 300 consecutive rejections leaves the box short of
  // saturation, so the point count measures when the stopping rule fired: it moves if the
  // dead-cell draws are miscounted. 400 seeds each (about 1000 points per run); the means
  // agree to 4 standard errors. Not counting the dead-cell draws at all moved the listed mean
  // from 1008 to 1063, 34 standard errors.
  const Box<2> box = unit_box(1, 0.7);
  std::vector<double> plain, listed;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const auto a = rsa_points(box, 0.02, 300, seed, 0.0);
    const auto b = rsa_points(box, 0.02, 300, seed + 10000, 2.0);
    if (seed <= 3) {
      ASSERT_GE(closest_pair(a), 0.02);
      ASSERT_GE(closest_pair(b), 0.02);
    }
    plain.push_back(double(a.size()));
    listed.push_back(double(b.size()));
  }
  const auto p = statistics(plain), l = statistics(listed);
  const double error = std::hypot(p.standard_error, l.standard_error);
  EXPECT_LT(std::abs(p.mean - l.mean), 4 * error)
      << "plain " << p.mean << " ± " << p.standard_error << ", listed " << l.mean << " ± "
      << l.standard_error;
  // The test is sharp enough to matter: the count is well below saturation, and resolved.
  EXPECT_LT(p.mean * M_PI * 0.02 * 0.02 / 4 / 0.7, 0.54);
  EXPECT_LT(error, 0.003 * p.mean);
}

TEST(RandomSequentialAddition, ForcedPointsAreKeptExactlyAndRespected) {
  // Points forced on the faces at 0.75 s apart: kept as given, and every drawn point is ≥ s
  // from them (brute force).
  const double s = 0.04;
  const Box<2> box = unit_box(0.6, 0.4);
  RandomSequentialAddition rsa(box, s, {20, 13}, 0.75 * s);
  std::vector<Vec<2>> forced;
  for (int i = 0; i <= 20; ++i) forced.emplace_back(0.6 * i / 20.0, 0.0);
  for (int j = 1; j <= 13; ++j) forced.emplace_back(0.0, 0.4 * j / 13.0);
  for (const auto& x : forced) rsa.force_insert(x);
  RandomStream random(3, "rsa-test");
  rsa.fill(2000, random);
  const auto& points = rsa.points();
  ASSERT_GT(points.size(), forced.size() + 50);
  for (std::size_t k = 0; k < forced.size(); ++k) EXPECT_EQ(points[k], forced[k]);
  for (std::size_t a = forced.size(); a < points.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      ASSERT_GE((points[a] - points[b]).norm(), s) << a << " " << b;
}
