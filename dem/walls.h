#pragma once
// Rigid planar walls of MD (physics.md §3). A wall is a plane through `point` whose unit
// `normal` points out of the wall into the sample; particles on that side touch it when
// their centre is closer than their radius. A strain-controlled wall moves with a
// prescribed velocity (it does not rotate); a stress-controlled wall is a servo on top of
// this, reading the recorded force resultant and setting the velocity (later protocols).
#include <string>

#include "core/vec.h"
#include "dem/materials.h"

namespace forcechain::dem {

template <int dim>
struct PlaneWall {
  std::string name = "wall";
  Vec<dim> point = Vec<dim>::Zero();     // a point of the plane [m]
  Vec<dim> normal = Vec<dim>::UnitY();   // unit, from the wall into the sample
  Vec<dim> velocity = Vec<dim>::Zero();  // prescribed translation velocity [m/s]
  int material = 0;                      // WallMaterial index in the MaterialTable
  /// Resultant force of the particles on the wall at the last force evaluation [N]
  /// (per unit thickness in 2D with the linear law), and its number of contacts.
  Vec<dim> force = Vec<dim>::Zero();
  int contacts = 0;

  /// Signed distance of x from the plane, positive on the sample side [m].
  double distance(const Vec<dim>& x) const { return (x - point).dot(normal); }
  /// Normal force on the wall, compression positive: −force·normal [N].
  double normal_force() const { return -force.dot(normal); }
  /// InputError naming the wall: non-unit or non-finite normal, non-finite point or
  /// velocity, material not a wall material of the table.
  void validate(const MaterialTable& materials) const;
};

/// A wall through `point` with the given normal (normalised here).
template <int dim>
PlaneWall<dim> make_wall(const std::string& name, const Vec<dim>& point, const Vec<dim>& normal,
                         int material = 0, const Vec<dim>& velocity = Vec<dim>::Zero());

}  // namespace forcechain::dem
