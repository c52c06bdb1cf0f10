#include "dem/walls.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace forcechain::dem {

template <int dim>
void PlaneWall<dim>::validate(const MaterialTable& materials) const {
  const std::string who = "md wall \"" + name + "\": ";
  require_input(point.allFinite(), who + "point is not finite");
  require_input(velocity.allFinite(), who + "velocity is not finite");
  require_input(normal.allFinite() && std::abs(normal.norm() - 1) < 1e-9,
                who + "normal has length " + std::to_string(normal.norm()) + " (must be 1)");
  require_input(material >= 0 && material < materials.walls(),
                who + "material " + std::to_string(material) + " is not one of the table's " +
                    std::to_string(materials.walls()) + " wall materials");
}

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

template struct PlaneWall<2>;
template struct PlaneWall<3>;
template PlaneWall<2> make_wall<2>(const std::string&, const Vec<2>&, const Vec<2>&, int,
                                   const Vec<2>&);
template PlaneWall<3> make_wall<3>(const std::string&, const Vec<3>&, const Vec<3>&, int,
                                   const Vec<3>&);

}  // namespace forcechain::dem
