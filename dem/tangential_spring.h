#pragma once
// Incremental tangential spring with Coulomb friction (physics.md §3):
//   f_t ← R·f_t − k_t v_t dt,  |f_t| ≤ μ f_n,  at sliding the spring is reset to the cap.
// R carries the stored spring from the previous tangent plane into the current one: the
// rotation that takes the old normal onto the new one, then (3D) the spin of the pair about
// n, (ω_i + ω_j)/2 · n dt. R keeps |f_t| to round-off, so rigidly rotating a loaded pair
// leaves its tangential force unchanged (objectivity). A history without a normal (or a 3D
// reversal) is projected on the new plane and its magnitude restored.
#include <algorithm>
#include <cmath>

#include "core/md_state.h"
#include "dem/contact_geometry.h"

namespace forcechain::dem {

/// The history slot of one contact (plain data: core/md_state.h).
using forcechain::TangentialHistory;

/// Carries a stored tangential vector (spring force, bending moment), which lies in the tangent
/// plane of `old_normal` (to round-off), into that of `new_normal`, also spinning it by
/// `spin_angle` [rad] about `new_normal` (3D only; ignored in 2D), keeping its magnitude exactly. A
/// zero `old_normal` means no stored frame: the vector is projected on the new plane and rescaled.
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
    return force(kinematics(g), normal_force, history, damping_);
  }
  /// The same with the dashpot γ_t = `damping` [N·s/m] instead of the spring's own (a
  /// dashpot per pair, e.g. γ_t = rate·m* as LAMMPS' gran/hooke/history).
  template <int dim>
  Vec<dim> force(const ContactGeometry<dim>& g, double normal_force,
                 TangentialHistory<dim>& history, double damping) const {
    return force(kinematics(g), normal_force, history, damping);
  }
  /// The same from the kinematics alone (the MD pair loop's form). `slip_work`, when given,
  /// is increased by the work dissipated by sliding in this step: (a + b)·(c − b)/(2 k_t) with a
  /// the stored spring carried into the new plane, c = a − k_t v_t dt the elastic trial and
  /// b the capped spring — the mean of the step's spring forces times its slip, so that the
  /// spring's energy |s|²/(2 k_t) changes by the step's work minus this (0 when sticking;
  /// exact for a constant k_t without a tangential dashpot).
  template <int dim>
  Vec<dim> force(const ContactKinematics<dim>& g, double normal_force,
                 TangentialHistory<dim>& history, double damping,
                 double* slip_work = nullptr) const;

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

/// cos and sin of a small rotation angle: Taylor series through a⁴ and a⁵ for |a| ≤ 1e-3, and
/// through a⁸ and a⁹ for |a| ≤ 1/16 (truncation below 2e-21 and 3e-19, under the rounding of
/// the evaluation), std::cos/sin beyond. The MD tangent frame spins by ω dt ≪ 1e-3 per step.
inline void small_angle_cos_sin(double a, double& c, double& s) {
  const double a2 = a * a;
  if (a2 <= 1e-6) {
    c = 1 - a2 * (1.0 / 2 - a2 * (1.0 / 24));
    s = a * (1 - a2 * (1.0 / 6 - a2 * (1.0 / 120)));
    return;
  }
  if (!(std::abs(a) <= 0.0625)) {
    c = std::cos(a);
    s = std::sin(a);
    return;
  }
  c = 1 - a2 * (1.0 / 2 - a2 * (1.0 / 24 - a2 * (1.0 / 720 - a2 * (1.0 / 40320))));
  s = a * (1 - a2 * (1.0 / 6 - a2 * (1.0 / 120 - a2 * (1.0 / 5040 - a2 * (1.0 / 362880)))));
}

/// 1/(1 + c) for the cosine c of a rotation angle θ: the series in u = 1 − c ≈ θ²/2 through
/// u⁴ when u ≤ 1e-3 (θ ≤ 0.045; truncation below 4e-17), a division beyond. Saves a division
/// per contact and step on the MD hot path, where the normal turns far less per step.
inline double inverse_one_plus_cos(double c) {
  const double h = 0.5 * (1 - c);
  if (!(h <= 5e-4)) return 1 / (1 + c);
  return 0.5 * (1 + h * (1 + h * (1 + h * (1 + h))));
}

}  // namespace detail

template <int dim>
FORCECHAIN_HOT_INLINE Vec<dim> rotate_into_tangent_plane(const Vec<dim>& stored,
                                                         const Vec<dim>& old_normal,
                                                         const Vec<dim>& new_normal,
                                                         double spin_angle) {
  using detail::dot;
  const Vec<dim>& o = old_normal;
  const Vec<dim>& n = new_normal;
  const double c = dot<dim>(o, n);
  const double vn = dot<dim>(stored, n);
  Vec<dim> v;
  if ((c != 0 || dot<dim>(o, o) > 0) && (dim == 2 || c > -1 + 1e-12)) {
    // The rotation R that takes o onto n about o × n applied to v ⊥ o is
    //   R v = v − (n·v)/(1 + c) (o + n),
    // which keeps |v| and leaves R v ⊥ n exactly (to round-off). Then the spin about n:
    // cos φ v + sin φ n × v. 2D: the rotation by the angle from o to n, reversals included.
    if constexpr (dim == 2) {
      const double s = o[0] * n[1] - o[1] * n[0];
      v[0] = c * stored[0] - s * stored[1];
      v[1] = s * stored[0] + c * stored[1];
    } else {
      const double q = vn * detail::inverse_one_plus_cos(c);
      for (int d = 0; d < dim; ++d) v[d] = stored[d] - q * (o[d] + n[d]);
      if (spin_angle != 0) {
        double cs, sn;
        detail::small_angle_cos_sin(spin_angle, cs, sn);
        const double a = v[0], b = v[1], e = v[2];
        v[0] = cs * a + sn * (n[1] * e - n[2] * b);
        v[1] = cs * b + sn * (n[2] * a - n[0] * e);
        v[2] = cs * e + sn * (n[0] * b - n[1] * a);
      }
    }
    return v;
  }
  // No stored frame, or a 3D reversal (no unique rotation): project and restore |v|.
  const double magnitude_squared = dot<dim>(stored, stored);
  for (int d = 0; d < dim; ++d) v[d] = stored[d] - vn * n[d];
  const double left_squared = dot<dim>(v, v);
  if (left_squared == 0) return Vec<dim>::Zero();  // stored was along the new normal (or 0)
  const double scale = std::sqrt(magnitude_squared / left_squared);
  for (int d = 0; d < dim; ++d) v[d] *= scale;
  return v;
}

inline double TangentialSpring::stiffness(double overlap, double effective_radius) const noexcept {
  if (shear_modulus_ == 0) return stiffness_;
  return overlap > 0 ? 8 * shear_modulus_ * std::sqrt(effective_radius * overlap) : 0;
}

template <int dim>
FORCECHAIN_HOT_INLINE Vec<dim> TangentialSpring::force(const ContactKinematics<dim>& g,
                                                       double normal_force,
                                                       TangentialHistory<dim>& history,
                                                       double damping, double* slip_work) const {
  using detail::dot;
  const double spin = g.spin_angle;
  const double vn = dot<dim>(g.relative_velocity, g.normal);
  Vec<dim> vt;
  for (int d = 0; d < dim; ++d) vt[d] = g.relative_velocity[d] - vn * g.normal[d];
  Vec<dim> spring = rotate_into_tangent_plane<dim>(history.spring, history.normal, g.normal, spin);
  const Vec<dim> carried = spring;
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
    if (slip_work && step > 0) {
      double work = 0;
      for (int d = 0; d < dim; ++d) work += (carried[d] + f[d]) * (spring[d] - f[d]);
      *slip_work += 0.5 * work * g.dt / step;
    }
    spring = f;  // reset to the capped value
  }
  history.spring = spring;
  return f;
}

}  // namespace forcechain::dem
