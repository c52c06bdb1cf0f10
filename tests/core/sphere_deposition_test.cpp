// Sequential deposition of spheres (core/sphere_deposition.h, sequential_deposition<3>): the
// motion's pieces against independent constructions (Dykstra's projection on the cone of
// admissible directions, brute-force search along the arcs, forces solved at points), and
// the deposited heaps against brute-force geometry computed here from the final packings.
#include "core/sphere_deposition.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/errors.h"
#include "core/packing_generation.h"

namespace forcechain {
namespace {

using deposition::Arc;
using deposition::Constraint;
using deposition::Descent;
using V3 = Vec<3>;

const Reporter quiet(true);
const V3 gravity(0, -1, 0);

// ---------------------------------------------------------------------------------------
// The motion's pieces
// ---------------------------------------------------------------------------------------

// Projection of g on the cone {d : n_i·d ≥ 0} by Dykstra's alternating projections on the
// half-spaces (it converges to the projection on their intersection), independent of the
// active-set enumeration of `descent`.
V3 dykstra_projection(const std::vector<V3>& normals, const V3& g) {
  V3 x = g;
  std::vector<V3> correction(normals.size(), V3::Zero());
  for (int sweep = 0; sweep < 200000; ++sweep) {
    const V3 before = x;
    for (std::size_t i = 0; i < normals.size(); ++i) {
      const V3 y = x + correction[i];
      const double s = normals[i].dot(y);
      const V3 projected = s < 0 ? V3(y - s * normals[i]) : y;
      correction[i] = y - projected;
      x = projected;
    }
    if ((x - before).norm() < 1e-15 && sweep > 10) break;
  }
  return x;
}

V3 random_unit(RandomStream& random) {
  while (true) {
    const V3 v(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    if (v.norm() > 0.1 && v.norm() <= 1) return v.normalized();
  }
}

TEST(SphereDescent, IsTheProjectionOfGravityOnTheAdmissibleCone) {
  // 2000 random sets of 1–4 support normals: `descent` (held, or the unit direction of the
  // projection) against Dykstra's projection. Skipped: sets with nearly dependent normals
  // (a triple's determinant or a pair's cross product below 0.05), where Dykstra crawls and
  // stops short of the projection, and sets whose projection is within 1e-4 of zero but not
  // zero, where the direction is ill-conditioned. Direction tolerance 1e-6: Dykstra stops
  // at 1e-15 per sweep, far below.
  RandomStream random(3, "test");
  int held = 0, moving = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int m = 1 + trial % 4;
    std::vector<V3> normals;
    for (int i = 0; i < m; ++i) normals.push_back(random_unit(random));
    bool dependent = false;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        dependent |= normals[i].cross(normals[j]).norm() < 0.05;
        for (int k = j + 1; k < m; ++k)
          dependent |= std::abs(normals[i].dot(normals[j].cross(normals[k]))) < 0.05;
      }
    if (dependent) continue;
    const V3 reference = dykstra_projection(normals, gravity);
    if (reference.norm() > 1e-9 && reference.norm() < 1e-4) continue;
    const Descent step = deposition::descent(normals);
    if (reference.norm() <= 1e-9) {
      EXPECT_EQ(step.motion, Descent::Motion::held) << "trial " << trial;
      ++held;
      continue;
    }
    ++moving;
    ASSERT_NE(step.motion, Descent::Motion::held) << "trial " << trial;
    EXPECT_NEAR((step.direction - reference.normalized()).norm(), 0, 1e-6) << "trial " << trial;
    // The kept supports are those the projection slides on (n·d = 0).
    for (int i = 0; i < m; ++i) {
      const bool kept = i == step.a || i == step.b;
      if (kept) EXPECT_NEAR(normals[i].dot(reference.normalized()), 0, 1e-6) << "trial " << trial;
    }
    const int expected_kept = step.motion == Descent::Motion::fall          ? 0
                              : step.motion == Descent::Motion::roll_on_one ? 1
                                                                            : 2;
    EXPECT_EQ((step.a >= 0) + (step.b >= 0), expected_kept);
  }
  EXPECT_GT(held, 100);  // both outcomes are exercised
  EXPECT_GT(moving, 500);
}

TEST(SphereDescent, RestsOnThreeSupportsAroundTheVerticalOnly) {
  // Three spheres below at azimuths 0, 120°, 240° hold the sphere; tilted so the vertical
  // leaves their triangle, they do not.
  auto normals_at = [](double polar, double tilt) {
    std::vector<V3> n;
    for (int k = 0; k < 3; ++k) {
      const double phi = 2 * M_PI * k / 3;
      const V3 v(std::sin(polar) * std::cos(phi), std::cos(polar), std::sin(polar) * std::sin(phi));
      // rotate about z by `tilt`
      n.push_back(V3(std::cos(tilt) * v.x() - std::sin(tilt) * v.y(),
                     std::sin(tilt) * v.x() + std::cos(tilt) * v.y(), v.z()));
    }
    return n;
  };
  // Tilting the normals by t about z is tilting the vertical by −t: it leaves the spherical
  // triangle (vertices at polar angle 0.6) through vertex 0 at t = 0.6, and through the
  // opposite edge, whose midpoint lies at polar angle atan(sin 0.6 / (2 cos 0.6)) = 0.3295,
  // at t = −0.3295.
  EXPECT_EQ(deposition::descent(normals_at(0.6, 0)).motion, Descent::Motion::held);
  EXPECT_EQ(deposition::descent(normals_at(0.6, 0.58)).motion, Descent::Motion::held);
  EXPECT_NE(deposition::descent(normals_at(0.6, 0.62)).motion, Descent::Motion::held);
  EXPECT_EQ(deposition::descent(normals_at(0.6, -0.32)).motion, Descent::Motion::held);
  EXPECT_NE(deposition::descent(normals_at(0.6, -0.34)).motion, Descent::Motion::held);
  // The floor alone holds; a wall alone lets the sphere fall.
  EXPECT_EQ(deposition::descent({V3::UnitY()}).motion, Descent::Motion::held);
  EXPECT_EQ(deposition::descent({V3::UnitX()}).motion, Descent::Motion::fall);
}

// Normal forces λ_i ≥ 0 balancing the normal part of −g on the supports at the centre x
// moving along `tangent`: least squares on the normals (Gram system), solved here directly.
std::pair<double, double> forces_on_two(const V3& n_a, const V3& n_b) {
  const V3 up(0, 1, 0);
  const double c = n_a.dot(n_b), ra = n_a.dot(up), rb = n_b.dot(up);
  return {(ra - c * rb) / (1 - c * c), (rb - c * ra) / (1 - c * c)};
}

TEST(SphereRoll, OnOneSphereFollowsTheMeridianToTheEquator) {
  const Constraint s{true, V3(1, 2, 3), V3::Zero(), 1.5};
  const V3 x = s.point + 1.5 * V3(0.3, 0.8, -0.2).normalized();
  const Arc arc = deposition::roll_on_one(x, s);
  EXPECT_NEAR((arc.at(0) - x).norm(), 0, 1e-14);
  // Every point on the sphere of centres, in the vertical plane through x and c_s.
  const V3 plane_normal = (x - s.point).cross(V3::UnitY()).normalized();
  for (double f : {0.0, 0.3, 0.7, 1.0}) {
    const V3 p = arc.at(f * arc.end);
    EXPECT_NEAR((p - s.point).norm(), 1.5, 1e-12);
    EXPECT_NEAR((p - s.point).dot(plane_normal), 0, 1e-12);
  }
  // Ends at the equator (height of c_s), below the start, moving downhill.
  EXPECT_NEAR(arc.at(arc.end).y(), s.point.y(), 1e-12);
  EXPECT_LT(arc.at(1e-3).y(), x.y());
  // The start direction is the steepest descent g − (g·n) n.
  const V3 n = (x - s.point).normalized();
  EXPECT_NEAR((arc.e2 - (gravity - gravity.dot(n) * n).normalized()).norm(), 0, 1e-12);
}

TEST(SphereRoll, OnTwoSupportsKeepsBothAndEndsWhereAForceVanishes) {
  RandomStream random(5, "test");
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Two supports below a centre touching both: spheres a, b (b a wall on odd trials).
    const Constraint a{true, V3(random.uniform(-1, 1), 0, random.uniform(-1, 1)), V3::Zero(),
                       random.uniform(0.8, 1.5)};
    Constraint b;
    if (trial % 2 == 0)
      b = {true, V3(random.uniform(-1, 1), random.uniform(-0.5, 0.5), random.uniform(-1, 1)),
           V3::Zero(), random.uniform(0.8, 1.5)};
    else
      b = {false, V3(a.point.x() - random.uniform(0, 1) * a.reach, 0, 0), V3::UnitX(), 0.4};
    // A point on both: intersect the circle of centres with a random half-plane.
    V3 axis, centre;
    double rho;
    if (b.sphere) {
      const double D = (b.point - a.point).norm();
      if (D >= a.reach + b.reach || D <= std::abs(a.reach - b.reach)) continue;
      axis = (b.point - a.point) / D;
      const double along = (a.reach * a.reach - b.reach * b.reach + D * D) / (2 * D);
      centre = a.point + along * axis;
      rho = std::sqrt(a.reach * a.reach - along * along);
    } else {
      axis = V3::UnitX();
      const double offset = a.point.x() - b.point.x() - b.reach;
      if (std::abs(offset) >= a.reach) continue;
      centre = a.point - offset * axis;
      rho = std::sqrt(a.reach * a.reach - offset * offset);
    }
    const V3 u = axis.unitOrthogonal(), w = axis.cross(u);
    const double t = random.uniform(0, 2 * M_PI);
    const V3 x = centre + rho * (std::cos(t) * u + std::sin(t) * w);
    const V3 n_a = a.normal_at(x), n_b = b.normal_at(x);
    const auto [la, lb] = forces_on_two(n_a, n_b);
    const V3 tangent = n_a.cross(n_b).normalized();
    if (la <= 1e-3 || lb <= 1e-3 || std::abs(tangent.y()) < 1e-3) continue;
    const V3 direction = tangent.y() < 0 ? tangent : V3(-tangent);
    const Arc arc = deposition::roll_on_two(x, a, b, direction);
    ++checked;
    EXPECT_NEAR((arc.at(0) - x).norm(), 0, 1e-12);
    EXPECT_GT(arc.end, 0);
    for (double f : {0.25, 0.5, 1.0}) {
      const V3 p = arc.at(f * arc.end);
      EXPECT_NEAR(a.gap(p), 0, 1e-12);
      EXPECT_NEAR(b.gap(p), 0, 1e-12);
      EXPECT_LT(p.y(), x.y());  // it descends
      const auto [fa, fb] = forces_on_two(a.normal_at(p), b.normal_at(p));
      if (f < 1) {
        EXPECT_GT(fa, -1e-9);
        EXPECT_GT(fb, -1e-9);
      }
    }
    // At the end the support named leaves with zero force (or: the lowest point).
    const V3 p = arc.at(arc.end);
    const auto [fa, fb] = forces_on_two(a.normal_at(p), b.normal_at(p));
    if (arc.leaves == 0) EXPECT_NEAR(fa, 0, 1e-9);
    if (arc.leaves == 1) EXPECT_NEAR(fb, 0, 1e-9);
    if (arc.leaves < 0) EXPECT_NEAR(arc.at(arc.end + 1e-4).y(), p.y(), 1e-7);
  }
  EXPECT_GT(checked, 30);
}

TEST(SphereRoll, FirstContactIsTheFirstTouchAlongTheArc) {
  // Spheres and planes placed at random near an arc: the closed-form first contact against
  // a search along the arc (10⁵ steps, then bisection to 1e-13 rad) of the first φ where the
  // gap turns negative. Tolerance 1e-9 rad: the crossing is transversal except in grazing
  // cases, where the closed form's acos loses half the digits (1e-8).
  RandomStream random(9, "test");
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Constraint s{true, V3::Zero(), V3::Zero(), 2.0};
    const V3 x = 2.0 * V3(random.uniform(-0.5, 0.5), 1, random.uniform(-0.5, 0.5)).normalized();
    const Arc arc = deposition::roll_on_one(x, s);
    Constraint c;
    if (trial % 3 == 2)
      c = {false, V3(random.uniform(0.5, 2.5), 0, 0), -V3::UnitX(), 0};
    else
      c = {true,
           arc.at(random.uniform(0, arc.end)) + random_unit(random) * random.uniform(0.5, 1.5),
           V3::Zero(), 1.0};
    if (c.gap(x) <= 1e-6) continue;  // the arc must start outside
    double reference = std::numeric_limits<double>::infinity();
    const int steps = 100000;
    for (int k = 1; k <= steps; ++k) {
      const double phi = arc.end * k / steps;
      if (c.gap(arc.at(phi)) < 0) {
        double lo = arc.end * (k - 1) / steps, hi = phi;
        while (hi - lo > 1e-13) {
          const double mid = 0.5 * (lo + hi);
          (c.gap(arc.at(mid)) < 0 ? hi : lo) = mid;
        }
        reference = hi;
        break;
      }
    }
    const double phi = deposition::first_contact(arc, c, false);
    if (std::isinf(reference)) {
      // No crossing found; a grazing one between two steps would be below 1e-10 deep.
      if (!std::isinf(phi)) EXPECT_GT(c.gap(arc.at(phi)), -1e-9);
      ++misses;
    } else {
      EXPECT_NEAR(phi, reference, 1e-8) << "trial " << trial;
      EXPECT_NEAR(c.gap(arc.at(phi)), 0, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 20);
}

// ---------------------------------------------------------------------------------------
// Deposited heaps
// ---------------------------------------------------------------------------------------

// The heap in the frame it is built in, y up: sequential_deposition<3> hands it over with z up
// (forcechain's vertical), y and z traded; the checks below read it y up.
Packing<3> y_up(Packing<3> p) {
  for (auto& c : p.center) std::swap(c[1], c[2]);
  std::swap(p.box.min[1], p.box.min[2]);
  std::swap(p.box.max[1], p.box.max[2]);
  return p;
}

Packing<3> deposit(SizeDistribution sizes, std::size_t n, std::uint64_t seed, double width = 0,
                   double depth = 0) {
  SequentialDepositionParameters p;
  p.sizes = sizes;
  p.particles = n;
  p.width = width;
  p.depth = depth;
  RandomStream random(seed, "packing");
  return y_up(sequential_deposition<3>(p, random, quiet));
}

// Smallest gap / d over all pairs (d the smaller diameter), brute force O(N²).
double smallest_relative_gap(const Packing<3>& p) {
  double smallest = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double gap = (p.center[j] - p.center[i]).norm() - p.radius[i] - p.radius[j];
      smallest = std::min(smallest, gap / (2 * std::min(p.radius[i], p.radius[j])));
    }
  return smallest;
}

// Every sphere inside the side walls and above the floor, to 1e-9 d.
std::size_t outside_box(const Packing<3>& p) {
  std::size_t outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const V3 c = p.center[i];
    const double r = p.radius[i], tolerance = 2e-9 * r;
    if (c.y() - r < -tolerance || c.x() - r < -tolerance || c.z() - r < -tolerance ||
        c.x() + r > p.box.max.x() + tolerance || c.z() + r > p.box.max.z() + tolerance)
      ++outside;
  }
  return outside;
}

struct StabilityCheck {
  std::size_t on_floor = 0, on_three = 0, unstable = 0, against_walls = 0, against_higher = 0;
};

// Sphere i rests on the floor, or on three supports — spheres placed before it (the packing
// keeps the placement order) touching it (gap ≤ 1e-9 d), or walls it touches — such that the
// vertical through its centre pierces the triangle of the three support points, below the
// centre: its horizontal projection lies in the projected triangle (to 1e-9 d), and the
// triangle's point there is lower than the centre (by more than 1e-9 d). For supports below
// the centre the second condition holds by itself; it admits a support whose centre is a
// little higher (or a wall) that pushes the sphere sideways onto the others, as a wall does.
StabilityCheck check_stability(const Packing<3>& p) {
  StabilityCheck check;
  const double width = p.box.max.x(), depth = p.box.max.z();
  std::vector<std::vector<std::pair<V3, bool>>> supports(p.size());  // point, centre higher
  for (const auto& pair : near_pairs(p, 2e-9 * p.max_radius())) {
    const int lower = std::min(pair.i, pair.j), upper = std::max(pair.i, pair.j);
    if (pair.gap > 2e-9 * p.radius[upper]) continue;
    const V3 n = (p.center[upper] - p.center[lower]).normalized();
    supports[upper].push_back(
        {V3(p.center[upper] - p.radius[upper] * n), p.center[lower].y() > p.center[upper].y()});
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const V3 c = p.center[i];
    const double r = p.radius[i], tolerance = 2e-9 * r;
    if (c.y() - r <= tolerance) {
      ++check.on_floor;
      continue;
    }
    auto& s = supports[i];
    const std::size_t spheres = s.size();
    if (c.x() - r <= tolerance) s.push_back({V3(0, c.y(), c.z()), false});
    if (width - c.x() - r <= tolerance) s.push_back({V3(width, c.y(), c.z()), false});
    if (c.z() - r <= tolerance) s.push_back({V3(c.x(), c.y(), 0), false});
    if (depth - c.z() - r <= tolerance) s.push_back({V3(c.x(), c.y(), depth), false});
    const Vec<2> q(c.x(), c.z());
    auto plan = [](const V3& v) { return Vec<2>(v.x(), v.z()); };
    auto cross = [](const Vec<2>& a, const Vec<2>& b) { return a.x() * b.y() - a.y() * b.x(); };
    auto pierced_below = [&](const V3& a3, const V3& b3, const V3& e3) {
      const Vec<2> a = plan(a3), b = plan(b3), e = plan(e3);
      const double area = cross(b - a, e - a);
      if (area == 0) return false;
      // Barycentric coordinates of q; each is (signed distance to an edge)·|edge|/area.
      const double mu_a = cross(e - b, q - b) / area, mu_b = cross(a - e, q - e) / area,
                   mu_e = cross(b - a, q - a) / area;
      const double slack_a = tolerance * (e - b).norm() / std::abs(area),
                   slack_b = tolerance * (a - e).norm() / std::abs(area),
                   slack_e = tolerance * (b - a).norm() / std::abs(area);
      if (mu_a < -slack_a || mu_b < -slack_b || mu_e < -slack_e) return false;
      return mu_a * a3.y() + mu_b * b3.y() + mu_e * e3.y() < c.y() - tolerance;
    };
    int found = -1;
    for (std::size_t a = 0; a < s.size() && found < 0; ++a)
      for (std::size_t b = a + 1; b < s.size() && found < 0; ++b)
        for (std::size_t e = b + 1; e < s.size() && found < 0; ++e)
          if (pierced_below(s[a].first, s[b].first, s[e].first))
            found = (a >= spheres || b >= spheres || e >= spheres) ? 1
                    : (s[a].second || s[b].second || s[e].second)  ? 2
                                                                   : 0;
    if (found < 0) {
      ++check.unstable;
      continue;
    }
    ++check.on_three;
    if (found == 1) ++check.against_walls;
    if (found == 2) ++check.against_higher;
  }
  return check;
}

// Volume of the spheres inside the window [lo, hi] over the window volume: spheres wholly
// inside count exactly, those cut by a face by a midpoint rule over (x, y) of the z-chord
// clipped to the window (200 × 200 cells: relative error ~1e-3 on each cut sphere's
// volume, ~1e-5 on the fraction, far below the seed-to-seed scatter).
double window_solid_fraction(const Packing<3>& p, const V3& lo, const V3& hi) {
  double volume = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const V3 c = p.center[i];
    const double r = p.radius[i];
    if (((c.array() + r) <= lo.array()).any() || ((c.array() - r) >= hi.array()).any()) continue;
    if (((c.array() - r) >= lo.array()).all() && ((c.array() + r) <= hi.array()).all()) {
      volume += 4.0 / 3.0 * M_PI * r * r * r;
      continue;
    }
    const int cells = 200;
    const double x0 = std::max(lo.x(), c.x() - r), x1 = std::min(hi.x(), c.x() + r);
    const double y0 = std::max(lo.y(), c.y() - r), y1 = std::min(hi.y(), c.y() + r);
    const double dx = (x1 - x0) / cells, dy = (y1 - y0) / cells;
    for (int a = 0; a < cells; ++a)
      for (int b = 0; b < cells; ++b) {
        const double x = x0 + (a + 0.5) * dx - c.x(), y = y0 + (b + 0.5) * dy - c.y();
        const double h2 = r * r - x * x - y * y;
        if (h2 <= 0) continue;
        const double half = std::sqrt(h2);
        volume += std::max(0.0, std::min(hi.z(), c.z() + half) - std::max(lo.z(), c.z() - half)) *
                  dx * dy;
      }
  }
  return volume / (hi - lo).prod();
}

// The lowest point of the heap's surface: minimum over columns d wide in x and z of the
// highest sphere top (computed here, independently of the generator's trim).
double surface_minimum(const Packing<3>& p, double column) {
  const int nx = std::max(1, int(p.box.max.x() / column)),
            nz = std::max(1, int(p.box.max.z() / column));
  std::vector<double> top(nx * nz, -1e300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int kx = std::min(nx - 1, int(std::max(0.0, p.center[i].x()) / p.box.max.x() * nx));
    const int kz = std::min(nz - 1, int(std::max(0.0, p.center[i].z()) / p.box.max.z() * nz));
    top[kz * nx + kx] = std::max(top[kz * nx + kx], p.center[i].y() + p.radius[i]);
  }
  double lowest = 1e300;
  for (double t : top)
    if (t > -1e300) lowest = std::min(lowest, t);
  return lowest;
}

// The bulk: 2 d_max from the floor and the side walls, 2 d_max below the surface's lowest point.
double bulk_solid_fraction(const Packing<3>& p, double d_max) {
  const double margin = 2 * d_max;
  return window_solid_fraction(
      p, V3(margin, margin, margin),
      V3(p.box.max.x() - margin, surface_minimum(p, d_max) - margin, p.box.max.z() - margin));
}

void expect_valid_heap(const Packing<3>& p) {
  // Gap ≥ −1e-9 d: the tangencies are closed forms, exact to rounding (~1e-15 d).
  EXPECT_GE(smallest_relative_gap(p), -1e-9);
  EXPECT_EQ(outside_box(p), 0u);
  const auto check = check_stability(p);
  EXPECT_EQ(check.unstable, 0u);
  EXPECT_EQ(check.on_floor + check.on_three, p.size());
  std::printf(
      "%zu spheres: %zu on the floor, %zu on three supports (%zu with a wall, %zu with a "
      "higher neighbour), %zu unstable\n",
      p.size(), check.on_floor, check.on_three, check.against_walls, check.against_higher,
      check.unstable);
}

TEST(SphereDeposition, MonodisperseIsOverlapFreeAndEverySphereRestsOnThree) {
  const auto p = deposit({SizeDistributionKind::monodisperse, 1, 1}, 3000, 1);
  ASSERT_EQ(p.size(), 3000u);
  expect_valid_heap(p);
}

TEST(SphereDeposition, PolydisperseIsOverlapFreeAndEverySphereRestsOnThree) {
  const auto p = deposit({SizeDistributionKind::uniform_by_volume, 1, 3}, 3000, 2);
  ASSERT_EQ(p.size(), 3000u);
  expect_valid_heap(p);
}

TEST(SphereDeposition, NarrowBoxUsesTheWallsAsSupports) {
  // W = D = 3 d_max: many spheres rest against a wall or in a corner; all must be held.
  const auto p = deposit({SizeDistributionKind::uniform_by_number, 1, 2}, 600, 3, 6.0, 6.0);
  EXPECT_EQ(p.box.max.x(), 6.0);
  EXPECT_EQ(p.box.max.z(), 6.0);
  expect_valid_heap(p);
  EXPECT_GT(check_stability(p).against_walls, 100u);
}

TEST(SphereDeposition, BulkSolidFractionIsThatOfSequentialDeposition) {
  // Visscher & Bolsterli, Nature 239 (1972) 504: sequential (steepest-descent) deposition of
  // equal spheres packs to ρ = 0.582 in the bulk. The window lies 2 d from the floor and the
  // walls and 2 d below the lowest point of the surface. Measured here over seeds 1–20 with
  // 10 000 spheres: 0.5836, seed-to-seed standard deviation 0.0008 (2000 spheres: 0.5854 ±
  // 0.0032; 100 000: 0.5823 ± 0.0001: the small heaps' excess is the walls' layering). The
  // band ±0.006 is the finite-size excess (0.002) plus five standard deviations.
  for (std::uint64_t seed : {1, 2}) {
    const auto p = deposit({SizeDistributionKind::monodisperse, 1, 1}, 10000, seed);
    const double rho = bulk_solid_fraction(p, 1);
    EXPECT_NEAR(rho, 0.582, 0.006);
    RecordProperty("bulk_solid_fraction_seed" + std::to_string(seed), std::to_string(rho));
    std::printf("seed %d: bulk solid fraction of deposited spheres %.4f\n", int(seed), rho);
  }
}

TEST(SphereDeposition, CubicHeapAndTrimmedTop) {
  SequentialDepositionParameters params;
  params.sizes = {SizeDistributionKind::uniform_by_volume, 1, 2};
  params.particles = 4000;
  RandomStream a(9, "packing"), b(9, "packing");
  const auto full = y_up(sequential_deposition<3>(params, a, quiet));
  double top = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    top = std::max(top, full.center[i].y() + full.radius[i]);
  EXPECT_DOUBLE_EQ(full.box.max.y(), top);
  EXPECT_EQ(full.box.min, V3::Zero());
  // W = D from ρ = 0.58: W³ = N π⟨d³⟩/6/0.58 (⟨d³⟩ = 2 d_min² d_max²/(d_min + d_max) for
  // P(d) ∝ d⁻³), the mean height of a heap of that fraction: it lies between the lowest point
  // of the mounded surface and the top.
  const double side = std::cbrt(4000 * M_PI / 6 * (2.0 * 4 / 3) / 0.58);
  EXPECT_NEAR(full.box.max.x(), side, 1e-12 * side);
  EXPECT_EQ(full.box.max.x(), full.box.max.z());
  EXPECT_LT(surface_minimum(full, 2), side);
  EXPECT_GT(full.box.max.y(), side);
  std::printf("heap: lowest surface point %.3f, width %.3f, top %.3f\n", surface_minimum(full, 2),
              side, full.box.max.y());

  params.trim_top = 1.5;
  const auto trimmed = y_up(sequential_deposition<3>(params, b, quiet));
  const double surface = surface_minimum(full, 2);
  EXPECT_LT(surface, full.box.max.y());
  EXPECT_NEAR(trimmed.box.max.y(), surface - 1.5 * 2, 1e-12);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < full.size(); ++i)
    if (full.center[i].y() <= trimmed.box.max.y()) ++kept;
  EXPECT_EQ(trimmed.size(), kept);
  EXPECT_LT(trimmed.size(), full.size());
  EXPECT_GT(trimmed.solid_fraction(), full.solid_fraction());
}

TEST(SphereDeposition, TheHeapGrowsAlongZ) {
  // z is vertical in 3D: every sphere above the floor z = 0, the box's top the heap's, the
  // depth along y.
  SequentialDepositionParameters params;
  params.sizes = {SizeDistributionKind::monodisperse, 1, 1};
  params.particles = 500;
  params.depth = 5;
  RandomStream random(3, "packing");
  const auto p = sequential_deposition<3>(params, random, quiet);
  double top = 0, lowest = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    top = std::max(top, p.center[i].z() + p.radius[i]);
    lowest = std::min(lowest, p.center[i].z() - p.radius[i]);
  }
  EXPECT_DOUBLE_EQ(p.box.max.z(), top);
  EXPECT_NEAR(lowest, 0.0, 1e-9);  // the first sphere rests on the floor
  EXPECT_EQ(p.box.max.y(), 5.0);
}

TEST(SphereDeposition, DepthAloneSetsTheWidthToTheExpectedHeight) {
  const auto p = deposit({SizeDistributionKind::monodisperse, 1, 1}, 2000, 4, 0, 8.0);
  EXPECT_EQ(p.box.max.z(), 8.0);
  // W = H = sqrt(N π/6/0.58/D) for d = 1.
  EXPECT_NEAR(p.box.max.x(), std::sqrt(2000 * M_PI / 6 / 0.58 / 8.0), 1e-12);
}

TEST(SphereDeposition, SameSeedSamePackingOtherSeedOther) {
  const auto a = deposit({SizeDistributionKind::uniform_by_volume, 1, 2}, 2000, 21);
  const auto b = deposit({SizeDistributionKind::uniform_by_volume, 1, 2}, 2000, 21);
  const auto c = deposit({SizeDistributionKind::uniform_by_volume, 1, 2}, 2000, 22);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.center[i], b.center[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
  }
  EXPECT_NE(a.center[0], c.center[0]);
}

TEST(SphereDeposition, RejectsBadParameters) {
  SequentialDepositionParameters p;
  RandomStream random(1, "packing");
  p.sizes = {SizeDistributionKind::uniform_by_volume, 2, 1};  // d_max < d_min
  EXPECT_THROW(sequential_deposition<3>(p, random, quiet), InputError);
  p.sizes = {SizeDistributionKind::uniform_by_volume, -1, 1};
  EXPECT_THROW(sequential_deposition<3>(p, random, quiet), InputError);
  p.sizes = {SizeDistributionKind::uniform_by_volume, 1, 2};
  p.width = 1.5;  // narrower than d_max = 2
  EXPECT_THROW(sequential_deposition<3>(p, random, quiet), InputError);
  p.width = 0;
  p.depth = 1.5;
  EXPECT_THROW(sequential_deposition<3>(p, random, quiet), InputError);
  p.depth = -1;
  EXPECT_THROW(sequential_deposition<3>(p, random, quiet), InputError);
  p.depth = 5;  // a depth means nothing for disks
  EXPECT_THROW(sequential_deposition<2>(p, random, quiet), InputError);
}

}  // namespace
}  // namespace forcechain
