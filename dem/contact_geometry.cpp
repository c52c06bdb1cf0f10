#include "dem/contact_geometry.h"

#include <cmath>
#include <limits>

#include "dem/law_checks.h"

namespace forcechain::dem {

namespace detail {
void reject_centre_distance(double distance) {
  check(false, "pair_geometry", "centre distance", distance,
        "must be positive (coincident centres have no normal)");
  throw InputError("pair_geometry: coincident centres");  // not reached
}
}  // namespace detail

template <int dim>
ContactGeometry<dim> wall_geometry(const Vec<dim>& center_i, double radius_i,
                                   const Vec<dim>& velocity_i,
                                   const AngularVec<dim>& angular_velocity_i, double mass_i,
                                   const Vec<dim>& wall_point, const Vec<dim>& wall_normal,
                                   const Vec<dim>& wall_velocity, double dt) {
  const double length = wall_normal.norm();
  detail::check(std::abs(length - 1) < 1e-9, "wall_geometry", "wall normal length", length,
                "must be 1");
  ContactGeometry<dim> g;
  g.normal = wall_normal;
  const double distance = (wall_point - center_i).dot(wall_normal);  // centre to plane
  g.overlap = radius_i - distance;
  g.lever_i = (radius_i - 0.5 * g.overlap) * g.normal;
  g.lever_j = Vec<dim>::Zero();
  g.relative_velocity = velocity_i + cross<dim>(angular_velocity_i, g.lever_i) - wall_velocity;
  g.relative_angular_velocity = angular_velocity_i;
  // The stored tangential spring lives on the wall, which does not spin: no twist of the
  // tangent frame about n.
  g.mean_angular_velocity = AngularVec<dim>::Zero();
  g.radius_i = radius_i;
  g.radius_j = std::numeric_limits<double>::infinity();
  g.effective_radius = radius_i;
  g.effective_mass = mass_i;
  g.dt = dt;
  return g;
}

#define FORCECHAIN_INSTANTIATE(dim)                                                              \
  template ContactGeometry<dim> wall_geometry<dim>(                                              \
      const Vec<dim>&, double, const Vec<dim>&, const AngularVec<dim>&, double, const Vec<dim>&, \
      const Vec<dim>&, const Vec<dim>&, double);
FORCECHAIN_INSTANTIATE(2)
FORCECHAIN_INSTANTIATE(3)
#undef FORCECHAIN_INSTANTIATE

}  // namespace forcechain::dem
