#pragma once
// Loading protocols of MD (physics.md §3): isotropic compaction (friction off, then
// restored), relaxation at a given (e.g. zero) pressure, triaxial compression (3D; biaxial
// in 2D) at constant lateral stress, simple shear (2D, Lees–Edwards) at constant normal
// stress. Each protocol is a small state machine that the driver run_protocol() calls every
// control interval: it reads the sample's stress, sets the strain rates (stress servos,
// StressServo) and says whether its stop criterion holds. Its state (phase, references,
// the strain series of the critical-state test) is a flat map, for checkpoints. They drive
// any GranularSample, whichever method steps its system (MD, CD).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem/md_sample.h"

namespace forcechain::dem {

/// Quasistatic control and equilibrium criteria shared by the protocols.
struct QuasistaticControl {
  double inertial_number = 1e-3;     // I of the loading (sets the strain rates)
  double pressure_tolerance = 0.01;  // |p_d − p_target| ≤ tol·p_scale on every axis
  double unbalanced_force_tolerance = 1e-3;
  double kinetic_energy_tolerance = 1e-6;  // E_k/(p_scale V_s)
  double background_damping = 0;           // viscous rate on the velocities [1/s]
  long control_interval = 10;              // steps between servo updates and checks
  double servo_time_steps = 200;           // τ of the servos, in time steps
  long max_steps = 10000000;               // per protocol; beyond it: not converged
};

/// The critical state: steady solid fraction and stress ratio over a strain window.
struct CriticalStateCriterion {
  double max_strain = 0.5;                  // stop here in any case
  double min_strain = 0.1;                  // steadiness is tested from here on
  double window = 0.1;                      // strain window of the test
  double solid_fraction_tolerance = 0.003;  // |fitted change of φ over the window|
  double stress_ratio_tolerance = 0.03;     // |fitted change of q/p (or μ) over the window|
  double sample_interval = 0.002;           // strain between samples
};

/// One sample of a strain series.
struct StrainSample {
  double strain = 0, solid_fraction = 0, stress_ratio = 0, pressure = 0, coordination = 0;
};

/// Least-squares changes of φ and of the stress ratio over the last `window` of strain
/// (slope × window) and whether both are within tolerance; false with fewer than 5 samples
/// in the window or before min_strain.
struct SteadinessTest {
  bool steady = false;
  double solid_fraction_change = 0, stress_ratio_change = 0;
  StrainSample mean;  // over the window
  int samples = 0;
};
SteadinessTest test_steadiness(const std::vector<StrainSample>& series,
                               const CriticalStateCriterion& criterion);

template <int dim>
class MdProtocol {
 public:
  virtual ~MdProtocol() = default;
  /// "isotropic compaction", "relaxation", "triaxial", "biaxial", "simple shear".
  virtual std::string name() const = 0;
  virtual std::string phase() const = 0;
  /// Sets the controls for the next interval; true when the stop criterion holds (the
  /// sample is then left at rest: strain rates zero).
  virtual bool control(GranularSample<dim>& sample) = 0;
  /// Its own results for the summary (critical state, strain reached, ...).
  virtual std::vector<std::pair<std::string, double>> figures() const = 0;
  /// A one-line status for progress lines.
  virtual std::string status() const = 0;
  virtual std::map<std::string, double> state() const = 0;
  virtual void set_state(const std::map<std::string, double>& state) = 0;
  /// The pressure scale of I, E_k/(p V_s) and the tolerances [Pa].
  virtual double pressure_scale() const = 0;
};

/// Isotropic stress-controlled loading to `pressure` [Pa] on every axis: with
/// `frictionless_first`, phase "frictionless" (μ = 0, strain rates from
/// compaction_inertial_number) until equilibrium, then phase "frictional" (friction restored,
/// control.inertial_number) until equilibrium again (the compaction protocol); without, one
/// phase (the relaxation protocol, e.g. at pressure 0 with reference_pressure the scale).
/// Equilibrium: every |p_d − p| ≤ tol·p_scale, unbalanced-force ratio and E_k/(p_scale V_s)
/// below their tolerances (p_scale = max(p, reference_pressure)); the frictionless phase
/// ends at the pressure with E_k/(p_scale V_s) ≤ 100·tol (frictionless packings creep by
/// rearrangements under a servo for long; static equilibrium is required with friction).
template <int dim>
std::unique_ptr<MdProtocol<dim>> make_isotropic_protocol(const std::string& name, double pressure,
                                                         double reference_pressure,
                                                         bool frictionless_first,
                                                         double compaction_inertial_number,
                                                         const QuasistaticControl& control);

/// Axial compression along the last axis (z in 3D, y in 2D) at the strain rate of
/// control.inertial_number at `lateral_pressure`, the other axes held at that pressure by
/// servos, until the critical state (or max_strain). Strain: ε_a = −ln(L_a/L_a⁰); stress
/// ratio q/p with q = p_a − mean lateral p_d.
template <int dim>
std::unique_ptr<MdProtocol<dim>> make_triaxial_protocol(double lateral_pressure,
                                                        const QuasistaticControl& control,
                                                        const CriticalStateCriterion& criterion);

/// Simple shear of a 2D periodic cell (Lees–Edwards): shear rate γ̇ = L_xy from
/// control.inertial_number at `normal_pressure`, σ_yy held by a servo on L_yy, L_x fixed,
/// until the critical state (or max_strain). Strain γ = ∫γ̇ dt; stress ratio
/// μ* = σ_xy/(−σ_yy).
std::unique_ptr<MdProtocol<2>> make_simple_shear_protocol(double normal_pressure,
                                                          const QuasistaticControl& control,
                                                          const CriticalStateCriterion& criterion);

/// Strain-controlled compression along the last axis to an engineering strain
/// `vertical_strain` (L_a = L_a⁰ (1 − ε); positive shortens), as the LEM's vertical
/// compression: phase "loading" at the rate of control.inertial_number at
/// p_scale = max(lateral_pressure, reference_pressure), the lateral axes held at
/// lateral_pressure (0: free) by servos; then phase "holding" at that strain until
/// equilibrium (unbalanced-force ratio and E_k/(p_scale V_s) below their tolerances).
template <int dim>
std::unique_ptr<MdProtocol<dim>> make_vertical_compression_protocol(
    double vertical_strain, double lateral_pressure, double reference_pressure,
    const QuasistaticControl& control);

struct ProtocolOutcome {
  bool converged = false;  // the stop criterion held (else: max steps reached)
  long steps = 0;          // steps run by this call
};

/// The end of one phase of a protocol: its criterion held (the protocol went on to its next
/// phase, or stopped), or the step limit came first. The sample is as the phase left it: its
/// contact forces are those of the phase's last step, computed with `friction_enabled`.
struct PhaseEnd {
  std::string phase;  // the phase that ended
  bool friction_enabled = true;
  bool converged = true;  // false: control.max_steps reached within the phase
};

/// Runs the protocol from the sample's current state: control, then control_interval steps
/// (each followed by the background damping), the observer after each interval, until the
/// protocol stops or it has run control.max_steps steps in all (counted from
/// `steps_already_run`, for restarts). `phase_end` is called at the end of each phase, before
/// the next phase's first step (a phase that had ended before a restart is not reported again).
template <int dim>
ProtocolOutcome run_protocol(
    GranularSample<dim>& sample, MdProtocol<dim>& protocol, const QuasistaticControl& control,
    const std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&)>& observer,
    long steps_already_run = 0,
    const std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&, const PhaseEnd&)>&
        phase_end = {});

/// The same for an MdSample, whose observers see it as one (its system() the MdSystem).
template <int dim>
ProtocolOutcome run_protocol(
    MdSample<dim>& sample, MdProtocol<dim>& protocol, const QuasistaticControl& control,
    const std::function<void(const MdSample<dim>&, const MdProtocol<dim>&)>& observer,
    long steps_already_run = 0,
    const std::function<void(const MdSample<dim>&, const MdProtocol<dim>&, const PhaseEnd&)>&
        phase_end = {}) {
  // The observers are called with `sample` itself.
  const auto as_md = [](const GranularSample<dim>& s) -> const MdSample<dim>& {
    return static_cast<const MdSample<dim>&>(s);
  };
  std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&)> observe;
  if (observer)
    observe = [&](const GranularSample<dim>& s, const MdProtocol<dim>& p) {
      observer(as_md(s), p);
    };
  std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&, const PhaseEnd&)> end;
  if (phase_end)
    end = [&](const GranularSample<dim>& s, const MdProtocol<dim>& p, const PhaseEnd& e) {
      phase_end(as_md(s), p, e);
    };
  return run_protocol<dim>(static_cast<GranularSample<dim>&>(sample), protocol, control, observe,
                           steps_already_run, end);
}

}  // namespace forcechain::dem
