// Verlet list from the hierarchical cell grid (dem/neighbour_search.h), checked against an
// O(N²) search written here, on random polydisperse configurations in 2D and 3D, with
// periodic axes, a Lees–Edwards offset, a shrinking cell and particles outside the box.
#include "dem/neighbour_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"
#include "core/packing_generation.h"
#include "core/random.h"
#include "core/size_distribution.h"

namespace forcechain::dem {
namespace {

template <int dim>
struct Configuration {
  std::vector<Vec<dim>> x;
  std::vector<double> r;
  Box<dim> box;
  double offset = 0;
};

// The translation of image m written out (not through image_shift): the image rows above
// the cell (m_y = 1) slide by +offset along x.
template <int dim>
Vec<dim> shift_of(const std::array<int, dim>& m, const Box<dim>& box, double offset) {
  Vec<dim> s;
  for (int d = 0; d < dim; ++d) s[d] = m[d] * (box.max[d] - box.min[d]);
  s[0] += m[1] * offset;
  return s;
}

template <int dim>
double gap_of(const Configuration<dim>& c, int i, int j, const std::array<int, dim>& m) {
  return (c.x[j] + shift_of<dim>(m, c.box, c.offset) - c.x[i]).norm() - c.r[i] - c.r[j];
}

// Every pair i < j, the nearest image among: on each periodic axis but x, the rounded
// count ± 1; on x, given the y count, the rounded count of the Lees–Edwards-slid x
// difference ± 1 (the nearest image, if within reach, is among these). Listed when its
// gap < skin.
template <int dim>
std::vector<NeighbourPair<dim>> brute_force(const Configuration<dim>& c, double skin) {
  std::vector<NeighbourPair<dim>> out;
  const int n = static_cast<int>(c.x.size());
  const Vec<dim> length = c.box.max - c.box.min;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec<dim> dx = c.x[j] - c.x[i];
      std::array<int, dim> m{}, centre{}, spread{}, best{};
      for (int d = 1; d < dim; ++d)
        if (c.box.periodic[d]) centre[d] = int(std::lround(-dx[d] / length[d])), spread[d] = 1;
      if (c.box.periodic[0]) spread[0] = 1;
      std::array<int, dim> o;
      for (int d = 0; d < dim; ++d) o[d] = -spread[d];
      double best_gap = std::numeric_limits<double>::infinity();
      while (true) {
        for (int d = 1; d < dim; ++d) m[d] = centre[d] + o[d];
        if (c.box.periodic[0])
          m[0] = int(std::lround(-(dx[0] + m[1] * c.offset) / length[0])) + o[0];
        const double g = gap_of<dim>(c, i, j, m);
        if (g < best_gap) best_gap = g, best = m;
        int d = 0;
        while (d < dim && ++o[d] > spread[d]) o[d] = -spread[d], ++d;
        if (d == dim) break;
      }
      if (best_gap < skin) out.push_back({i, j, best});
    }
  return out;
}

template <int dim>
void expect_same_pairs(const std::vector<NeighbourPair<dim>>& expected,
                       const NeighbourList<dim>& list, const std::string& what) {
  ASSERT_EQ(list.pairs().size(), expected.size()) << what;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const auto& a = list.pairs()[k];
    const auto& b = expected[k];
    ASSERT_TRUE(a.i == b.i && a.j == b.j && a.image == b.image)
        << what << ": pair " << k << " is (" << a.i << ", " << a.j << ") , expected (" << b.i
        << ", " << b.j << ")";
  }
  // CSR rows agree with the flat array.
  ASSERT_EQ(list.row_begin(0), 0u);
  for (std::size_t k = 0; k < list.pairs().size(); ++k) {
    const int i = list.pairs()[k].i;
    ASSERT_GE(k, list.row_begin(i));
    ASSERT_LT(k, list.row_begin(i + 1));
  }
}

// Radii uniform by volume in [d_min, d_max]/2, centres uniform in the box grown by
// `outside` box lengths on periodic axes (so some are outside the cell, as in an MD run that
// wraps only at rebuilds). Overlaps are allowed: more pairs, and deep ones.
template <int dim>
Configuration<dim> random_configuration(int n, double ratio, const std::array<bool, dim>& periodic,
                                        double extent, double offset, double outside,
                                        std::uint64_t seed) {
  RandomStream random(seed, "neighbour test");
  SizeDistribution sizes{SizeDistributionKind::uniform_by_volume, 1.0, ratio};
  Configuration<dim> c;
  c.box.min = Vec<dim>::Constant(-0.3 * extent);
  c.box.max = c.box.min + Vec<dim>::Constant(extent);
  c.box.max[0] += 0.25 * extent;  // not a cube
  c.box.periodic = periodic;
  c.offset = offset;
  for (int k = 0; k < n; ++k) {
    Vec<dim> x;
    for (int d = 0; d < dim; ++d) {
      const double a = periodic[d] ? outside : 0;
      const double l = c.box.max[d] - c.box.min[d];
      x[d] = random.uniform(c.box.min[d] - a * l, c.box.max[d] + a * l);
    }
    c.x.push_back(x);
    c.r.push_back(0.5 * sizes.sample_diameter(dim, random));
  }
  return c;
}

// Cell edge for n particles at solid fraction φ (without overlaps), at least 2·(d_max + skin)
// as build() requires on periodic axes.
template <int dim>
double extent_for(int n, double ratio, double fraction, double skin) {
  const SizeDistribution sizes{SizeDistributionKind::uniform_by_volume, 1.0, ratio};
  const double volume = n * ball_volume<dim>(0.5) * sizes.mean_diameter_power(dim, dim) / fraction;
  return std::max(std::pow(volume / 1.25, 1.0 / dim), 2.05 * (ratio + skin));
}

template <int dim>
void check_against_brute_force(int n, double fraction) {
  const double skin = 0.15;
  int seed = 1;
  std::vector<std::array<bool, dim>> axes(3);
  axes[0].fill(false);
  axes[1].fill(true);
  axes[2].fill(false);
  axes[2][0] = true;  // mixed: x periodic only
  for (double ratio : {1.0, 3.0, 10.0})
    for (const auto& periodic : axes)
      for (double outside : {0.0, 0.2}) {
        const std::string what = std::to_string(dim) + "D, ratio " + std::to_string(ratio) +
                                 ", periodic x " + std::to_string(periodic[0]) + ", y " +
                                 std::to_string(periodic[1]) + ", outside " +
                                 std::to_string(outside);
        const double extent = extent_for<dim>(n, ratio, fraction, skin);
        const auto c = random_configuration<dim>(n, ratio, periodic, extent, 0, outside, seed++);
        NeighbourList<dim> list({skin});
        list.build(c.x, c.r, c.box);
        const auto expected = brute_force(c, skin);
        ASSERT_GT(expected.size(), std::size_t(n) / 10) << what;
        expect_same_pairs(expected, list, what);
      }
  // Lees–Edwards: x and y periodic, offsets inside and outside [0, L_x), positive and negative.
  std::array<bool, dim> periodic;
  periodic.fill(true);
  for (double relative_offset : {0.37, -0.81, 1.6})
    for (double ratio : {1.0, 10.0}) {
      const double extent = extent_for<dim>(n, ratio, fraction, skin);
      const double offset = relative_offset * extent;
      const std::string what = std::to_string(dim) + "D Lees–Edwards offset " +
                               std::to_string(offset) + ", ratio " + std::to_string(ratio);
      const auto c = random_configuration<dim>(n, ratio, periodic, extent, offset, 0.2, seed++);
      NeighbourList<dim> list({skin});
      list.build(c.x, c.r, c.box, offset);
      expect_same_pairs(brute_force(c, skin), list, what);
    }
}

TEST(NeighbourList, TwoDimensionalListEqualsBruteForce) {
  // Solid fraction 0.6 were there no overlaps (there are: random centres), or less for the
  // widest sizes, whose cell must be ≥ 2·(d_max + skin) wide.
  check_against_brute_force<2>(1000, 0.6);
}

TEST(NeighbourList, ThreeDimensionalListEqualsBruteForce) {
  check_against_brute_force<3>(700, 0.45);
}

TEST(NeighbourList, SparseLevelsAndAStrayParticleGiveTheBruteForceList) {
  // Many large particles, a few small ones (their level's cells are coarsened to a few per
  // particle) and one particle far away along the non-periodic y axis (a grid over the
  // positions' span, capped in cells).
  Configuration<2> c;
  c.box.max = Vec<2>(60, 40);
  c.box.periodic = {true, false};
  RandomStream random(21, "sparse");
  for (int k = 0; k < 900; ++k) {
    c.x.push_back(Vec<2>(random.uniform(0, 60), random.uniform(0, 40)));
    c.r.push_back(k < 12 ? 0.1 : random.uniform(0.8, 1.0));
  }
  c.x.push_back(Vec<2>(30, 1e7));
  c.r.push_back(0.5);
  NeighbourList<2> list({0.05});
  list.build(c.x, c.r, c.box);
  EXPECT_EQ(list.levels(), 5);
  expect_same_pairs(brute_force(c, 0.05), list, "sparse levels");
}

TEST(NeighbourList, ImageShiftGivesTheBranchOfThePairPlacedInside) {
  // A pair with branch b placed in the middle of the cell, then translated so that j leaves
  // through the top face (and, in 3D, the x and z faces too), j wrapped back by hand (through
  // y the Lees–Edwards image slides by the offset). The list must give the same branch and gap.
  {
    Box<2> box;
    box.min = Vec<2>(-1, 2);
    box.max = Vec<2>(9, 14);
    box.periodic = {true, true};
    const double offset = 3.3;
    const Vec<2> b(0.9, 1.3);
    const Vec<2> ci(8.7, 13.5);  // near the top right corner
    Vec<2> cj = ci + b;          // beyond the top (y 14.8) and the right face (x 9.6)
    cj -= Vec<2>(offset, 12);    // through y: the image below slides back by the offset
    cj[0] += 10 * std::ceil((box.min[0] - cj[0]) / 10);  // through x into [−1, 9)
    ASSERT_TRUE(box.contains(cj));
    NeighbourList<2> list({0.5});
    list.build({ci, cj}, {0.8, 0.9}, box, offset);
    ASSERT_EQ(list.size(), 1u);
    const auto& p = list.pairs()[0];
    const Vec<2> branch = cj + image_shift<2>(p.image, box, offset) - ci;
    EXPECT_NEAR((branch - b).norm(), 0, 1e-12);
    EXPECT_NEAR(branch.norm() - 0.8 - 0.9, b.norm() - 1.7, 1e-12);
    EXPECT_EQ(p.image[1], 1);
  }
  {
    Box<3> box;
    box.max = Vec<3>(6, 7, 8);
    box.periodic = {true, false, true};
    const Vec<3> b(-0.7, 0.2, 1.1);
    const Vec<3> ci(0.3, 3, 7.6);
    const Vec<3> cj = ci + b + Vec<3>(6, 0, -8);  // through the x = 0 and z = 8 faces
    ASSERT_TRUE(box.contains(cj));
    NeighbourList<3> list({0.2});
    list.build({cj, ci}, {0.6, 0.7}, box);  // j first: the pair is listed as (0, 1)
    ASSERT_EQ(list.size(), 1u);
    const auto& p = list.pairs()[0];
    EXPECT_EQ(p.i, 0);
    const Vec<3> branch = ci + image_shift<3>(p.image, box) - cj;  // from particle 0 to 1
    EXPECT_NEAR((branch + b).norm(), 0, 1e-12);
    EXPECT_EQ(p.image, (std::array<int, 3>{1, 0, -1}));
  }
}

TEST(NeighbourList, EveryBuildOfTheSameInputGivesTheSameList) {
  std::array<bool, 3> periodic{true, true, false};
  const auto c = random_configuration<3>(800, 3, periodic, 14, 2.5, 0.2, 7);
  NeighbourList<3> a({0.1}), b({0.1});
  a.build(c.x, c.r, c.box, c.offset);
  b.build(c.x, c.r, c.box, c.offset);
  a.build(c.x, c.r, c.box, c.offset);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.pairs()[k].i, b.pairs()[k].i);
    EXPECT_EQ(a.pairs()[k].j, b.pairs()[k].j);
    EXPECT_EQ(a.pairs()[k].image, b.pairs()[k].image);
  }
}

// Every pair in contact now (gap < 0, brute force) is in the list, with the image that
// gives its gap.
template <int dim>
void expect_contacts_listed(const Configuration<dim>& c, const NeighbourList<dim>& list,
                            const std::string& what) {
  for (const auto& q : brute_force(c, 0.0)) {
    const auto begin = list.pairs().begin() + list.row_begin(q.i);
    const auto end = list.pairs().begin() + list.row_begin(q.i + 1);
    const auto it = std::find_if(begin, end, [&](const auto& p) { return p.j == q.j; });
    ASSERT_TRUE(it != end) << what << ": contact (" << q.i << ", " << q.j << ") not listed";
    EXPECT_NEAR(gap_of<dim>(c, q.i, q.j, it->image), gap_of<dim>(c, q.i, q.j, q.image), 1e-12)
        << what;
  }
}

TEST(NeighbourList, NeedsRebuildAfterAMoveOfHalfTheSkin) {
  const double skin = 0.2;
  std::array<bool, 2> periodic{true, false};
  auto c = random_configuration<2>(600, 3, periodic, 22, 0, 0, 11);
  NeighbourList<2> list({skin});
  list.build(c.x, c.r, c.box);
  EXPECT_FALSE(list.needs_rebuild(c.x));
  RandomStream random(3, "moves");
  auto moved = c;
  for (auto& x : moved.x) {
    const double angle = random.uniform(0, 2 * M_PI);
    x += 0.49 * skin * Vec<2>(std::cos(angle), std::sin(angle));
  }
  EXPECT_FALSE(list.needs_rebuild(moved.x)) << "every particle moved 0.49 skin";
  expect_contacts_listed(moved, list, "after moves of 0.49 skin");
  moved.x[123] = c.x[123] + 0.51 * skin * (moved.x[123] - c.x[123]).normalized();
  EXPECT_TRUE(list.needs_rebuild(moved.x)) << "one particle moved 0.51 skin";
  EXPECT_TRUE(list.update(moved.x, moved.r, moved.box));
  expect_same_pairs(brute_force(moved, skin), list, "after the rebuild");
  EXPECT_FALSE(list.update(moved.x, moved.r, moved.box));
  EXPECT_EQ(list.builds(), 2u);
}

TEST(NeighbourList, ContactsStayListedUntilARebuildIsAsked) {
  // A random walk of every particle (steps of skin/20) while, in 2D, the cell shrinks
  // (compaction, affine remap of the positions) and the Lees–Edwards offset grows: at each
  // step either the list still holds every contact, or needs_rebuild says so.
  const double skin = 0.25;
  std::array<bool, 2> periodic{true, true};
  auto c = random_configuration<2>(400, 10, periodic, 30, 1.0, 0.1, 5);
  NeighbourList<2> list({skin});
  list.build(c.x, c.r, c.box, c.offset);
  RandomStream random(9, "walk");
  int rebuilds = 0;
  for (int step = 0; step < 120; ++step) {
    const Vec<2> centre = 0.5 * (c.box.min + c.box.max);
    const double factor = 1 - 2e-4;
    for (auto& x : c.x) {
      x = centre + factor * (x - centre);
      const double angle = random.uniform(0, 2 * M_PI);
      x += 0.05 * skin * Vec<2>(std::cos(angle), std::sin(angle));
    }
    c.box.min = centre + factor * (c.box.min - centre);
    c.box.max = centre + factor * (c.box.max - centre);
    c.offset += 0.01 * skin;
    if (list.needs_rebuild(c.x, c.box, c.offset)) {
      list.build(c.x, c.r, c.box, c.offset);
      ++rebuilds;
      expect_same_pairs(brute_force(c, skin), list, "rebuild at step " + std::to_string(step));
    } else {
      expect_contacts_listed(c, list, "step " + std::to_string(step));
    }
  }
  // Each step moves a particle by ≤ 0.05 skin + 2e-4·(half the cell ≈ 17) ≈ 0.0159 and
  // the images by ≈ 0.0025 + 0.0086: a rebuild every few steps, not every step.
  EXPECT_GT(rebuilds, 5);
  EXPECT_LT(rebuilds, 60);
}

TEST(NeighbourList, RejectsCellsTooSmallForOneImageAndLeesEdwardsWithoutPeriodicAxes) {
  NeighbourList<2> list({0.1});
  Box<2> box;
  box.max = Vec<2>(4.1, 10);
  box.periodic = {true, false};
  const std::vector<Vec<2>> x{Vec<2>(1, 1), Vec<2>(3, 1)};
  EXPECT_THROW(list.build(x, {1.0, 1.0}, box), InputError);  // 4.1 < 2·(2 + 0.1)
  box.max[0] = 4.2;
  EXPECT_NO_THROW(list.build(x, {1.0, 1.0}, box));
  EXPECT_THROW(list.build(x, {1.0, 1.0}, box, 0.5), InputError);
  EXPECT_THROW(list.build(x, {1.0, -1.0}, box), InputError);
  EXPECT_THROW(NeighbourList<2>({-0.1}), InputError);
}

// ---------------------------------------------------------------------------------------
// Cost
// ---------------------------------------------------------------------------------------

// Candidates a uniform grid with cells of the largest interaction size would check: for each
// particle, the others in its 3^dim cells (distinct cells, wrapped: the box is periodic),
// halved (each pair once).
template <int dim>
double uniform_grid_checks(const Packing<dim>& p, double skin) {
  const double h = 2 * p.max_radius() + skin;
  std::array<long, dim> n;
  long cells = 1;
  for (int d = 0; d < dim; ++d)
    n[d] = std::max<long>(1, long(std::floor(p.box.extent()[d] / h))), cells *= n[d];
  std::vector<long> count(cells, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    long c = 0;
    for (int d = dim - 1; d >= 0; --d) {
      const long k = long(std::floor((p.center[i][d] - p.box.min[d]) / p.box.extent()[d] * n[d]));
      c = c * n[d] + std::clamp<long>(k, 0, n[d] - 1);
    }
    ++count[c];
  }
  double total = 0;
  for (long c = 0; c < cells; ++c) {
    std::array<long, dim> k;
    long rest = c;
    for (int d = 0; d < dim; ++d) k[d] = rest % n[d], rest /= n[d];
    std::vector<long> around;
    std::array<long, dim> o;
    o.fill(-1);
    while (true) {
      long e = 0;
      for (int d = dim - 1; d >= 0; --d) e = e * n[d] + ((k[d] + o[d]) % n[d] + n[d]) % n[d];
      if (std::find(around.begin(), around.end(), e) == around.end()) around.push_back(e);
      int d = 0;
      while (d < dim && ++o[d] > 1) o[d] = -1, ++d;
      if (d == dim) break;
    }
    for (long e : around) total += double(count[c]) * (count[e] - (e == c ? 1 : 0));
  }
  return total / 2;
}

template <int dim>
void check_cost_is_linear(const std::vector<std::size_t>& sizes, double solid_fraction,
                          double bound) {
  const Reporter quiet(true);
  for (double ratio : {1.0, 3.0, 10.0}) {
    const double skin = 0.1;  // a tenth of the smallest diameter
    std::vector<double> per_particle;
    for (std::size_t n : sizes) {
      RandomSequentialAdditionParameters p;
      p.sizes = {
          ratio == 1 ? SizeDistributionKind::monodisperse : SizeDistributionKind::uniform_by_volume,
          1.0, ratio};
      p.target_solid_fraction = solid_fraction;
      // Box volume for n particles: n ⟨v⟩ / φ.
      const double mean_volume = ball_volume<dim>(0.5) * p.sizes.mean_diameter_power(dim, dim);
      // Periodic: no walls, so no boundary layer of fewer neighbours at small N.
      Box<dim> box;
      box.max = Vec<dim>::Constant(std::pow(n * mean_volume / solid_fraction, 1.0 / dim));
      box.periodic.fill(true);
      RandomStream random(n, "cost");
      const auto packing = random_sequential_addition(box, p, random, quiet);
      ASSERT_GT(packing.size(), 0.9 * n);
      NeighbourList<dim> list({skin});
      list.build(packing.center, packing.radius, packing.box);
      const double checks = double(list.candidate_checks()) / packing.size();
      per_particle.push_back(checks);
      const double uniform = uniform_grid_checks(packing, skin) / packing.size();
      std::printf(
          "%dD d_max/d_min %4.1f  N %7zu  levels %d  checks/particle %6.2f  "
          "pairs/particle %5.2f  uniform grid %8.2f\n",
          dim, ratio, packing.size(), list.levels(), checks, double(list.size()) / packing.size(),
          uniform);
      EXPECT_LT(checks, bound) << "ratio " << ratio << ", N " << packing.size();
      if (ratio == 10) {
        EXPECT_LT(checks, uniform / 4) << "N " << packing.size();
      }
    }
    // Bounded as N grows: the largest N costs no more per particle than the smallest, up to
    // sampling (the few largest particles of a small sample), 15 %.
    EXPECT_LT(per_particle.back(), 1.15 * per_particle.front()) << "ratio " << ratio;
  }
}

TEST(NeighbourList, TwoDimensionalCostPerParticleIsBoundedInN) {
  check_cost_is_linear<2>({1000, 4000, 16000}, 0.45, 40);
}

TEST(NeighbourList, ThreeDimensionalCostPerParticleIsBoundedInN) {
  check_cost_is_linear<3>({1000, 4000, 16000}, 0.3, 120);
}

}  // namespace
}  // namespace forcechain::dem
