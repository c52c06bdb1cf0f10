#pragma once
// The solid of a cemented packing in 2D (physics.md §2 "Cementing matrix"): the particles'
// disks and the bridges' rectangles, inside the lattice's box; the rest of the box is pore.
// A lattice conforming to the pores (lattice_builder.h, LatticeParameters::solid) has nodes
// on the solid's outline and the mirror images of the nodes near it beyond, and its cells and
// facets are cut at the outline, as the box's faces bound the cells of a box. A lattice cut
// from the box instead ends at a staircase of whole cells whose outer bonds are gone: about a
// third of a bond length of section per free surface carries nothing, an error of order one
// in the bond length.
#include <array>
#include <vector>

#include "core/packing.h"
#include "core/vec.h"

namespace forcechain::mesh {

class SolidDomain {
 public:
  /// The bridge of (i, j): {0 ≤ s ≤ |c_j − c_i|, distance to the axis ≤ w·min(r_i, r_j)}
  /// (the part inside the particles is theirs).
  SolidDomain(const Packing<2>& packing, const Box<2>& box,
              const std::vector<std::array<int, 2>>& bridge_pairs, double width_factor);

  const Box<2>& box() const { return box_; }
  /// In a disk or a bridge (closed sets); the box is not tested.
  bool contains(const Vec<2>& x) const;
  /// The nearest point of the outline (the boundary of the solid, less the box's faces)
  /// within `reach` of x, among the feet of x on each disk's circle and each bridge's sides:
  /// false if none.
  bool nearest_outline_point(const Vec<2>& x, double reach, Vec<2>& point) const;
  /// Points on the outline at most `spacing` apart along each arc and side, each moved
  /// inward by 1e-9 of the spacing (so that it labels as the solid it bounds), none closer
  /// than `closest` to another or to the box's faces.
  std::vector<Vec<2>> outline_points(double spacing, double closest) const;
  /// Length of the part of the segment ab in the solid; its centroid goes to `centroid`.
  double segment_in_solid(const Vec<2>& a, const Vec<2>& b, Vec<2>& centroid) const;
  /// Area of a convex polygon ∩ the solid: exact for a polygon inside one disk or bridge or
  /// away from the solid, else by the midpoint rule on `strips` vertical strips (error of
  /// order strips⁻² of the polygon's area where the outline crosses it).
  double polygon_in_solid(const std::vector<Vec<2>>& polygon, int strips = 32) const;
  /// Area of the solid ∩ box: exact along rows of height ≤ `row`, the midpoint rule across
  /// them [m²].
  double area(double row) const;

 private:
  struct Disk {
    Vec<2> center;
    double radius;
  };
  struct Bridge {
    Vec<2> origin, axis, normal;
    double length, half_width;
  };
  bool in_shape(int shape, const Vec<2>& x) const;
  // Parameters [t0, t1] ⊂ [0, 1] of a + t (b − a) in the shape; false if empty.
  bool segment_interval(int shape, const Vec<2>& a, const Vec<2>& b, double& t0, double& t1) const;
  bool on_outline(int shape, const Vec<2>& x) const;  // in no other shape, inside the box
  template <class F>
  void for_each_shape_near(const Vec<2>& lo, const Vec<2>& hi, F&& f) const;

  Box<2> box_;
  std::vector<Disk> disks_;
  std::vector<Bridge> bridges_;
  // Uniform grid over the box: the shapes (disks first, then bridges) whose bounding box meets
  // each cell, in compressed rows.
  double cell_ = 1;
  std::array<long, 2> n_{};
  std::vector<std::size_t> start_;
  std::vector<int> shapes_;
  mutable std::vector<int> seen_;  // per shape: the last query that visited it
  mutable int query_ = 0;
};

}  // namespace forcechain::mesh
