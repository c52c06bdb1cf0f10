#pragma once
// Incremental tangential spring with Coulomb friction (physics.md §3):
//   f_t ← R·f_t − k_t v_t dt,  |f_t| ≤ μ f_n,  at sliding the spring is reset to the cap.
// R carries the stored spring from the previous tangent plane into the current one: the
// rotation that takes the old normal onto the new one, then (3D) the spin of the pair about
// n, (ω_i + ω_j)/2 · n dt; what is left of the normal component after R (round-off, or a
// history without a normal) is projected out and the magnitude restored, so R never changes
// |f_t|: rigidly rotating a loaded pair leaves its tangential force unchanged (objectivity).
#include <algorithm>
#include <cmath>

#include "dem/contact_geometry.h"

namespace forcechain::dem {

/// The history slot of one contact, owned by the caller (kept per pair across steps,
/// dropped when the contact opens).
template <int dim>
struct TangentialHistory {
  Vec<dim> spring = Vec<dim>::Zero();  // stored spring force on i [N]
  Vec<dim> normal = Vec<dim>::Zero();  // the normal the spring was stored with (0: none)
  bool sliding = false;                // the last update hit the Coulomb cap
};

/// Carries a stored tangential vector (spring force, bending moment) from the tangent plane
/// of `old_normal` into that of `new_normal`, also spinning it by `spin_angle` [rad] about
/// `new_normal` (3D only; ignored in 2D), keeping its magnitude exactly. A zero `old_normal`
/// means no stored frame: the vector is projected on the new plane and rescaled.
template <int dim>
Vec<dim> rotate_into_tangent_plane(const Vec<dim>& stored, const Vec<dim>& old_normal,
                                   const Vec<dim>& new_normal, double spin_angle = 0);

class TangentialSpring {
 public:
  /// Constant stiffness k_t [N/m] (with the linear normal law).
  static TangentialSpring linear(double stiffness, double friction, double damping = 0);
  /// Mindlin's no-slip stiffness k_t = 8 G* √(R* δ) (with Hertz), G* the pair's effective
  /// shear modulus (materials.h). The stored spring is not rescaled when δ changes.
  static TangentialSpring mindlin(double effective_shear_modulus, double friction,
                                  double damping = 0);

  double friction() const noexcept { return friction_; }  // μ
  double damping() const noexcept { return damping_; }    // γ_t [N·s/m]
  /// k_t [N/m] at this overlap and effective radius.
  double stiffness(double overlap, double effective_radius) const noexcept;

  /// Updates the history with this step and returns the tangential force on i:
  /// f = R·s − k_t v_t dt − γ_t v_t, capped at μ max(f_n, 0); the spring s keeps the
  /// capped value when sliding. `normal_force` is the contact's normal force (compressive).
  template <int dim>
  Vec<dim> force(const ContactGeometry<dim>& g, double normal_force,
                 TangentialHistory<dim>& history) const {
    return force(g, normal_force, history, damping_);
  }
  /// The same with the dashpot γ_t = `damping` [N·s/m] instead of the spring's own (a
  /// dashpot per pair, e.g. γ_t = rate·m* as LAMMPS' gran/hooke/history).
  template <int dim>
  Vec<dim> force(const ContactGeometry<dim>& g, double normal_force,
                 TangentialHistory<dim>& history, double damping) const;

 private:
  TangentialSpring(double stiffness, double shear_modulus, double friction, double damping);
  double stiffness_, shear_modulus_, friction_, damping_;  // one of the first two is 0
};

// Inline and written component by component (the MD force loop calls these once per contact
// and step; Eigen's packet code for 3-vectors costs about twice the instructions).

namespace detail {

template <int dim>
inline double dot(const Vec<dim>& a, const Vec<dim>& b) {
  double s = a[0] * b[0];
  for (int d = 1; d < dim; ++d) s += a[d] * b[d];
  return s;
}

/// cos and sin of a small rotation angle: the Taylor series through a⁸ and a⁹ for |a| ≤ 1/16
/// (truncation below 3e-19, under the rounding of the evaluation), std::cos/sin beyond.
inline void small_angle_cos_sin(double a, double& c, double& s) {
  if (!(std::abs(a) <= 0.0625)) {
    c = std::cos(a);
    s = std::sin(a);
    return;
  }
  const double a2 = a * a;
  c = 1 - a2 * (1.0 / 2 - a2 * (1.0 / 24 - a2 * (1.0 / 720 - a2 * (1.0 / 40320))));
  s = a * (1 - a2 * (1.0 / 6 - a2 * (1.0 / 120 - a2 * (1.0 / 5040 - a2 * (1.0 / 362880)))));
}

}  // namespace detail

template <int dim>
inline Vec<dim> rotate_into_tangent_plane(const Vec<dim>& stored, const Vec<dim>& old_normal,
                                          const Vec<dim>& new_normal, double spin_angle) {
  using detail::dot;
  const double magnitude_squared = dot<dim>(stored, stored);
  if (magnitude_squared == 0) return Vec<dim>::Zero();
  const Vec<dim>& n = new_normal;
  Vec<dim> v = stored;
  if (dot<dim>(old_normal, old_normal) > 0) {
    const double c = dot<dim>(old_normal, n);
    if constexpr (dim == 2) {
      const double s = old_normal[0] * n[1] - old_normal[1] * n[0];
      v[0] = c * stored[0] - s * stored[1];
      v[1] = s * stored[0] + c * stored[1];
    } else {
      // Rodrigues with the unnormalised axis k = n_old × n_new (|k| = sin θ):
      // R v = c v + k × v + k (k·v)/(1 + c). A reversal (c ≤ −1) has no unique rotation;
      // the projection below handles it.
      const Vec<3>& o = old_normal;
      const double k0 = o[1] * n[2] - o[2] * n[1], k1 = o[2] * n[0] - o[0] * n[2],
                   k2 = o[0] * n[1] - o[1] * n[0];
      const double x = stored[0], y = stored[1], z = stored[2];
      if (c > -1 + 1e-12) {
        const double q = (k0 * x + k1 * y + k2 * z) / (1 + c);
        v[0] = c * x + (k1 * z - k2 * y) + k0 * q;
        v[1] = c * y + (k2 * x - k0 * z) + k1 * q;
        v[2] = c * z + (k0 * y - k1 * x) + k2 * q;
      }
      if (spin_angle != 0) {
        double cs, sn;
        detail::small_angle_cos_sin(spin_angle, cs, sn);
        const double a = v[0], b = v[1], e = v[2];
        const double along = (1 - cs) * (n[0] * a + n[1] * b + n[2] * e);
        v[0] = cs * a + sn * (n[1] * e - n[2] * b) + along * n[0];
        v[1] = cs * b + sn * (n[2] * a - n[0] * e) + along * n[1];
        v[2] = cs * e + sn * (n[0] * b - n[1] * a) + along * n[2];
      }
    }
  }
  const double normal_part = dot<dim>(v, n);
  for (int d = 0; d < dim; ++d) v[d] -= normal_part * n[d];
  const double left_squared = dot<dim>(v, v);
  if (left_squared == 0) return Vec<dim>::Zero();  // stored was along the new normal
  const double scale = std::sqrt(magnitude_squared / left_squared);
  for (int d = 0; d < dim; ++d) v[d] *= scale;
  return v;
}

inline double TangentialSpring::stiffness(double overlap, double effective_radius) const noexcept {
  if (shear_modulus_ == 0) return stiffness_;
  return overlap > 0 ? 8 * shear_modulus_ * std::sqrt(effective_radius * overlap) : 0;
}

template <int dim>
inline Vec<dim> TangentialSpring::force(const ContactGeometry<dim>& g, double normal_force,
                                        TangentialHistory<dim>& history, double damping) const {
  using detail::dot;
  double spin = 0;
  if constexpr (dim == 3) spin = dot<3>(g.mean_angular_velocity, g.normal) * g.dt;
  const double vn = dot<dim>(g.relative_velocity, g.normal);
  Vec<dim> vt;
  for (int d = 0; d < dim; ++d) vt[d] = g.relative_velocity[d] - vn * g.normal[d];
  Vec<dim> spring = rotate_into_tangent_plane<dim>(history.spring, history.normal, g.normal, spin);
  const double step = stiffness(g.overlap, g.effective_radius) * g.dt;
  Vec<dim> f;
  for (int d = 0; d < dim; ++d) {
    spring[d] -= step * vt[d];
    f[d] = spring[d] - damping * vt[d];
  }
  history.normal = g.normal;
  const double cap = friction_ * std::max(normal_force, 0.0);
  const double magnitude_squared = dot<dim>(f, f);
  history.sliding = magnitude_squared > cap * cap;
  if (history.sliding) {
    const double magnitude = std::sqrt(magnitude_squared);
    const double scale = magnitude > 0 ? cap / magnitude : 0;
    for (int d = 0; d < dim; ++d) f[d] *= scale;
    spring = f;  // reset to the capped value
  }
  history.spring = spring;
  return f;
}

}  // namespace forcechain::dem
