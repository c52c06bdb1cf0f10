#pragma once
// The geometry that the phase labelling (mesh/phase_labelling.h) asks of each dimension
// (physics.md §2 "Phases and labelling", "Cementing matrix"): which particle pairs a bridge may
// join, how wide a bridge must be to hold a point, a particle's exact volume inside the box,
// and a segment's length inside a particle. The labelling is written once over these for disks
// and spheres. No CGAL here: the regular triangulations live in phase_geometry_{2d,3d}.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/packing.h"
#include "core/vec.h"

namespace forcechain::mesh {

/// The pairs that bridges may join (i < j, sorted): the edges of the regular triangulation of
/// the centres with weights r² whose gap |c_j − c_i| − r_i − r_j is below
/// max_gap_ratio·min(d_i, d_j), overlaps included. The power diagram separates the particles
/// at their radical lines (planes in 3D), so a pair that a bridge could join without crossing
/// a third particle is an edge; a particle hidden inside the union of others has none.
std::vector<std::array<int, 2>> bridge_candidate_pairs(const Packing<2>& packing,
                                                       double max_gap_ratio);
std::vector<std::array<int, 2>> bridge_candidate_pairs(const Packing<3>& packing,
                                                       double max_gap_ratio);

/// The pairs of `edges` (i < j) whose gap is below max_gap_ratio·min(d_i, d_j), sorted: the
/// filter of bridge_candidate_pairs on the triangulation's edges.
template <int dim>
std::vector<std::array<int, 2>> pairs_with_small_gap(const Packing<dim>& packing,
                                                     const std::vector<std::array<int, 2>>& edges,
                                                     double max_gap_ratio) {
  std::vector<std::array<int, 2>> pairs;
  for (const auto& [i, j] : edges) {
    const double ri = packing.radius[std::size_t(i)], rj = packing.radius[std::size_t(j)];
    const double gap =
        (packing.center[std::size_t(j)] - packing.center[std::size_t(i)]).norm() - ri - rj;
    if (gap < max_gap_ratio * 2 * std::min(ri, rj)) pairs.push_back({i, j});
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

/// The axis of the bridge of a pair (i, j): from c_i, along the unit vector to c_j, over
/// |c_j − c_i|; its half-width is w·radius with radius = min(r_i, r_j). The bridge at w is
/// {0 ≤ s ≤ length, distance to the axis ≤ w·radius}: a rectangle in 2D, a cylinder in 3D.
template <int dim>
struct BridgeAxis {
  Vec<dim> origin;  // c_i
  Vec<dim> axis;    // (c_j − c_i)/length
  double length;    // |c_j − c_i| [m]
  double radius;    // min(r_i, r_j) [m]

  BridgeAxis(const Vec<dim>& ci, const Vec<dim>& cj, double r_min)
      : origin(ci), length((cj - ci).norm()), radius(r_min) {
    axis = (cj - ci) / length;
  }

  /// The smallest width factor w whose bridge holds x: x's distance to the axis / radius
  /// where 0 ≤ s ≤ length along it, +∞ beyond the ends.
  double width_factor_reaching(const Vec<dim>& x) const {
    const Vec<dim> d = x - origin;
    const double s = d.dot(axis);
    if (s < 0 || s > length) return std::numeric_limits<double>::infinity();
    if constexpr (dim == 2) {
      const Vec<2> normal(-axis[1], axis[0]);
      return std::abs(d.dot(normal)) / radius;
    } else {
      return (d - s * axis).norm() / radius;
    }
  }

  /// Half-extent along each coordinate of the cross-section of half-width `half_width` (a
  /// segment normal to the axis in 2D, a disk in 3D): the bridge lies within
  /// [min(c_i, c_j) − reach, max(c_i, c_j) + reach].
  Vec<dim> cross_section_reach(double half_width) const {
    if constexpr (dim == 2) {
      const Vec<2> normal(-axis[1], axis[0]);
      return half_width * normal.cwiseAbs();
    } else {
      // A disk of radius ρ normal to the unit axis a reaches ρ·√(1 − a_k²) along e_k; the
      // 1e-12 covers the rounding of the root, so that no node on the rim is missed.
      Vec<3> reach;
      for (int k = 0; k < 3; ++k)
        reach[k] = half_width * (1 + 1e-12) * std::sqrt(std::max(0.0, 1 - axis[k] * axis[k]));
      return reach;
    }
  }
};

/// Length of the segment [a, b] inside the ball (disk in 2D) of the given centre and radius:
/// the chord of the line clipped to the segment (0 if they do not meet).
template <int dim>
double segment_length_in_ball(const Vec<dim>& a, const Vec<dim>& b, const Vec<dim>& center,
                              double radius) {
  // |a + t d − c|² = r² for t in [0, 1]: the chord's parameters, clipped to the segment.
  const Vec<dim> d = b - a, f = a - center;
  const double A = d.squaredNorm(), B = f.dot(d), C = f.squaredNorm() - radius * radius;
  const double disc = B * B - A * C;
  if (!(A > 0) || disc <= 0) return 0;
  const double sq = std::sqrt(disc);
  const double t0 = std::max(0.0, (-B - sq) / A), t1 = std::min(1.0, (-B + sq) / A);
  return t1 > t0 ? (t1 - t0) * std::sqrt(A) : 0.0;
}

inline double segment_length_in_disk(const Vec<2>& a, const Vec<2>& b, const Vec<2>& center,
                                     double radius) {
  return segment_length_in_ball<2>(a, b, center, radius);
}

/// Exact area (2D, per unit thickness) of a disk ∩ box: the reference of particle_volume_error.
double disk_box_intersection_area(const Vec<2>& center, double radius, const Box<2>& box);

/// Volume of a ball ∩ box: the integral over z of the exact disk ∩ rectangle area of each
/// slice (disk_box_intersection_area), by Gauss–Legendre between the heights where a slice's
/// circle meets a face's line or an edge's corner (the area is analytic between them), to
/// 1e-13 of the ball's volume. The reference of particle_volume_error in 3D.
double ball_box_intersection_volume(const Vec<3>& center, double radius, const Box<3>& box);

/// The particle's exact measure inside the box in either dimension.
inline double ball_box_intersection_volume(const Vec<2>& center, double radius, const Box<2>& box) {
  return disk_box_intersection_area(center, radius, box);
}

}  // namespace forcechain::mesh
