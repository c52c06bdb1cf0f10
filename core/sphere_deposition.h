#pragma once
// Sequential deposition of spheres (physics.md §1): the quasi-static, frictionless motion of
// one sphere under gravity (−e_y) over its supports, in small geometric pieces, and the heap
// they build one sphere at a time (used by sequential_deposition<3>, core/packing_generation.h).
#include <cstddef>
#include <limits>
#include <vector>

#include "core/progress.h"
#include "core/random.h"
#include "core/size_distribution.h"
#include "core/vec.h"

namespace forcechain::deposition {

using V3 = Vec<3>;

/// What a sphere touching supports of unit normals n_i (each from the support towards the
/// centre) does under gravity g = −e_y. Its velocity is the projection of g on the cone of
/// directions that enter no support, {d : n_i·d ≥ 0}: the steepest descent, with
/// d = g + Σ λ_i n_i, λ_i ≥ 0 the normal forces, λ_i > 0 only on the supports it keeps. It is
/// held when that projection vanishes, i.e. −g lies in the cone of the normals: for supports
/// below the centre, the vertical through the centre pierces the triangle of support points.
/// `tolerance` bounds the admitted negative forces and entering velocities (unit normals).
struct Descent {
  enum class Motion { held, fall, roll_on_one, roll_on_two };
  Motion motion = Motion::held;
  int a = -1, b = -1;         // the supports kept, indices into the normals
  V3 direction = V3::Zero();  // unit velocity at the start (zero when held)
};
Descent descent(const std::vector<V3>& normals, double tolerance = 1e-10);

/// A support of a moving sphere of radius r: a placed sphere, from whose centre `point` the
/// moving centre stays at `reach` = r + r_s, or a plane face (floor, wall) through `point`
/// with unit normal `normal` into the box, from which the centre stays at `reach` = r.
struct Constraint {
  bool sphere = true;
  V3 point = V3::Zero();
  V3 normal = V3::Zero();  // planes only
  double reach = 0;
  /// Unit normal from the support towards a centre x that touches it.
  V3 normal_at(const V3& x) const { return sphere ? V3((x - point).normalized()) : normal; }
  /// Distance of the centre x from the contact surface (> 0: apart, < 0: overlapping).
  double gap(const V3& x) const {
    return sphere ? (x - point).norm() - reach : (x - point).dot(normal) - reach;
  }
};

/// A circular path of the centre, x(φ) = centre + radius (cos φ e1 + sin φ e2), φ ∈ [0, end]
/// (e1 ⊥ e2 unit vectors). `end` is where the roll stops by itself, before any new contact:
/// a kept support's force falls to zero there (`leaves` = its index, 0 or 1, in the order the
/// supports were given), or the path reaches its lowest point with both forces ≥ 0
/// (`leaves` = −1: held by the two).
struct Arc {
  V3 centre = V3::Zero(), e1 = V3::UnitX(), e2 = V3::UnitY();
  double radius = 0, end = 0;
  int leaves = -1;
  V3 at(double phi) const;
};

/// Rolling on one sphere s from the centre x: the steepest descent on the sphere
/// |x − c_s| = reach is the great circle in the vertical plane through x and c_s. It ends at
/// the equator of s (leaves = 0), where the normal force n_y vanishes and the sphere falls.
Arc roll_on_one(const V3& x, const Constraint& s);

/// Rolling on two supports a, b (a a sphere; b a sphere or a wall) from the centre x, starting
/// along `direction` (from `descent`): the centre stays on the circle of points at reach of
/// both, about the axis through the two centres (or the wall's normal through c_a). It ends
/// where a force vanishes (leaves = 0 for a, 1 for b) or at the circle's lowest point.
Arc roll_on_two(const V3& x, const Constraint& a, const Constraint& b, const V3& direction);

/// The first φ ∈ [0, arc.end] at which the centre on the arc reaches the contact surface of c
/// from outside (a downward zero of the gap, a cos φ + b sin φ + c in closed form), or +∞.
/// `touching`: c touches at φ = 0 and the motion leaves or grazes it, so a crossing within
/// `at_start` [rad] of the start is not a new contact.
double first_contact(const Arc& arc, const Constraint& c, bool touching, double at_start = 1e-10);

/// Centres and radii of a deposited heap, in placement order, and the height of its top.
struct SphereHeapResult {
  std::vector<V3> center;
  std::vector<double> radius;
  double top = 0;
};

/// Sequential deposition in the box [0, W] × [0, ∞) × [0, D] (y vertical): each sphere, of a
/// diameter drawn from `sizes`, enters at a random (x, z), falls to its first contact (a
/// placed sphere or the floor) and moves as `descent` says, rolling on one or two supports
/// (placed spheres, the floor, the four side walls) and falling, until held. A column grid
/// of the placed spheres keeps each step O(1). Inputs are checked by the caller.
/// Throws NumericalError if a sphere finds no rest within a bounded number of moves.
SphereHeapResult deposit_spheres(const SizeDistribution& sizes, std::size_t particles, double width,
                                 double depth, RandomStream& random, Progress& progress);

}  // namespace forcechain::deposition
