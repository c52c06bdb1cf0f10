#pragma once
// Cohesive bonds (physics.md §3): normal, tangential and bending springs (and twisting in
// 3D) that carry tension as well as compression, formed at the pair's current configuration
// and optionally breakable. Used to compare MD with LEM on the same packing.
//   f_n = k_n (δ − δ_0)                 (compressive > 0, tensile < 0; δ_0 the overlap at
//   formation) f_t ← R·f_t − k_t v_t dt            (objective rotation as in tangential_spring.h,
//   no cap) M_b ← R·M_b − k_b ω_b dt            (ω_b = ω_i − ω_j; 3D: its part ⟂ n) M_w ← M_w − k_w
//   (ω_i − ω_j)·n dt    (3D only)
// A bond breaks, for good, when the tension −f_n exceeds the tensile strength, |f_t| the
// shear strength or |M_b| the bending strength (each +∞ by default: unbreakable). A broken
// bond carries nothing: the caller hands the pair over to the contact laws.
#include <limits>

#include "dem/contact_geometry.h"

namespace forcechain::dem {

struct BondStiffness {
  double normal = 0;      // k_n [N/m]
  double tangential = 0;  // k_t [N/m]
  double bending = 0;     // k_b [N·m/rad]
  double twisting = 0;    // k_w [N·m/rad], 3D only
};

struct BondStrength {
  double tensile = std::numeric_limits<double>::infinity();  // max tension [N]
  double shear = std::numeric_limits<double>::infinity();    // max |f_t| [N]
  double bending = std::numeric_limits<double>::infinity();  // max |M_b| [N·m]
};

/// The per-bond history, owned by the caller.
template <int dim>
struct BondState {
  double rest_overlap = 0;                                   // δ_0 [m] (negative: a gap)
  Vec<dim> normal = Vec<dim>::Zero();                        // normal at the last update
  Vec<dim> shear_force = Vec<dim>::Zero();                   // tangential spring on i [N]
  AngularVec<dim> bending_moment = AngularVec<dim>::Zero();  // on i [N·m]
  double twisting_moment = 0;                                // on i, about n [N·m] (3D)
  bool broken = false;
};

/// What a bond exerts on i at this step (on j: the opposite force and moment; the moments of
/// the forces about the centres are the caller's, through the geometry's levers).
template <int dim>
struct BondForce {
  double normal_force = 0;                           // compressive > 0 [N]
  Vec<dim> tangential_force = Vec<dim>::Zero();      // [N]
  AngularVec<dim> moment = AngularVec<dim>::Zero();  // bending + twisting [N·m]
  bool broke = false;                                // it broke at this update
};

class CohesiveBond {
 public:
  /// Stiffnesses ≥ 0 with k_n > 0; strengths > 0 (+∞: never breaks).
  explicit CohesiveBond(const BondStiffness& stiffness, const BondStrength& strength = {});

  const BondStiffness& stiffness() const noexcept { return stiffness_; }
  const BondStrength& strength() const noexcept { return strength_; }

  /// A bond at rest in the pair's present configuration.
  template <int dim>
  static BondState<dim> form(const ContactGeometry<dim>& g);

  /// Advances the bond by one step and returns its action on i; a bond that breaks here
  /// (or was broken) returns zero with `broke` telling which.
  template <int dim>
  BondForce<dim> force(const ContactGeometry<dim>& g, BondState<dim>& state) const;

 private:
  BondStiffness stiffness_;
  BondStrength strength_;
};

}  // namespace forcechain::dem
