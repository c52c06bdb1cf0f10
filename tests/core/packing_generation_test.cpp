// Random sequential addition and sequential deposition of disks (core/packing_generation.h),
// checked against brute-force geometry computed here from the final packings only; the
// deposition of spheres is tested in sphere_deposition_test.cpp.
#include "core/packing_generation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.h"

namespace forcechain {
namespace {

const Reporter quiet(true);

// Smallest −gap/min(r_i, r_j) over all pairs, O(N²), nearest image on periodic axes.
template <int dim>
double brute_force_max_relative_overlap(const Packing<dim>& p) {
  double worst = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec<dim> dx = p.center[j] - p.center[i];
      for (int d = 0; d < dim; ++d)
        if (p.box.periodic[d]) dx[d] -= p.box.extent()[d] * std::round(dx[d] / p.box.extent()[d]);
      const double gap = dx.norm() - p.radius[i] - p.radius[j];
      worst = std::max(worst, -gap / std::min(p.radius[i], p.radius[j]));
    }
  return worst;
}

template <int dim>
void expect_inside_box(const Packing<dim>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < dim; ++d) {
      if (p.box.periodic[d]) {
        EXPECT_GE(p.center[i][d], p.box.min[d]) << "particle " << i;
        EXPECT_LE(p.center[i][d], p.box.max[d]) << "particle " << i;
      } else {
        EXPECT_GE(p.center[i][d] - p.radius[i], p.box.min[d] - 1e-12) << "particle " << i;
        EXPECT_LE(p.center[i][d] + p.radius[i], p.box.max[d] + 1e-12) << "particle " << i;
      }
    }
}

// ---------------------------------------------------------------------------------------
// Random sequential addition
// ---------------------------------------------------------------------------------------

TEST(RandomSequentialAddition, TwoDimensionalPolydisperseHasNoOverlapAndReachesTarget) {
  Box<2> box;
  box.max = Vec<2>(30, 20);
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::uniform_by_volume, 0.5, 1.5};
  p.target_solid_fraction = 0.4;  // loose, well below the RSA jamming limit (≈ 0.55 monodisperse)
  RandomStream random(1, "packing");
  const auto packing = random_sequential_addition(box, p, random, quiet);
  ASSERT_GT(packing.size(), 100u);
  EXPECT_LE(brute_force_max_relative_overlap(packing), 0.0);
  EXPECT_EQ(find_overlaps(packing).overlapping_pairs, 0u);
  expect_inside_box(packing);
  // The last particle takes the volume over the target: at most one particle's volume more.
  EXPECT_GE(packing.solid_fraction(), 0.4);
  EXPECT_LE(packing.solid_fraction(), 0.4 + ball_volume<2>(0.75) / box.volume());
  // Largest first.
  EXPECT_TRUE(std::is_sorted(packing.radius.rbegin(), packing.radius.rend()));
}

TEST(RandomSequentialAddition, ThreeDimensionalWithPeriodicAxesHasNoOverlapWithImages) {
  Box<3> box;
  box.max = Vec<3>(10, 8, 6);
  box.periodic = {true, false, true};
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::uniform_by_number, 0.6, 1.4};
  p.target_solid_fraction = 0.3;
  RandomStream random(7, "packing");
  const auto packing = random_sequential_addition(box, p, random, quiet);
  ASSERT_GT(packing.size(), 50u);
  EXPECT_LE(brute_force_max_relative_overlap(packing), 0.0);
  EXPECT_EQ(find_overlaps(packing).overlapping_pairs, 0u);  // near_pairs wraps periodic axes
  expect_inside_box(packing);
  EXPECT_GE(packing.solid_fraction(), 0.3);
}

TEST(RandomSequentialAddition, WideSizeRatioUsesEveryLevel) {
  // d_max/d_min = 20: the hierarchical grid must still find every overlap.
  Box<2> box;
  box.max = Vec<2>(40, 40);
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::uniform_by_volume, 0.2, 4.0};
  p.max_particles = 1000;  // ρ ≈ 1000·π⟨d²⟩/4 / 1600 ≈ 0.39 with ⟨d²⟩ = 3.8/4.75
  p.target_solid_fraction = 0;
  RandomStream random(3, "packing");
  const auto packing = random_sequential_addition(box, p, random, quiet);
  EXPECT_EQ(packing.size(), 1000u);
  EXPECT_LE(brute_force_max_relative_overlap(packing), 0.0);
  expect_inside_box(packing);
}

TEST(RandomSequentialAddition, StopsAfterConsecutiveFailures) {
  // Monodisperse RSA jams near ρ ≈ 0.547 in 2D: a target of 0.7 cannot be reached.
  Box<2> box;
  box.max = Vec<2>(10, 10);
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::monodisperse, 1, 1};
  p.target_solid_fraction = 0.7;
  p.max_consecutive_failures = 2000;
  RandomStream random(5, "packing");
  const auto packing = random_sequential_addition(box, p, random, quiet);
  EXPECT_LT(packing.solid_fraction(), 0.6);
  EXPECT_GT(packing.solid_fraction(), 0.35);
  EXPECT_LE(brute_force_max_relative_overlap(packing), 0.0);
}

TEST(RandomSequentialAddition, SameSeedSamePackingOtherSeedOther) {
  Box<2> box;
  box.max = Vec<2>(15, 15);
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::uniform_by_volume, 0.5, 1.5};
  p.target_solid_fraction = 0.35;
  RandomStream a(11, "packing"), b(11, "packing"), c(12, "packing");
  const auto pa = random_sequential_addition(box, p, a, quiet);
  const auto pb = random_sequential_addition(box, p, b, quiet);
  const auto pc = random_sequential_addition(box, p, c, quiet);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa.center[i], pb.center[i]);
    EXPECT_EQ(pa.radius[i], pb.radius[i]);
  }
  EXPECT_NE(pa.center[0], pc.center[0]);
}

TEST(RandomSequentialAddition, RejectsParticlesLargerThanTheBox) {
  Box<2> box;
  box.max = Vec<2>(1, 5);
  RandomSequentialAdditionParameters p;
  p.sizes = {SizeDistributionKind::monodisperse, 2, 2};
  RandomStream random(1, "packing");
  EXPECT_THROW(random_sequential_addition(box, p, random, quiet), InputError);
  p.sizes = {SizeDistributionKind::uniform_by_volume, -1, 2};
  EXPECT_THROW(random_sequential_addition(box, p, random, quiet), InputError);
}

// ---------------------------------------------------------------------------------------
// Sequential deposition
// ---------------------------------------------------------------------------------------

// Contacts of disk i with the disks placed before it (index < i: the packing keeps the
// placement order), the floor and the walls, at gap ≤ tolerance·r_i. Each is a unit normal
// from the support to the centre and the support point.
struct SupportContact {
  Vec<2> normal;
  Vec<2> point;
};

std::vector<std::vector<SupportContact>> support_contacts(const Packing<2>& p, double tolerance) {
  std::vector<std::vector<SupportContact>> contacts(p.size());
  const double width = p.box.max.x();
  for (const auto& pair : near_pairs(p, tolerance * p.max_radius())) {
    const int lower = std::min(pair.i, pair.j), upper = std::max(pair.i, pair.j);
    if (pair.gap > tolerance * p.radius[upper]) continue;
    const Vec<2> n = (p.center[upper] - p.center[lower]).normalized();
    contacts[upper].push_back({n, p.center[upper] - p.radius[upper] * n});
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<2> c = p.center[i];
    const double r = p.radius[i];
    if (c.y() - r <= tolerance * r) contacts[i].push_back({Vec<2>(0, 1), Vec<2>(c.x(), 0)});
    if (c.x() - r <= tolerance * r) contacts[i].push_back({Vec<2>(1, 0), Vec<2>(0, c.y())});
    if (width - c.x() - r <= tolerance * r)
      contacts[i].push_back({Vec<2>(-1, 0), Vec<2>(width, c.y())});
  }
  return contacts;
}

// Gravity (−e_y) is balanced by non-negative normal forces along n_a and n_b.
bool balances_gravity(const Vec<2>& n_a, const Vec<2>& n_b) {
  const double det = n_a.x() * n_b.y() - n_a.y() * n_b.x();
  if (std::abs(det) < 1e-12) return false;
  return -n_b.x() / det >= -1e-9 && n_a.x() / det >= -1e-9;
}

struct DepositionCheck {
  std::size_t unsupported = 0, unstable = 0, between_violations = 0;
};

DepositionCheck check_deposition(const Packing<2>& p) {
  DepositionCheck check;
  const auto contacts = support_contacts(p, 1e-9);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& c = contacts[i];
    const bool on_floor =
        std::any_of(c.begin(), c.end(), [](const SupportContact& s) { return s.normal.y() == 1; });
    if (on_floor) continue;
    if (c.size() < 2) {
      ++check.unsupported;
      continue;
    }
    bool stable = false, between = false;
    for (std::size_t a = 0; a < c.size() && !stable; ++a)
      for (std::size_t b = a + 1; b < c.size() && !stable; ++b)
        if (balances_gravity(c[a].normal, c[b].normal)) {
          stable = true;
          // Supports below the centre: its x lies between the two support points.
          const double lo = std::min(c[a].point.x(), c[b].point.x()),
                       hi = std::max(c[a].point.x(), c[b].point.x());
          between = p.center[i].x() >= lo - 1e-9 * p.radius[i] &&
                    p.center[i].x() <= hi + 1e-9 * p.radius[i];
        }
    if (!stable) ++check.unstable;
    if (stable && !between) ++check.between_violations;
  }
  return check;
}

// Area of disks inside the window [x0, x1] × [y0, y1] over the window area: disks wholly
// inside count exactly, those cut by an edge by a midpoint-rule integral of the chord
// (4000 slices: relative error ~1e-7 on each cut disk, negligible here).
double window_solid_fraction(const Packing<2>& p, double x0, double x1, double y0, double y1) {
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double cx = p.center[i].x(), cy = p.center[i].y(), r = p.radius[i];
    if (cx + r <= x0 || cx - r >= x1 || cy + r <= y0 || cy - r >= y1) continue;
    if (cx - r >= x0 && cx + r <= x1 && cy - r >= y0 && cy + r <= y1) {
      area += M_PI * r * r;
      continue;
    }
    const double a = std::max(x0, cx - r), b = std::min(x1, cx + r);
    const int slices = 4000;
    const double dx = (b - a) / slices;
    for (int k = 0; k < slices; ++k) {
      const double x = a + (k + 0.5) * dx;
      const double half = std::sqrt(std::max(0.0, r * r - (x - cx) * (x - cx)));
      area += std::max(0.0, std::min(y1, cy + half) - std::max(y0, cy - half)) * dx;
    }
  }
  return area / ((x1 - x0) * (y1 - y0));
}

// The bulk: away from the floor and walls by 5 d_max and below the rough top by 5 d_max.
double bulk_solid_fraction(const Packing<2>& p, double d_max) {
  const double margin = 5 * d_max;
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.center[i].y() + p.radius[i]);
  return window_solid_fraction(p, margin, p.box.max.x() - margin, margin, top - margin);
}

Packing<2> deposit(SizeDistribution sizes, std::size_t n, std::uint64_t seed, double width = 0) {
  SequentialDepositionParameters p;
  p.sizes = sizes;
  p.particles = n;
  p.width = width;
  RandomStream random(seed, "packing");
  return sequential_deposition<2>(p, random, quiet);
}

TEST(SequentialDeposition, MonodisperseIsOverlapFreeSupportedAndStable) {
  const auto p = deposit({SizeDistributionKind::monodisperse, 1, 1}, 3000, 1);
  ASSERT_EQ(p.size(), 3000u);
  EXPECT_LE(brute_force_max_relative_overlap(p), 1e-9);
  expect_inside_box(p);
  const auto check = check_deposition(p);
  EXPECT_EQ(check.unsupported, 0u);
  EXPECT_EQ(check.unstable, 0u);
  EXPECT_EQ(check.between_violations, 0u);
}

TEST(SequentialDeposition, PolydisperseIsOverlapFreeSupportedAndStable) {
  const auto p = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 3000, 2);
  ASSERT_EQ(p.size(), 3000u);
  EXPECT_LE(brute_force_max_relative_overlap(p), 1e-9);
  expect_inside_box(p);
  const auto check = check_deposition(p);
  EXPECT_EQ(check.unsupported, 0u);
  EXPECT_EQ(check.unstable, 0u);
  EXPECT_EQ(check.between_violations, 0u);
}

TEST(SequentialDeposition, NarrowBoxUsesTheWallsAsSupports) {
  // W = 4 d_max: many disks rest against a wall; all must still be held.
  const auto p = deposit({SizeDistributionKind::uniform_by_number, 1, 2}, 400, 3, 8.0);
  EXPECT_LE(brute_force_max_relative_overlap(p), 1e-9);
  expect_inside_box(p);
  const auto check = check_deposition(p);
  EXPECT_EQ(check.unsupported, 0u);
  EXPECT_EQ(check.unstable, 0u);
  std::size_t at_wall = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.center[i].x() - p.radius[i] < 1e-9 || 8.0 - p.center[i].x() - p.radius[i] < 1e-9)
      ++at_wall;
  EXPECT_GT(at_wall, 20u);
}

TEST(SequentialDeposition, BulkSolidFractionIsThatOfDepositedDisks) {
  // Measured here (20 000 disks, seeds 1–10, window 5 d_max from floor, walls and top):
  // monodisperse 0.814 ± 0.004, d_max = 3 d_min uniform by volume 0.810 ± 0.002 (100 000
  // disks: 0.813 ± 0.004 and 0.808 ± 0.002). Literature for sequential deposition of disks:
  // ≈ 0.82. The band 0.78–0.86 is the value expected of a deposited heap — well above RSA
  // (≈ 0.55) and below the triangular crystal (0.907) — and lies ≥ 8 seed-to-seed standard
  // deviations from the measured means, so it fails only for a real change of the algorithm.
  for (std::uint64_t seed : {1, 2}) {
    const auto mono = deposit({SizeDistributionKind::monodisperse, 1, 1}, 20000, seed);
    const double rho_mono = bulk_solid_fraction(mono, 1);
    EXPECT_GT(rho_mono, 0.78);
    EXPECT_LT(rho_mono, 0.86);
    const auto poly = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 20000, seed);
    const double rho_poly = bulk_solid_fraction(poly, 3);
    EXPECT_GT(rho_poly, 0.78);
    EXPECT_LT(rho_poly, 0.86);
    RecordProperty("bulk_solid_fraction_mono_seed" + std::to_string(seed),
                   std::to_string(rho_mono));
    RecordProperty("bulk_solid_fraction_poly_seed" + std::to_string(seed),
                   std::to_string(rho_poly));
    std::printf("seed %d: bulk solid fraction monodisperse %.4f, d_max = 3 d_min %.4f\n", int(seed),
                rho_mono, rho_poly);
  }
}

TEST(SequentialDeposition, SquareHeapAndBoxTopAtHeapTop) {
  const auto p = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 5000, 4);
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.center[i].y() + p.radius[i]);
  EXPECT_DOUBLE_EQ(p.box.max.y(), top);
  EXPECT_EQ(p.box.min, Vec<2>(0, 0));
  // Width from ρ = 0.8: W² = N π⟨d²⟩/4/0.8; the heap's height comes within 15 %.
  EXPECT_NEAR(p.box.max.y() / p.box.max.x(), 1.0, 0.15);
}

TEST(SequentialDeposition, TrimTopCutsTheRoughLayer) {
  SequentialDepositionParameters params;
  params.sizes = {SizeDistributionKind::uniform_by_volume, 1, 3};
  params.particles = 3000;
  RandomStream a(9, "packing"), b(9, "packing");
  const auto full = sequential_deposition<2>(params, a, quiet);
  params.trim_top = 2;
  const auto trimmed = sequential_deposition<2>(params, b, quiet);
  // The cut is 2 d_max below the lowest point of the surface: columns d_max wide, highest disk
  // top per column, computed here independently of the generator.
  const double d_max = 3, width = full.box.max.x();
  const int columns = std::max(1, int(width / d_max));
  std::vector<double> column_top(columns, -1e300);
  for (std::size_t i = 0; i < full.size(); ++i) {
    const int k = std::min(columns - 1, int(std::max(0.0, full.center[i].x()) / width * columns));
    column_top[k] = std::max(column_top[k], full.center[i].y() + full.radius[i]);
  }
  const double surface = *std::min_element(column_top.begin(), column_top.end());
  EXPECT_LT(surface, full.box.max.y());
  EXPECT_NEAR(trimmed.box.max.y(), surface - 2 * d_max, 1e-12);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    if (full.center[i].y() <= trimmed.box.max.y()) ++kept;
  EXPECT_EQ(trimmed.size(), kept);
  EXPECT_LT(trimmed.size(), full.size());
  for (std::size_t i = 0; i < trimmed.size(); ++i)
    EXPECT_LE(trimmed.center[i].y(), trimmed.box.max.y());
  // Without the rough top the box's solid fraction comes closer to the bulk value.
  EXPECT_GT(trimmed.solid_fraction(), full.solid_fraction());
}

TEST(SequentialDeposition, SameSeedSamePacking) {
  const auto a = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 2000, 21);
  const auto b = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 2000, 21);
  const auto c = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 2000, 22);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.center[i], b.center[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
  }
  EXPECT_NE(a.center[0], c.center[0]);
}

TEST(SequentialDeposition, RejectsBadParameters) {
  SequentialDepositionParameters p;
  RandomStream random(1, "packing");
  p.width = 0.5;  // narrower than d_max = 1
  EXPECT_THROW(sequential_deposition<2>(p, random, quiet), InputError);
  p.width = 0;
  p.trim_top = -1;
  EXPECT_THROW(sequential_deposition<2>(p, random, quiet), InputError);
}

}  // namespace
}  // namespace forcechain
