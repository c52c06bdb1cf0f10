#include "dem/rolling_resistance.h"

#include <algorithm>

#include "dem/law_checks.h"

namespace forcechain::dem {

RollingResistance::RollingResistance(double stiffness, double coefficient)
    : stiffness_(stiffness), coefficient_(coefficient) {
  detail::check_positive("RollingResistance", "stiffness", stiffness);
  detail::check_non_negative("RollingResistance", "rolling friction", coefficient);
}

template <int dim>
AngularVec<dim> RollingResistance::moment(const ContactGeometry<dim>& g, double normal_force,
                                          RollingHistory<dim>& history) const {
  AngularVec<dim> w = g.relative_angular_velocity;
  if constexpr (dim == 3) {
    // The stored moment and the rate stay perpendicular to n (twisting is not rolling).
    w -= w.dot(g.normal) * g.normal;
    const double magnitude = history.moment.norm();
    history.moment -= history.moment.dot(g.normal) * g.normal;
    const double left = history.moment.norm();
    if (left > 0) history.moment *= magnitude / left;
  }
  history.moment -= stiffness_ * g.dt * w;
  const double cap = coefficient_ * g.effective_radius * std::max(normal_force, 0.0);
  const double magnitude = history.moment.norm();
  history.rolling = magnitude > cap;
  if (history.rolling)
    history.moment = magnitude > 0 ? AngularVec<dim>(history.moment * (cap / magnitude))
                                   : AngularVec<dim>::Zero();
  return history.moment;
}

template AngularVec<2> RollingResistance::moment<2>(const ContactGeometry<2>&, double,
                                                    RollingHistory<2>&) const;
template AngularVec<3> RollingResistance::moment<3>(const ContactGeometry<3>&, double,
                                                    RollingHistory<3>&) const;

}  // namespace forcechain::dem
