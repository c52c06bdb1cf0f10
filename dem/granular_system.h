#pragma once
// What the sample, the protocols and their driver (md_sample.h, md_protocols.h) need of a
// granular system, whatever method advances it: soft contacts (MdSystem) or rigid ones (CD).
// The particles and the cell/boundary are shared data (ParticleState, CellBoundary); a step,
// the contacts and the figures of equilibrium are the method's. One virtual call per step or
// per control interval: nothing here is called per pair or per particle.
#include <cstddef>
#include <vector>

#include "core/contact_network.h"
#include "core/md_state.h"
#include "dem/cell_boundary.h"

namespace forcechain::dem {

template <int dim>
class GranularSystem {
 public:
  virtual ~GranularSystem() = default;

  /// Changing positions or masses through the non-const access is the method's to notice
  /// (MdSystem: the contacts of the last evaluation are kept, the kicks recomputed).
  virtual ParticleState<dim>& particles() = 0;
  virtual const ParticleState<dim>& particles() const = 0;
  virtual CellBoundary<dim>& cell() = 0;
  virtual const CellBoundary<dim>& cell() const = 0;

  const Box<dim>& box() const { return cell().box(); }
  std::vector<PlaneWall<dim>>& walls() { return cell().walls(); }
  const std::vector<PlaneWall<dim>>& walls() const { return cell().walls(); }
  const Mat<dim>& velocity_gradient() const { return cell().velocity_gradient(); }
  double lees_edwards_offset() const { return cell().lees_edwards_offset(); }
  /// CellBoundary::set_velocity_gradient.
  void set_velocity_gradient(const Mat<dim>& velocity_gradient) {
    cell().set_velocity_gradient(velocity_gradient);
  }

  virtual double time_step() const = 0;  // [s]
  virtual double time() const = 0;       // [s]
  virtual long steps() const = 0;
  /// One time step; record_contacts = false may leave contacts() and the figures built from
  /// them unavailable until a step that records them.
  virtual void step(bool record_contacts = true) = 0;

  /// Σ_i V_i σ_i at the last step (Love–Weber over the particle and wall contacts, platen
  /// particles and interactions; negative-definite under compression) [N·m in 3D, N in 2D].
  virtual const Mat<dim>& stress_moment() const = 0;
  /// The particle contacts of the last step.
  virtual const std::vector<MdContact<dim>>& contacts() const = 0;
  /// Those contacts and the pairs held by interactions (bonds, bridges) as one network.
  virtual ContactNetwork<dim> contact_network() const = 0;
  /// Intact cohesive bonds: cemented contacts, counted with contacts() in the coordination
  /// number (capillary bridges are not: the contacts they wet are counted already).
  virtual std::size_t bonded_contacts() const = 0;
  virtual double kinetic_energy() const = 0;  // translational and rotational [J]
  /// mean_i |F_i| / mean_c |f_c| at the last step; +∞ when no contact carries a force.
  virtual double unbalanced_force_ratio() const = 0;

  /// Friction off (the compaction protocol) or restored, from the next step on.
  virtual void set_friction_enabled(bool enabled) = 0;
  virtual bool friction_enabled() const = 0;

  /// The stress servos' stiffness hook: Σ_c k_c |b_c|² (n_c·e_d)⁴ per axis d over contacts()
  /// (servo_stiffness_sum below), with k_c the stiffness that the servos' affine estimate of
  /// dp_d/dε_d (axial_stiffness) gives contact c: MD the normal law's k_n at the contact's
  /// overlap; rigid contacts (CD) that of a velocity jump over one step, m*/Δt².
  virtual Vec<dim> servo_stiffness_sum() const = 0;
  /// The stiffness level's inverse at `pressure` (physics.md §3, κ = k_n/(p d^(dim−2))):
  /// p d^(dim−2)/k_n with the linear law, p/E* with Hertz (d: `mean_diameter`); 0 for rigid
  /// particles.
  virtual double pressure_over_stiffness(double pressure, double mean_diameter) const = 0;
};

/// Σ_c k_c |b_c|² (n_c·e_d)⁴ per axis d over `contacts`, k_c = stiffness(c, |b_c|) [N/m]
/// (GranularSystem::servo_stiffness_sum). Inline, the stiffness with it: the sum rounds as one
/// loop.
template <int dim, class Stiffness>
Vec<dim> servo_stiffness_sum(const std::vector<MdContact<dim>>& contacts, Stiffness&& stiffness) {
  Vec<dim> k = Vec<dim>::Zero();
  for (const auto& c : contacts) {
    const double length = c.branch.norm();
    const double kc = stiffness(c, length);
    const Vec<dim> n4 = c.normal.array().square().square();
    k += kc * length * length * n4;
  }
  return k;
}

}  // namespace forcechain::dem
