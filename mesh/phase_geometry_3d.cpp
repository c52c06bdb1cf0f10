// The 3D geometry of the phase labelling: the spheres' regular triangulation and a sphere's
// exact volume inside the box (mesh/phase_geometry.h).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>

#include "mesh/phase_geometry.h"

namespace forcechain::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WeightedPoint = K::Weighted_point_3;
using RVb =
    CGAL::Triangulation_vertex_base_with_info_3<int, K,
                                                CGAL::Regular_triangulation_vertex_base_3<K>>;
using RCb = CGAL::Regular_triangulation_cell_base_3<K>;
using RTds = CGAL::Triangulation_data_structure_3<RVb, RCb>;
using Regular = CGAL::Regular_triangulation_3<K, RTds>;

// Gauss–Legendre rule of `order` points on [−1, 1] (Newton on P_n from the Chebyshev guess).
struct GaussLegendre {
  static constexpr int order = 16;
  std::array<double, order> x{}, w{};
  GaussLegendre() {
    for (int k = 0; k < order; ++k) {
      double z = std::cos(M_PI * (k + 0.75) / (order + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;  // P_0, P_1, then up to P_n by Bonnet's recursion
        for (int n = 2; n <= order; ++n) {
          const double p2 = ((2 * n - 1) * z * p1 - (n - 1) * p0) / n;
          p0 = p1;
          p1 = p2;
        }
        dp = order * (z * p1 - p0) / (z * z - 1);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[std::size_t(k)] = z;
      w[std::size_t(k)] = 2 / ((1 - z * z) * dp * dp);
    }
  }
  template <class F>
  double integrate(F&& f, double a, double b) const {
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0;
    for (int k = 0; k < order; ++k) sum += w[std::size_t(k)] * f(mid + half * x[std::size_t(k)]);
    return half * sum;
  }
};

// ∫_a^b f to `tolerance` (absolute): halves an interval until its two halves' rules agree
// with the whole's.
template <class F>
double integrate_adaptive(const GaussLegendre& rule, F&& f, double a, double b, double whole,
                          double tolerance, int depth) {
  const double m = 0.5 * (a + b);
  const double left = rule.integrate(f, a, m), right = rule.integrate(f, m, b);
  if (std::abs(left + right - whole) <= tolerance || depth == 0) return left + right;
  return integrate_adaptive(rule, f, a, m, left, tolerance, depth - 1) +
         integrate_adaptive(rule, f, m, b, right, tolerance, depth - 1);
}

}  // namespace

std::vector<std::array<int, 2>> bridge_candidate_pairs(const Packing<3>& packing,
                                                       double max_gap_ratio) {
  std::vector<std::array<int, 2>> edges;
  if (packing.size() < 2) return edges;
  std::vector<std::pair<WeightedPoint, int>> sites;
  sites.reserve(packing.size());
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const auto& c = packing.center[i];
    const double r = packing.radius[i];
    sites.emplace_back(WeightedPoint(K::Point_3(c[0], c[1], c[2]), r * r), int(i));
  }
  Regular rt;
  rt.insert(sites.begin(), sites.end());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const int i = e->first->vertex(e->second)->info();
    const int j = e->first->vertex(e->third)->info();
    edges.push_back({std::min(i, j), std::max(i, j)});
  }
  return pairs_with_small_gap(packing, edges, max_gap_ratio);
}

double ball_box_intersection_volume(const Vec<3>& center, double radius, const Box<3>& box) {
  if (!(radius > 0)) return 0;
  const double ball = 4.0 / 3.0 * M_PI * radius * radius * radius;
  const Vec<3> below = center - box.min, above = box.max - center;
  if (below.minCoeff() >= radius && above.minCoeff() >= radius) return ball;
  const Vec<3> outside = (-below).cwiseMax(0.0).cwiseMax(-above);
  if (outside.norm() >= radius) return 0;

  // Slices z = const: a disk of radius ρ(z) = √(r² − (z − c_z)²) about (c_x, c_y) in the
  // rectangle. Its area is analytic in z but where ρ equals the distance from (c_x, c_y) to
  // a side's line or to a corner (the circle starts or stops crossing it): split there.
  const double z_lo = std::max(center[2] - radius, box.min[2]);
  const double z_hi = std::min(center[2] + radius, box.max[2]);
  if (!(z_hi > z_lo)) return 0;
  const Vec<2> c(center[0], center[1]);
  Box<2> rectangle;
  rectangle.min = Vec<2>(box.min[0], box.min[1]);
  rectangle.max = Vec<2>(box.max[0], box.max[1]);
  std::vector<double> distances = {below[0], above[0], below[1], above[1]};
  for (double x : {box.min[0], box.max[0]})
    for (double y : {box.min[1], box.max[1]}) distances.push_back((Vec<2>(x, y) - c).norm());
  std::vector<double> cuts = {z_lo, z_hi};
  for (double a : distances) {
    if (std::abs(a) >= radius) continue;
    const double h = std::sqrt(radius * radius - a * a);
    for (double z : {center[2] - h, center[2] + h})
      if (z > z_lo && z < z_hi) cuts.push_back(z);
  }
  std::sort(cuts.begin(), cuts.end());

  static const GaussLegendre rule;
  const double tolerance = 1e-14 * ball;
  double volume = 0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double z0 = cuts[k], dz = cuts[k + 1] - cuts[k];
    if (!(dz > 0)) continue;
    // z = z0 + dz·(3t² − 2t³): the area's (z − z_k)^{1/2} and ^{3/2} behaviour at a split (a
    // circle meeting a line, a ball's pole) becomes analytic in t, where Gauss–Legendre
    // converges geometrically.
    auto integrand = [&](double t) {
      const double z = z0 + dz * t * t * (3 - 2 * t);
      const double rho2 = radius * radius - (z - center[2]) * (z - center[2]);
      return rho2 > 0
                 ? disk_box_intersection_area(c, std::sqrt(rho2), rectangle) * 6 * dz * t * (1 - t)
                 : 0.0;
    };
    volume +=
        integrate_adaptive(rule, integrand, 0, 1, rule.integrate(integrand, 0, 1), tolerance, 20);
  }
  return volume;
}

}  // namespace forcechain::mesh
