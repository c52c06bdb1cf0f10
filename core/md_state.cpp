#include "core/md_state.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace forcechain {

template <int dim>
int ParticleState<dim>::add(const Vec<dim>& center, double r, double m, double moment_of_inertia,
                            int material_index) {
  position.push_back(center);
  velocity.push_back(Vec<dim>::Zero());
  force.push_back(Vec<dim>::Zero());
  angular_velocity.push_back(AngularVec<dim>::Zero());
  torque.push_back(AngularVec<dim>::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(moment_of_inertia);
  material.push_back(material_index);
  return static_cast<int>(position.size()) - 1;
}

template <int dim>
void ParticleState<dim>::validate(int materials) const {
  const std::size_t n = size();
  require_input(velocity.size() == n && force.size() == n && angular_velocity.size() == n &&
                    torque.size() == n && radius.size() == n && mass.size() == n &&
                    inertia.size() == n && material.size() == n,
                "md particles: the state arrays do not all have " + std::to_string(n) + " entries");
  require_input(clamp.empty() || clamp.size() == n,
                "md particles: " + std::to_string(clamp.size()) + " clamps for " +
                    std::to_string(n) + " particles (expected none or one each)");
  for (std::size_t i = 0; i < clamp.size(); ++i)
    require_input(clamp[i] >= -1, "md particles: particle " + std::to_string(i) +
                                      " is clamped to wall " + std::to_string(clamp[i]) +
                                      " (expected a wall index, or −1: free)");
  require_input(rotation_held.empty() || rotation_held.size() == n,
                "md particles: " + std::to_string(rotation_held.size()) +
                    " rotation-held flags for " + std::to_string(n) +
                    " particles (expected none or one each)");
  for (std::size_t i = 0; i < rotation_held.size(); ++i)
    require_input(rotation_held[i] == 0 || rotation_held[i] == 1,
                  "md particles: particle " + std::to_string(i) + " has rotation-held flag " +
                      std::to_string(rotation_held[i]) + " (expected 0 or 1)");
  for (std::size_t i = 0; i < n; ++i) {
    auto bad = [&](const std::string& what) {
      throw InputError("md particles: particle " + std::to_string(i) + " " + what);
    };
    if (!position[i].allFinite()) bad("has a non-finite position");
    if (!velocity[i].allFinite()) bad("has a non-finite velocity");
    if (!angular_velocity[i].allFinite()) bad("has a non-finite angular velocity");
    if (!(std::isfinite(radius[i]) && radius[i] > 0))
      bad("has radius " + std::to_string(radius[i]) + " (must be positive)");
    if (!(std::isfinite(mass[i]) && mass[i] > 0))
      bad("has mass " + std::to_string(mass[i]) + " (must be positive)");
    if (!(std::isfinite(inertia[i]) && inertia[i] > 0))
      bad("has moment of inertia " + std::to_string(inertia[i]) + " (must be positive)");
    if (material[i] < 0 || material[i] >= materials)
      bad("has material " + std::to_string(material[i]) + ", the table has " +
          std::to_string(materials));
  }
}

template <int dim>
void PlaneWall<dim>::validate(int wall_materials) const {
  const std::string who = "md wall \"" + name + "\": ";
  require_input(point.allFinite(), who + "point is not finite");
  require_input(velocity.allFinite(), who + "velocity is not finite");
  require_input(normal.allFinite() && std::abs(normal.norm() - 1) < 1e-9,
                who + "normal has length " + std::to_string(normal.norm()) + " (must be 1)");
  require_input(material >= 0 && material < wall_materials,
                who + "material " + std::to_string(material) + " is not one of the table's " +
                    std::to_string(wall_materials) + " wall materials");
}

template struct ParticleState<2>;
template struct ParticleState<3>;
template struct PlaneWall<2>;
template struct PlaneWall<3>;

}  // namespace forcechain
