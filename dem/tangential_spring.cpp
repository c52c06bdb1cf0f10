#include "dem/tangential_spring.h"

#include <cmath>

#include "dem/law_checks.h"

namespace forcechain::dem {

template <int dim>
Vec<dim> rotate_into_tangent_plane(const Vec<dim>& stored, const Vec<dim>& old_normal,
                                   const Vec<dim>& new_normal, double spin_angle) {
  const double magnitude = stored.norm();
  if (magnitude == 0) return Vec<dim>::Zero();
  Vec<dim> v = stored;
  if (old_normal.squaredNorm() > 0) {
    const double c = old_normal.dot(new_normal);
    if constexpr (dim == 2) {
      const double s = old_normal(0) * new_normal(1) - old_normal(1) * new_normal(0);
      v = Vec<2>(c * stored(0) - s * stored(1), s * stored(0) + c * stored(1));
    } else {
      // Rodrigues with the unnormalised axis k = n_old × n_new (|k| = sin θ):
      // R v = c v + k × v + k (k·v)/(1 + c). A reversal (c ≤ −1) has no unique rotation;
      // the projection below handles it.
      const Vec<3> k = old_normal.cross(new_normal);
      if (c > -1 + 1e-12) v = c * stored + k.cross(stored) + k * (k.dot(stored) / (1 + c));
      if (spin_angle != 0) {
        const double cs = std::cos(spin_angle), sn = std::sin(spin_angle);
        v = cs * v + sn * new_normal.cross(v) + (1 - cs) * new_normal.dot(v) * new_normal;
      }
    }
  }
  v -= v.dot(new_normal) * new_normal;
  const double left = v.norm();
  if (left == 0) return Vec<dim>::Zero();  // stored was along the new normal: nothing left
  return v * (magnitude / left);
}

TangentialSpring::TangentialSpring(double stiffness, double shear_modulus, double friction,
                                   double damping)
    : stiffness_(stiffness), shear_modulus_(shear_modulus), friction_(friction), damping_(damping) {
  detail::check_non_negative("TangentialSpring", "friction", friction);
  detail::check_non_negative("TangentialSpring", "damping", damping);
}

TangentialSpring TangentialSpring::linear(double stiffness, double friction, double damping) {
  detail::check_positive("TangentialSpring", "stiffness", stiffness);
  return TangentialSpring(stiffness, 0, friction, damping);
}

TangentialSpring TangentialSpring::mindlin(double effective_shear_modulus, double friction,
                                           double damping) {
  detail::check_positive("TangentialSpring", "effective shear modulus", effective_shear_modulus);
  return TangentialSpring(0, effective_shear_modulus, friction, damping);
}

double TangentialSpring::stiffness(double overlap, double effective_radius) const noexcept {
  if (shear_modulus_ == 0) return stiffness_;
  return overlap > 0 ? 8 * shear_modulus_ * std::sqrt(effective_radius * overlap) : 0;
}

template <int dim>
Vec<dim> TangentialSpring::force(const ContactGeometry<dim>& g, double normal_force,
                                 TangentialHistory<dim>& history) const {
  double spin = 0;
  if constexpr (dim == 3) spin = g.mean_angular_velocity.dot(g.normal) * g.dt;
  const Vec<dim> vt = g.tangential_velocity();
  history.spring = rotate_into_tangent_plane<dim>(history.spring, history.normal, g.normal, spin);
  history.spring -= stiffness(g.overlap, g.effective_radius) * g.dt * vt;
  history.normal = g.normal;
  Vec<dim> f = history.spring - damping_ * vt;
  const double cap = friction_ * std::max(normal_force, 0.0);
  const double magnitude = f.norm();
  history.sliding = magnitude > cap;
  if (history.sliding) {
    f = magnitude > 0 ? Vec<dim>(f * (cap / magnitude)) : Vec<dim>::Zero();
    history.spring = f;  // reset to the capped value
  }
  return f;
}

template Vec<2> rotate_into_tangent_plane<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&, double);
template Vec<3> rotate_into_tangent_plane<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&, double);
template Vec<2> TangentialSpring::force<2>(const ContactGeometry<2>&, double,
                                           TangentialHistory<2>&) const;
template Vec<3> TangentialSpring::force<3>(const ContactGeometry<3>&, double,
                                           TangentialHistory<3>&) const;

}  // namespace forcechain::dem
