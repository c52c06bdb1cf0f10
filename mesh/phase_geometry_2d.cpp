// The 2D geometry of the phase labelling: the disks' regular triangulation and a disk's exact
// area inside the box (mesh/phase_geometry.h).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>

#include "mesh/phase_geometry.h"

namespace forcechain::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WeightedPoint = K::Weighted_point_2;
using RVb =
    CGAL::Triangulation_vertex_base_with_info_2<int, K,
                                                CGAL::Regular_triangulation_vertex_base_2<K>>;
using RFb = CGAL::Regular_triangulation_face_base_2<K>;
using RTds = CGAL::Triangulation_data_structure_2<RVb, RFb>;
using Regular = CGAL::Regular_triangulation_2<K, RTds>;

// Signed area of (disk of radius r at the origin) ∩ (triangle 0, a, b): the segment ab is cut
// at its crossings with the circle; each piece inside contributes a triangle, each piece
// outside a circular sector.
double disk_triangle_area(const Vec<2>& a, const Vec<2>& b, double r) {
  const Vec<2> d = b - a;
  const double A = d.squaredNorm(), B = a.dot(d), C = a.squaredNorm() - r * r;
  std::vector<double> t = {0.0};
  const double disc = B * B - A * C;
  if (A > 0 && disc > 0) {
    const double sq = std::sqrt(disc);
    for (double root : {(-B - sq) / A, (-B + sq) / A})
      if (root > 0 && root < 1) t.push_back(root);
  }
  t.push_back(1.0);
  double area = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const Vec<2> p = a + t[k] * d, q = a + t[k + 1] * d;
    const double cross = p[0] * q[1] - p[1] * q[0];
    if ((0.5 * (p + q)).squaredNorm() <= r * r)
      area += 0.5 * cross;
    else
      area += 0.5 * r * r * std::atan2(cross, p.dot(q));
  }
  return area;
}

}  // namespace

std::vector<std::array<int, 2>> bridge_candidate_pairs(const Packing<2>& packing,
                                                       double max_gap_ratio) {
  std::vector<std::array<int, 2>> edges;
  if (packing.size() < 2) return edges;
  std::vector<std::pair<WeightedPoint, int>> sites;
  sites.reserve(packing.size());
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const auto& c = packing.center[i];
    const double r = packing.radius[i];
    sites.emplace_back(WeightedPoint(K::Point_2(c[0], c[1]), r * r), int(i));
  }
  Regular rt;
  rt.insert(sites.begin(), sites.end());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const int i = e->first->vertex(Regular::cw(e->second))->info();
    const int j = e->first->vertex(Regular::ccw(e->second))->info();
    edges.push_back({std::min(i, j), std::max(i, j)});
  }
  return pairs_with_small_gap(packing, edges, max_gap_ratio);
}

double disk_box_intersection_area(const Vec<2>& center, double radius, const Box<2>& box) {
  if (box.contains(center) && (center - box.min).minCoeff() >= radius &&
      (box.max - center).minCoeff() >= radius)
    return M_PI * radius * radius;
  const Vec<2> corner[4] = {box.min - center, Vec<2>(box.max[0], box.min[1]) - center,
                            box.max - center, Vec<2>(box.min[0], box.max[1]) - center};
  double area = 0;
  for (int k = 0; k < 4; ++k) area += disk_triangle_area(corner[k], corner[(k + 1) % 4], radius);
  return area;
}

}  // namespace forcechain::mesh
