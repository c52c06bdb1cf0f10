#pragma once
// Incremental tangential spring with Coulomb friction (physics.md §3):
//   f_t ← R·f_t − k_t v_t dt,  |f_t| ≤ μ f_n,  at sliding the spring is reset to the cap.
// R carries the stored spring from the previous tangent plane into the current one: the
// rotation that takes the old normal onto the new one, then (3D) the spin of the pair about
// n, (ω_i + ω_j)/2 · n dt; what is left of the normal component after R (round-off, or a
// history without a normal) is projected out and the magnitude restored, so R never changes
// |f_t|: rigidly rotating a loaded pair leaves its tangential force unchanged (objectivity).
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
                 TangentialHistory<dim>& history) const;

 private:
  TangentialSpring(double stiffness, double shear_modulus, double friction, double damping);
  double stiffness_, shear_modulus_, friction_, damping_;  // one of the first two is 0
};

}  // namespace forcechain::dem
