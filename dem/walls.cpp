#include "dem/walls.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace forcechain::dem {

template <int dim>
PlaneWall<dim> make_wall(const std::string& name, const Vec<dim>& point, const Vec<dim>& normal,
                         int material, const Vec<dim>& velocity) {
  PlaneWall<dim> wall;
  wall.name = name;
  wall.point = point;
  const double length = normal.norm();
  require_input(std::isfinite(length) && length > 0,
                "md wall \"" + name + "\": normal has length " + std::to_string(length));
  wall.normal = normal / length;
  wall.velocity = velocity;
  wall.material = material;
  return wall;
}

template PlaneWall<2> make_wall<2>(const std::string&, const Vec<2>&, const Vec<2>&, int,
                                   const Vec<2>&);
template PlaneWall<3> make_wall<3>(const std::string&, const Vec<3>&, const Vec<3>&, int,
                                   const Vec<3>&);

}  // namespace forcechain::dem
