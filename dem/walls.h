#pragma once
// Rigid planar walls of MD (physics.md §3): a wall is plain data (PlaneWall, core/md_state.h);
// a stress-controlled wall is a servo on top of it (dem/md_protocols.h) that reads the
// recorded force resultant and sets the velocity.
#include <string>

#include "core/md_state.h"
#include "core/vec.h"

namespace forcechain::dem {

using forcechain::PlaneWall;  // plain data: core/md_state.h

/// A wall through `point` with the given normal (normalised here).
template <int dim>
PlaneWall<dim> make_wall(const std::string& name, const Vec<dim>& point, const Vec<dim>& normal,
                         int material = 0, const Vec<dim>& velocity = Vec<dim>::Zero());

}  // namespace forcechain::dem
