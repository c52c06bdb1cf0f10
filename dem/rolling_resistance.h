#pragma once
// Optional rolling resistance (physics.md §3): an elastic–plastic spring on the relative
// rolling rotation (model type C of Ai et al., Powder Technol. 2011, without its dashpot):
//   M_r ← M_r − k_r ω_r dt,  |M_r| ≤ μ_r R* f_n,
// ω_r = ω_i − ω_j without its twisting part along n (3D). The moment is reset to the cap
// when it rolls. M_r acts on i, −M_r on j.
#include "core/md_state.h"
#include "dem/contact_geometry.h"

namespace forcechain::dem {

using forcechain::RollingHistory;  // plain data: core/md_state.h

class RollingResistance {
 public:
  /// k_r [N·m/rad] > 0, μ_r ≥ 0 (dimensionless: the lever arm of the resistance in units of
  /// R*). Ai et al. suggest k_r = 2.25 k_n μ_r² R*².
  RollingResistance(double stiffness, double coefficient);

  double stiffness() const noexcept { return stiffness_; }
  double coefficient() const noexcept { return coefficient_; }

  template <int dim>
  AngularVec<dim> moment(const ContactGeometry<dim>& g, double normal_force,
                         RollingHistory<dim>& history) const;

 private:
  double stiffness_, coefficient_;
};

}  // namespace forcechain::dem
