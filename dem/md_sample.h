#pragma once
// A granular sample under quasistatic control (physics.md §3): a granular system (MD's
// MdSystem or CD's, through GranularSystem) with its boundary — a deformable periodic cell or
// a box of rigid walls — the strain rates that drive it, the stress servo, and the figures
// that tell whether it is quasistatic and in equilibrium. MdSample is the same for an
// MdSystem, with the MdSystem at hand for MD's own observers.
//
// Stresses are Love–Weber averages, σ = (1/V) Σ_i V_i σ_i (stress_moment()) with V
// the cell's volume or the volume between the walls, tension positive; the pressure
// p = −tr σ/dim and the axial pressures p_d = −σ_dd are compression positive, like f_n.
//
// Strain rates ε̇_d (negative in compression) deform the sample: a periodic cell through the
// velocity gradient L = diag(ε̇) (+ L_xy = γ̇ for 2D simple shear, Lees–Edwards); a wall box
// by moving each pair of opposite walls apart at ε̇_d L_d, each wall at half of it.
#include <array>
#include <string>
#include <vector>

#include "dem/granular_system.h"
#include "dem/md_integrator.h"

namespace forcechain::dem {

enum class MdBoundary { periodic, walls };

/// The 2·dim walls of a box, inward normals, named left/right (x), bottom/top (y) in 2D and
/// left/right (x), front/back (y), bottom/top (z) in 3D, in the order −x, +x, −y, +y, −z, +z.
template <int dim>
std::vector<PlaneWall<dim>> box_walls(const Box<dim>& box, int wall_material = 0);

/// Figures of the sample at one instant (physics.md §3, design.md summary keys md.*).
template <int dim>
struct MdFigures {
  double solid_fraction = 0;
  double pressure = 0;                         // p = −tr σ/dim [Pa]
  Mat<dim> stress = Mat<dim>::Zero();          // σ, tension positive [Pa]
  Vec<dim> axial_pressure = Vec<dim>::Zero();  // p_d = −σ_dd [Pa]
  double coordination = 0;                     // z = 2 C/N, C: contacts + intact bonds
  double inertial_number = 0;                  // I = γ̇ d √(ρ/p) (0 when p ≤ 0 or at rest)
  double p_over_kn = 0;                        // p d^(dim−2)/k_n (linear), p/E* (Hertz)
  double kinetic_energy = 0;                   // [J]
  double kinetic_energy_ratio = 0;             // E_k/(p_scale V_s): the equilibrium criterion
  double unbalanced_force_ratio = 0;
  double volume = 0;  // cell or wall box [m³, m² in 2D]
  long steps = 0;
  double time = 0;
};

template <int dim>
class GranularSample {
 public:
  /// For MdBoundary::walls the system's first 2·dim walls must be those of box_walls(); for
  /// periodic, every axis of its box must be periodic (InputError otherwise).
  GranularSample(GranularSystem<dim>& system, MdBoundary boundary);

  GranularSystem<dim>& system() { return system_; }
  const GranularSystem<dim>& system() const { return system_; }
  MdBoundary boundary() const { return boundary_; }

  /// Volume of the cell or between the walls [m³; m² in 2D].
  double volume() const;
  Vec<dim> extent() const;
  Mat<dim> stress() const { return system_.stress_moment() / volume(); }
  double pressure() const { return -stress().trace() / dim; }

  /// Sets the strain rates ε̇_d [1/s] and, 2D periodic only, the shear rate γ̇ = L_xy.
  void set_strain_rates(const Vec<dim>& rates, double shear_rate = 0);
  const Vec<dim>& strain_rates() const { return rates_; }
  double shear_rate() const { return shear_rate_; }

  /// Mean diameter, mean density (Σm/ΣV_p), particle volume: the scales of I, p/k_n and the
  /// kinetic-energy criterion.
  double mean_diameter() const { return mean_diameter_; }
  double mean_density() const { return mean_density_; }
  double particle_volume() const { return particle_volume_; }
  /// γ̇ that gives inertial number I at pressure p: I/(d √(ρ/p)).
  double strain_rate_for(double inertial_number, double pressure) const;

  /// pressure_scale: the p of E_k/(p V_s) and of the inertial number when p ≤ 0.
  MdFigures<dim> figures(double pressure_scale) const;

  /// Applies a background viscous damping v ← v e^(−rate dt), ω likewise, to the particles'
  /// velocities (fluctuations about the affine field): an operator split after a step.
  void damp(double rate);

 private:
  GranularSystem<dim>& system_;
  MdBoundary boundary_;
  Vec<dim> rates_ = Vec<dim>::Zero();
  double shear_rate_ = 0;
  double mean_diameter_ = 0, mean_density_ = 0, particle_volume_ = 0;
};

/// The sample of an MdSystem: system() is the MdSystem (its neighbour list, laws, energies),
/// for MD's own observers of run_protocol (md_protocols.h).
template <int dim>
class MdSample : public GranularSample<dim> {
 public:
  MdSample(MdSystem<dim>& system, MdBoundary boundary)
      : GranularSample<dim>(system, boundary), md_(system) {}
  MdSystem<dim>& system() { return md_; }
  const MdSystem<dim>& system() const { return md_; }

 private:
  MdSystem<dim>& md_;
};

/// Stress servo of one axis (physics.md §3: stress-controlled walls and cells), a PI
/// controller on the strain rate that drives the axial pressure p_d toward p_target:
///   e = p_target − p_d,  ε̇_d = −clamp((e + J/τ_i)/(K_d τ), −rate_max, rate_max),  J = ∫ e dt,
/// with K_d = (1/V) Σ_c k_n |b|² n_d⁴ the affine (Voigt) estimate of dp_d/dε_d over the
/// particle contacts (axial_stiffness()). The true stiffness K is a fraction a ≤ 1 of it, so
/// the loop de/dt = −(a/τ)(e + J/τ_i) is stable for any contact stiffness, critically damped
/// at a = 1 with τ_i = 4τ (ζ = ½√(a τ_i/τ)); the integral removes the offset r K τ a
/// proportional servo leaves under a driven rate r. J is integrated only while the rate is
/// not clamped (no wind-up during the gas phase of a compaction, when K = 0 and the cell
/// moves at ±rate_max).
struct StressServo {
  double target = 0;         // p_target [Pa], compression positive
  double max_rate = 0;       // rate_max > 0 [1/s]
  double time_constant = 0;  // τ > 0 [s]
  double integral_time = 0;  // τ_i [s]; 0: proportional only

  /// The rate for this interval; advances `integral` (J, owned by the caller) by e·interval.
  double strain_rate(double axial_pressure, double axial_stiffness, double& integral,
                     double interval) const;
};

/// Where the kinetic energy of a system sits, for a run that does not come to rest: the
/// share of E_k (translational + rotational) held by the `count` most energetic particles,
/// and how many of those touch fewer than dim + 1 others (particle contacts of the last
/// force evaluation; bonds and bridges out of contact not counted). A large share in
/// particles with one or two contacts points to rattlers, or to particles held by capillary
/// bridges rolling on their neighbours, motions the contact laws do not damp.
struct KineticEnergyConcentration {
  int particles = 0;         // the most energetic ones looked at (≤ count)
  double share = 0;          // their part of E_k, 0 … 1 (0 at rest)
  int underconstrained = 0;  // of them, with fewer than dim + 1 contacts
};

template <int dim>
KineticEnergyConcentration kinetic_energy_concentration(const GranularSystem<dim>& system,
                                                        int count = 10);

/// K_d = (1/V) Σ_c k_c |b_c|² (n_c·e_d)⁴ over the particle contacts of the last force
/// evaluation, per axis d, with k_c the system's (servo_stiffness_sum; MD: k_n(δ_c)) [Pa].
template <int dim>
Vec<dim> axial_stiffness(const GranularSample<dim>& sample);

}  // namespace forcechain::dem
