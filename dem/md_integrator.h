#pragma once
// Soft-contact molecular dynamics (physics.md §3): velocity Verlet with rotations, forces
// from a Verlet neighbour list and the contact laws of this folder, rigid planar walls,
// periodic cells, optional gravity.
//
// One step (dt): half-kick v += dt/2 F/m, ω += dt/2 T/I; drift x += dt v (walls move with
// their prescribed velocity); forces F(x, v_half), T; half-kick. The velocity-dependent
// parts of the laws (dashpot, incremental tangential spring) read the half-step velocities,
// as LAMMPS does. Each step is checked for NaN/Inf (design.md): the first bad value throws
// NumericalError naming the step and the particle.
//
// Time step: dt = c·√(m_min/k_n,max) (physics.md §3). The contact time of the stiffest,
// lightest undamped pair is t_c = π√(m*/k_n) ≥ π√(m_min/(2 k_n,max)) ≈ 2.2·√(m_min/k_n,max),
// so c = 0.1 resolves every contact with at least ~22 steps. A larger c is an InputError
// unless allow_large_time_step.
//
// Pair loop: without rolling resistance the contacts are gathered in blocks of 32 and their
// laws evaluated in SIMD lanes (md_pair_block.h, the same laws as ContactModel::evaluate);
// with it, pair by pair through ContactModel::evaluate. Threads: the loop runs on the OpenMP
// threads (omp_get_max_threads()) when the list has at least MdParameters::threaded_pairs
// pairs, one contiguous range of pairs per thread; each particle's loads are summed in pair
// order, the same sums as the serial loop (the ranges after the first that touches a particle
// defer theirs), so the results do not depend on the thread count.
#include <cstddef>
#include <memory>
#include <vector>

#include "core/contact_network.h"
#include "core/md_state.h"
#include "dem/cell_boundary.h"
#include "dem/contact_geometry.h"
#include "dem/granular_system.h"
#include "dem/materials.h"
#include "dem/md_interaction.h"
#include "dem/neighbour_search.h"
#include "dem/normal_laws.h"
#include "dem/particle_state.h"
#include "dem/rolling_resistance.h"
#include "dem/tangential_spring.h"
#include "dem/walls.h"

namespace forcechain::dem {

enum class NormalLawKind { linear, hertz_mindlin };

// The contacts' histories and forces, plain data (core/md_state.h).
using forcechain::ContactForce;
using forcechain::ContactHistory;
using forcechain::MdContact;

/// The laws of one pair of materials (or a material and a wall), built from its
/// PairParameters: the normal law (linear spring-dashpot with γ_n from e and the pair's m*,
/// or Hertz–Mindlin), the tangential spring (linear k_t, or Mindlin with G*), and rolling
/// resistance when μ_r > 0 (k_r = 2.25 k_n μ_r² R*², Ai et al. 2011, with the normal
/// stiffness at the current overlap for Hertz).
class ContactModel {
 public:
  /// damping_rate > 0: the linear law's dashpot is γ_n = damping_rate·m* (LAMMPS
  /// gran/hooke's γ_n) instead of the restitution's 2 ζ(e) √(k_n m*).
  /// tangential_damping_rate > 0: a tangential dashpot γ_t = rate·m* (LAMMPS
  /// gran/hooke/history's γ_t) on top of the spring.
  ContactModel(NormalLawKind normal_law, const PairParameters& parameters, double damping_rate = 0,
               double tangential_damping_rate = 0);

  NormalLawKind normal_law() const noexcept { return normal_law_; }
  const PairParameters& parameters() const noexcept { return parameters_; }
  bool has_rolling_resistance() const noexcept { return parameters_.rolling_friction > 0; }
  /// The damping ratio of the pair's restitution: ζ(e) of the linear law (γ_n = 2 ζ √(k_n m*))
  /// or η(e) of Hertz (γ_n = 2 η √(S_n m*), hertz_damping_ratio).
  double damping_ratio() const noexcept { return damping_ratio_; }

  /// Normal stiffness at this overlap: k_n (linear) or S_n = 2 E* √(R* δ) (Hertz) [N/m].
  double normal_stiffness(double overlap, double effective_radius) const;
  /// Updates the history and returns the forces; zero (and a fresh history) when δ ≤ 0.
  template <int dim>
  ContactForce<dim> evaluate(const ContactGeometry<dim>& g, ContactHistory<dim>& history) const {
    return evaluate(g, history.tangential, &history.rolling);
  }
  /// The same with the two parts of the history apart; `rolling` may be null when the pair
  /// has no rolling resistance (the MD pair loop keeps rolling histories only when a
  /// material has μ_r > 0). Inline: the pair loop calls it once per contact and step.
  /// `slip_work`, when given, is increased by the work that sliding dissipates in this step
  /// (TangentialSpring::force).
  template <int dim>
  ContactForce<dim> evaluate(const ContactGeometry<dim>& g, TangentialHistory<dim>& tangential,
                             RollingHistory<dim>* rolling, double* slip_work = nullptr) const;
  /// The normal and tangential forces from the kinematics alone (no rolling moment: for
  /// pairs without rolling resistance).
  template <int dim>
  ContactForce<dim> evaluate(const ContactKinematics<dim>& k, TangentialHistory<dim>& tangential,
                             double* slip_work = nullptr) const;
  /// The elastic part of the normal force: k_n δ or (4/3) E* √(R* δ) δ [N] (0 apart).
  double elastic_normal_force(double overlap, double effective_radius) const;
  /// Elastic energy stored in the contact: ½ k_n δ² or (8/15) E* √R* δ^(5/2), plus the
  /// linear tangential spring's |s|²/(2 k_t) (the Mindlin spring's energy is not a function
  /// of the state and is left out) [J].
  template <int dim>
  double elastic_energy(double overlap, double effective_radius,
                        const ContactHistory<dim>& history) const;

 private:
  NormalLawKind normal_law_;
  PairParameters parameters_;
  double damping_ratio_;            // ζ(e) (linear) or η(e) (Hertz)
  double damping_rate_;             // γ_n/m* when > 0
  double tangential_damping_rate_;  // γ_t/m* when > 0
  HertzMindlin hertz_;
  TangentialSpring tangential_;
};

// Inline: the MD pair loop calls these once per contact and step.
template <int dim>
FORCECHAIN_HOT_INLINE ContactForce<dim> ContactModel::evaluate(const ContactKinematics<dim>& g,
                                                               TangentialHistory<dim>& tangential,
                                                               double* slip_work) const {
  ContactForce<dim> out;
  if (g.overlap <= 0) {
    tangential = TangentialHistory<dim>();
    return out;
  }
  const double vn = detail::dot<dim>(g.relative_velocity, g.normal);
  if (normal_law_ == NormalLawKind::linear) {
    // γ_n = 2 ζ(e) √(k_n m*) with this pair's m* (LinearNormal::from_restitution), or a
    // fixed rate times m*.
    const double k = parameters_.normal_stiffness;
    const double gamma = damping_rate_ > 0 ? damping_rate_ * g.effective_mass
                                           : 2 * damping_ratio_ * std::sqrt(k * g.effective_mass);
    out.normal_force = LinearNormal::force(k, gamma, g.overlap, vn);  // k checked at construction
  } else {
    out.normal_force = hertz_.force(g.overlap, vn, g.effective_radius, g.effective_mass);
  }
  out.tangential_force =
      tangential_.force(g, out.normal_force, tangential,
                        tangential_damping_rate_ > 0 ? tangential_damping_rate_ * g.effective_mass
                                                     : tangential_.damping(),
                        slip_work);
  return out;
}

template <int dim>
FORCECHAIN_HOT_INLINE ContactForce<dim> ContactModel::evaluate(const ContactGeometry<dim>& g,
                                                               TangentialHistory<dim>& tangential,
                                                               RollingHistory<dim>* rolling_history,
                                                               double* slip_work) const {
  ContactForce<dim> out = evaluate(kinematics(g), tangential, slip_work);
  if (g.overlap <= 0) {
    if (rolling_history) *rolling_history = RollingHistory<dim>();
    return out;
  }
  if (has_rolling_resistance() && rolling_history) {
    const double kn = normal_stiffness(g.overlap, g.effective_radius);
    const double mu_r = parameters_.rolling_friction;
    const double kr = 2.25 * kn * mu_r * mu_r * g.effective_radius * g.effective_radius;
    if (kr > 0) {
      const RollingResistance rolling(kr, mu_r);
      out.rolling_moment = rolling.moment(g, out.normal_force, *rolling_history);
    }
  }
  return out;
}

template <int dim>
struct MdParameters {
  NormalLawKind normal_law = NormalLawKind::linear;
  /// dt [s]; 0: time_step_factor·√(m_min/k_n,max).
  double time_step = 0;
  double time_step_factor = 0.05;      // c used when time_step = 0
  double max_time_step_factor = 0.1;   // c above this is an InputError...
  bool allow_large_time_step = false;  // ...unless forced
  /// Hertz: δ/R_min at which k_n,max is estimated for the time step check.
  double hertz_reference_overlap = 0.01;
  Vec<dim> gravity = Vec<dim>::Zero();  // [m/s²]
  double skin = 0;                      // Verlet skin [m]; 0: 0.2·r_min
  /// > 0: linear normal dashpot γ_n = rate·m* [1/s] for every pair (as LAMMPS gran/hooke),
  /// replacing the restitution coefficients; 0: γ_n from e.
  double normal_damping_rate = 0;
  /// > 0: tangential dashpot γ_t = rate·m* [1/s] for every pair and wall pair (LAMMPS
  /// gran/hooke/history: γ_n/2 by default); 0: no tangential dashpot.
  double tangential_damping_rate = 0;
  /// The pair loop runs on the OpenMP threads from this many neighbour pairs (serial below).
  /// bench/README.md, 2 threads on the project's machine: 0.9× at 4.8e3 pairs, 0.8–1.6× at
  /// 3.8e4 (its two cores do not run alike, and a static split waits for the slower one),
  /// 1.6–1.8× at 1.0e6.
  std::size_t threaded_pairs = 100000;
  /// The pair loop prefetches the far particles' data from this many particles on (their
  /// packed state, 128 B each, then outgrows the caches of the machines measured).
  std::size_t prefetch_particles = 30000;
};

/// Energy flows of an MdSystem's steps since MdSystem::start_energy_ledger(), for the budget
///   W_boundary = ΔE_k + ΔE_elastic + ΔE_gravity + D_damping + D_friction
/// (E_k, E_elastic, E_gravity: MdSystem's kinetic_energy, elastic_energy, gravitational_energy).
/// Each step adds its powers times dt, with the forces of the step and the velocities after its
/// second kick: velocity Verlet changes the kinetic energy of the half-step velocities by
/// exactly dt Σ F·v with those, so the budget closes up to terms that do not accumulate and
/// the O(dt²) errors of contacts opening or closing within a step.
/// The slip work is summed per thread's range of pairs when the pair loop is threaded, so it
/// rounds differently with the thread count (the rest does not).
/// Counted: the linear and Hertz normal dashpots, sliding at the Coulomb cap (exact for the
/// linear tangential spring), walls and the deforming cell. Not counted: a tangential dashpot,
/// rolling resistance, pair interactions (bonds, bridges), the clamps of platen particles and
/// any damping applied to the velocities between steps (MdSample::damp).
struct EnergyLedger {
  /// By the walls on the particles, Σ −F_w·v_w dt, and by the deforming cell,
  /// Σ (Σ_c f_c ⊗ b_c) : L dt over the particle contacts [J].
  double boundary_work = 0;
  /// Dissipated by the normal dashpots: Σ_c (f_n − f_n^el) v_n dt, the cut at f_n = 0
  /// included (f_n^el the law's elastic force, v_n the approach speed) [J].
  double normal_damping = 0;
  /// Dissipated by sliding at the Coulomb cap (TangentialSpring::force's slip work) [J].
  double friction = 0;
  long steps = 0;
};

/// The whole dynamic state of an MdSystem, for checkpoints (core/md_state.h):
/// restore(snapshot()) continues the run bit for bit (serial).
using forcechain::MdSnapshot;

/// The soft-contact granular system (GranularSystem): its cell and walls are a CellBoundary,
/// advanced in each step after the drift.
template <int dim>
class MdSystem final : public GranularSystem<dim> {
 public:
  /// Validates everything (particles, walls, parameters, materials: InputError), checks the
  /// time step and evaluates the forces at the initial state (no history increment).
  MdSystem(ParticleState<dim> particles, const Box<dim>& box, std::vector<PlaneWall<dim>> walls,
           MaterialTable materials, const MdParameters<dim>& parameters);

  /// One velocity Verlet step. NumericalError on the first non-finite value.
  /// record_contacts = false: the pair forces of this step are not stored (saves their
  /// memory traffic), so contacts(), stress_moment(), contact_network(),
  /// unbalanced_force_ratio() and snapshot() are unavailable (std::logic_error) until a step
  /// that records them.
  void step(bool record_contacts = true) override;
  /// `steps` steps; only the last records its contacts.
  void run(long steps);

  /// After changing positions (not velocities) by hand, call refresh_forces().
  ParticleState<dim>& particles() override {
    // The contacts of the last evaluation, before the positions change (if it recorded them).
    if (contacts_recorded_) update_contacts();
    kicks_current_ = false;  // the masses may change too
    return particles_;
  }
  const ParticleState<dim>& particles() const override { return particles_; }
  /// The box, the walls, the velocity gradient and the Lees–Edwards offset (also through
  /// GranularSystem's box(), walls(), set_velocity_gradient(), ...).
  CellBoundary<dim>& cell() override { return cell_; }
  const CellBoundary<dim>& cell() const override { return cell_; }
  const MaterialTable& materials() const { return materials_; }
  const NeighbourList<dim>& neighbour_list() const { return list_; }
  const ContactModel& pair_model(int material_a, int material_b) const;
  const ContactModel& wall_model(int material, int wall_material) const;

  double time_step() const override { return dt_; }
  /// √(m_min/k_n,max) [s], the unit of the time step factor c.
  double time_step_scale() const { return time_scale_; }
  double time() const override { return time_; }
  long steps() const override { return steps_; }

  /// Σ ½ m v² and Σ ½ I ω² [J].
  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  double kinetic_energy() const override {
    return translational_kinetic_energy() + rotational_kinetic_energy();
  }
  /// Elastic energy of all contacts (particle and wall) at the current positions [J].
  double elastic_energy() const;
  /// Σ −m g·x [J] (0 without gravity).
  double gravitational_energy() const;
  /// mean_i |F_i| / mean_c |f_c| over the contacts of the last force evaluation
  /// (particles, walls and the pairs held by interactions); +∞ when no contact carries a
  /// force.
  double unbalanced_force_ratio() const override;
  /// Particle contacts of the last force evaluation (method "md", kind contact). Wall
  /// contacts are not interparticle contacts: see PlaneWall::force.
  ContactNetwork<dim> contact_network() const override;
  /// Built on first use after each force evaluation (from the positions of that evaluation
  /// and its stored pair forces); not safe to call from several threads at once.
  const std::vector<MdContact<dim>>& contacts() const override {
    update_contacts();
    return contacts_;
  }
  /// The intact cohesive bonds of the interactions.
  std::size_t bonded_contacts() const override;
  /// With k_c the k_n of each contact's pair of materials at its overlap (GranularSystem).
  Vec<dim> servo_stiffness_sum() const override;
  /// With the first pair of materials' k_n or E* (GranularSystem).
  double pressure_over_stiffness(double pressure, double mean_diameter) const override;

  /// Recomputes the forces at the current state without advancing any history.
  void refresh_forces();

  /// Starts (or restarts, from zero) the energy ledger: from the next step on, each step also
  /// records its contacts and accumulates the work and dissipation of EnergyLedger (an extra
  /// pass over the contacts; the pair loop is otherwise the same). stop_energy_ledger() ends
  /// it, keeping the figures.
  void start_energy_ledger();
  void stop_energy_ledger() { ledger_on_ = false; }
  const EnergyLedger& energy_ledger() const { return ledger_; }

  // Homogeneous deformation of the cell (set_velocity_gradient, velocity_gradient(),
  // lees_edwards_offset(): GranularSystem, CellBoundary): each step maps the centres affinely
  // after the drift; velocities stay the fluctuations about u = L x, so contacts see
  // v_j − v_i + L b.

  /// Gravity [m/s²] from the next force evaluation on (e.g. an incline tilted step by step).
  void set_gravity(const Vec<dim>& gravity);
  const Vec<dim>& gravity() const { return parameters_.gravity; }

  /// Friction off (μ = μ_r = 0 for every pair and wall pair: the compaction protocol) or
  /// restored to the materials' values. Takes effect at the next force evaluation.
  void set_friction_enabled(bool enabled) override;
  bool friction_enabled() const override { return friction_enabled_; }

  /// Σ_i V_i σ_i at the last force evaluation: Σ f_on_i ⊗ b_ij over particle contacts,
  /// Σ f_on_i ⊗ (foot of c_i on the wall's plane − c_i) over wall contacts and platen
  /// particles, plus the interactions' share (Love–Weber; negative-definite under
  /// compression) [N·m in 3D, N in 2D].
  const Mat<dim>& stress_moment() const override {
    update_contacts();
    return stress_moment_;
  }
  /// stress_moment()/box volume: the contact stress of a periodic cell [Pa].
  Mat<dim> cell_stress() const { return stress_moment() / cell_.box().volume(); }

  /// Adds a pair interaction (bonds, bridges), evaluated after the contact laws.
  void add_interaction(std::unique_ptr<MdInteraction<dim>> interaction);
  const std::vector<std::unique_ptr<MdInteraction<dim>>>& interactions() const {
    return interactions_;
  }

  MdSnapshot<dim> snapshot() const;
  /// Continues from a snapshot of a system built with the same particles' count, walls,
  /// materials, parameters and interactions (InputError naming the mismatch otherwise).
  void restore(const MdSnapshot<dim>& snapshot);

 private:
  /// record: store the pair forces for contacts() and the rest (step(record_contacts)).
  void compute_forces(double dt, bool record = true);
  void compute_pair_forces(double dt, bool record);
  /// The ledger's share of the step just made (after its second kick).
  void account_energy();
  /// Builds contacts_ and stress_moment_ from the stored pair forces when they are stale.
  void update_contacts() const;
  void update_neighbours();
  void check_finite(const char* stage) const;
  void build_models();
  void update_suspended();

  ParticleState<dim> particles_;
  CellBoundary<dim> cell_;
  MaterialTable materials_;
  MdParameters<dim> parameters_;
  std::vector<ContactModel> pair_models_;  // materials × materials
  std::vector<ContactModel> wall_models_;  // materials × walls
  NeighbourList<dim> list_;
  // Per pair of the list: the tangential spring histories, and the rolling ones only when a
  // material has rolling resistance (rolling_ is empty otherwise): the pair loop streams
  // through these every step, so they are kept no larger than the laws need.
  std::vector<TangentialHistory<dim>> history_;
  std::vector<RollingHistory<dim>> rolling_history_;
  bool rolling_ = false;           // some pair of materials has μ_r > 0
  std::vector<char> history_set_;  // parallel to history_: 0 when the entry is known fresh
  std::vector<std::vector<ContactHistory<dim>>> wall_history_;  // [wall][particle]
  // Per pair of the list, written by the force loop: whether it was a contact, its forces.
  // contacts_ and stress_moment_ are built from them on demand (update_contacts).
  struct PairForce {
    double normal_force;
    Vec<dim> tangential_force;
  };
  std::vector<char> pair_contact_;
  std::vector<PairForce> pair_force_;
  std::vector<AngularVec<dim>> pair_rolling_moment_;  // only when rolling_
  /// Threaded force loop (md_forces.cpp): per particle the first of the threads' pair ranges
  /// that touches it (it adds the particle's loads in place); the loads of later ranges on it,
  /// deferred per range and added after in range order.
  struct DeferredLoad {
    int particle;
    Vec<dim> force;
    AngularVec<dim> torque;
  };
  std::vector<int> first_range_;
  std::vector<std::vector<DeferredLoad>> deferred_;
  std::vector<double> range_slip_work_;  // per range of the threaded loop (energy ledger)
  std::size_t ranges_builds_ = static_cast<std::size_t>(-1), ranges_pairs_ = 0;
  long ranges_team_ = 0;
  /// The particles' state as the SIMD pair block gathers it, copied at each evaluation.
  struct PackedParticle {
    Vec<dim> position, velocity;
    AngularVec<dim> angular_velocity;
    double radius, mass;
  };
  std::vector<PackedParticle> packed_;
  mutable std::vector<MdContact<dim>> contacts_;
  mutable bool contacts_current_ = true;
  bool contacts_recorded_ = true;  // the last force evaluation stored its pair forces
  Mat<dim> other_stress_moment_ = Mat<dim>::Zero();  // walls and interactions
  double wall_contact_force_sum_ = 0;
  int wall_contact_count_ = 0;
  double dt_ = 0, time_scale_ = 0, time_ = 0;
  long steps_ = 0;
  bool friction_enabled_ = true;
  mutable Mat<dim> stress_moment_ = Mat<dim>::Zero();
  std::vector<std::unique_ptr<MdInteraction<dim>>> interactions_;
  std::vector<char> suspended_;  // parallel to list_.pairs(): contact law suspended
  bool any_suspended_ = false;
  // dt/(2m) and dt/(2I) per particle for the kicks, recomputed after particles() or a restore.
  std::vector<double> kick_mass_, kick_inertia_;
  bool kicks_current_ = false;
  std::size_t suspended_builds_ = 0, suspended_revisions_ = 0;
  // Energy ledger: on from start_energy_ledger(); per force evaluation of a step, the slip
  // work of the contacts and the walls' contacts (the dashpot's part of f_n, for the
  // full-step approach speed).
  bool ledger_on_ = false;
  EnergyLedger ledger_;
  double step_slip_work_ = 0;
  struct WallContactFlow {
    int wall, particle;
    double damping_force;           // f_n − f_n^el [N]
    Vec<dim> normal, lever, force;  // n (into the wall), contact point − c_i, f on i
  };
  std::vector<WallContactFlow> wall_flows_;
};

}  // namespace forcechain::dem
