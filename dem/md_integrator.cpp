#include "dem/md_integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "core/errors.h"

namespace forcechain::dem {

namespace {

HertzMindlin make_hertz(NormalLawKind kind, const PairParameters& p) {
  if (kind == NormalLawKind::hertz_mindlin)
    return HertzMindlin(p.effective_youngs_modulus, p.restitution);
  return HertzMindlin(1, 1);  // unused placeholder: the linear law is built per contact
}

TangentialSpring make_tangential(NormalLawKind kind, const PairParameters& p) {
  if (kind == NormalLawKind::hertz_mindlin)
    return TangentialSpring::mindlin(p.effective_shear_modulus, p.friction);
  return TangentialSpring::linear(p.tangential_stiffness, p.friction);
}

template <int dim>
std::string vector_text(const Eigen::Matrix<double, dim, 1>& v) {
  std::ostringstream out;
  out.precision(10);
  out << "(";
  for (int d = 0; d < dim; ++d) out << (d ? ", " : "") << v[d];
  out << ")";
  return out.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// ContactModel

ContactModel::ContactModel(NormalLawKind normal_law, const PairParameters& parameters,
                           double damping_rate, double tangential_damping_rate)
    : normal_law_(normal_law),
      parameters_(parameters),
      damping_rate_(damping_rate),
      tangential_damping_rate_(tangential_damping_rate),
      hertz_(make_hertz(normal_law, parameters)),
      tangential_(make_tangential(normal_law, parameters)) {
  if (normal_law == NormalLawKind::linear) {
    LinearNormal(parameters.normal_stiffness, 0);  // validates k_n
    damping_ratio_ = linear_damping_ratio(parameters.restitution);
  } else {
    damping_ratio_ = hertz_.damping_ratio();
  }
}

double ContactModel::normal_stiffness(double overlap, double effective_radius) const {
  if (normal_law_ == NormalLawKind::linear) return parameters_.normal_stiffness;
  return hertz_.stiffness(overlap, effective_radius);
}

double ContactModel::elastic_normal_force(double overlap, double effective_radius) const {
  if (overlap <= 0) return 0;
  if (normal_law_ == NormalLawKind::linear) return parameters_.normal_stiffness * overlap;
  return hertz_.elastic_force(overlap, effective_radius);
}

template <int dim>
double ContactModel::elastic_energy(double overlap, double effective_radius,
                                    const ContactHistory<dim>& history) const {
  if (overlap <= 0) return 0;
  if (normal_law_ == NormalLawKind::linear) {
    const double kt = parameters_.tangential_stiffness;
    return 0.5 * parameters_.normal_stiffness * overlap * overlap +
           (kt > 0 ? history.tangential.spring.squaredNorm() / (2 * kt) : 0.0);
  }
  return 8.0 / 15.0 * hertz_.effective_youngs_modulus() * std::sqrt(effective_radius) *
         std::pow(overlap, 2.5);
}

// ---------------------------------------------------------------------------------------
// MdSystem

template <int dim>
MdSystem<dim>::MdSystem(ParticleState<dim> particles, const Box<dim>& box,
                        std::vector<PlaneWall<dim>> walls, MaterialTable materials,
                        const MdParameters<dim>& parameters)
    : particles_(std::move(particles)),
      cell_(box, std::move(walls), "md"),
      materials_(std::move(materials)),
      parameters_(parameters),
      list_(typename NeighbourList<dim>::Parameters{}) {
  const std::size_t n = particles_.size();
  require_input(n > 0, "md: no particles");
  require_input(materials_.materials() > 0, "md: the material table has no material");
  particles_.validate(materials_.materials());
  for (const auto& wall : cell_.walls()) wall.validate(materials_.walls());
  cell_.check_clamps(particles_.clamp);
  require_input(parameters_.gravity.allFinite(), "md: gravity is not finite");
  require_input(std::isfinite(parameters_.time_step) && parameters_.time_step >= 0,
                "md: \"time step\" = " + figure(parameters_.time_step) +
                    " must be positive (or 0: from the time step factor)");
  require_input(
      std::isfinite(parameters_.max_time_step_factor) && parameters_.max_time_step_factor > 0,
      "md: \"max time step factor\" = " + figure(parameters_.max_time_step_factor) +
          " must be positive");

  require_input(
      std::isfinite(parameters_.normal_damping_rate) && parameters_.normal_damping_rate >= 0,
      "md: \"normal damping rate\" = " + figure(parameters_.normal_damping_rate) +
          " 1/s must be ≥ 0");
  require_input(std::isfinite(parameters_.tangential_damping_rate) &&
                    parameters_.tangential_damping_rate >= 0,
                "md: \"tangential damping rate\" = " + figure(parameters_.tangential_damping_rate) +
                    " 1/s must be ≥ 0");
  build_models();
  const int nm = materials_.materials();

  // Time step: dt = c √(m_min/k_n,max) over the materials present and the walls present.
  double m_min = std::numeric_limits<double>::infinity(), r_min = m_min;
  std::vector<char> present(nm, 0);
  for (std::size_t i = 0; i < n; ++i) {
    m_min = std::min(m_min, particles_.mass[i]);
    r_min = std::min(r_min, particles_.radius[i]);
    present[particles_.material[i]] = 1;
  }
  const double reference_overlap = parameters_.hertz_reference_overlap * r_min;
  double k_max = 0;
  for (int a = 0; a < nm; ++a) {
    if (!present[a]) continue;
    for (int b = 0; b < nm; ++b)
      if (present[b])
        k_max = std::max(k_max, pair_model(a, b).normal_stiffness(reference_overlap, r_min / 2));
    for (const auto& wall : cell_.walls())
      k_max =
          std::max(k_max, wall_model(a, wall.material).normal_stiffness(reference_overlap, r_min));
  }
  require_input(std::isfinite(k_max) && k_max > 0,
                "md: the largest normal stiffness k_n,max = " + figure(k_max) +
                    " N/m must be positive and finite");
  time_scale_ = std::sqrt(m_min / k_max);
  if (parameters_.time_step > 0) {
    dt_ = parameters_.time_step;
  } else {
    require_input(
        std::isfinite(parameters_.time_step_factor) && parameters_.time_step_factor > 0,
        "md: \"time step factor\" = " + figure(parameters_.time_step_factor) + " must be positive");
    dt_ = parameters_.time_step_factor * time_scale_;
  }
  const double c = dt_ / time_scale_;
  if (c > parameters_.max_time_step_factor && !parameters_.allow_large_time_step) {
    throw InputError(
        "md: time step dt = " + figure(dt_) + " s is c = " + figure(c) +
        " × √(m_min/k_n,max) = " + figure(time_scale_) + " s (m_min = " + figure(m_min) +
        " kg, k_n,max = " + figure(k_max) + " N/m; the shortest contact lasts about t_c = " +
        "π√(m_min/(2 k_n,max)) = " + figure(M_PI * std::sqrt(m_min / (2 * k_max))) + " s, i.e. " +
        figure(M_PI * std::sqrt(m_min / (2 * k_max)) / dt_) + " steps); expected c ≤ " +
        figure(parameters_.max_time_step_factor) + ": lower the time step (dt ≤ " +
        figure(parameters_.max_time_step_factor * time_scale_) +
        " s) or allow a large time step explicitly (md: \"Allow large time step\" = true)");
  }

  double skin = parameters_.skin > 0 ? parameters_.skin : 0.2 * r_min;
  require_input(std::isfinite(skin), "md: skin is not finite");
  list_ = NeighbourList<dim>(typename NeighbourList<dim>::Parameters{skin});
  wall_history_.assign(cell_.walls().size(), std::vector<ContactHistory<dim>>(n));
  refresh_forces();
}

template <int dim>
void MdSystem<dim>::build_models() {
  // Laws per pair of materials and per material–wall pair.
  const int nm = materials_.materials(), nw = materials_.walls();
  const auto with_friction = [this](PairParameters p) {
    if (!friction_enabled_) p.friction = p.rolling_friction = 0;
    return p;
  };
  pair_models_.clear();
  wall_models_.clear();
  rolling_ = false;
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) rolling_ = rolling_ || materials_.pair(a, b).rolling_friction > 0;
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      pair_models_.emplace_back(parameters_.normal_law, with_friction(materials_.pair(a, b)),
                                parameters_.normal_damping_rate,
                                parameters_.tangential_damping_rate);
  for (int a = 0; a < nm; ++a)
    for (int w = 0; w < nw; ++w)
      wall_models_.emplace_back(parameters_.normal_law, with_friction(materials_.wall_pair(a, w)),
                                parameters_.normal_damping_rate,
                                parameters_.tangential_damping_rate);
}

template <int dim>
void MdSystem<dim>::set_gravity(const Vec<dim>& gravity) {
  require_input(gravity.allFinite(), "md: gravity is not finite");
  parameters_.gravity = gravity;
}

template <int dim>
void MdSystem<dim>::set_friction_enabled(bool enabled) {
  if (enabled == friction_enabled_) return;
  friction_enabled_ = enabled;
  build_models();
}

template <int dim>
void MdSystem<dim>::add_interaction(std::unique_ptr<MdInteraction<dim>> interaction) {
  require_input(interaction != nullptr, "md: null interaction");
  interactions_.push_back(std::move(interaction));
  suspended_builds_ = static_cast<std::size_t>(-1);  // recompute the suspended flags
  refresh_forces();
}

template <int dim>
void MdSystem<dim>::update_suspended() {
  std::size_t revisions = 0;
  bool any = false;
  for (const auto& x : interactions_) {
    revisions += x->suspended_revision();
    any = any || !x->suspended_contacts().empty();
  }
  if (list_.builds() == suspended_builds_ && revisions == suspended_revisions_) return;
  suspended_builds_ = list_.builds();
  suspended_revisions_ = revisions;
  const auto& pairs = list_.pairs();
  suspended_.assign(pairs.size(), 0);
  any_suspended_ = any;
  if (!any) return;
  // Both sorted by (i, j): one merge per interaction.
  for (const auto& x : interactions_) {
    const auto& held = x->suspended_contacts();
    std::size_t q = 0;
    for (std::size_t k = 0; k < pairs.size() && q < held.size(); ++k) {
      const std::pair<int, int> key(pairs[k].i, pairs[k].j);
      while (q < held.size() && held[q] < key) ++q;
      if (q < held.size() && held[q] == key) suspended_[k] = 1;
    }
  }
}

template <int dim>
const ContactModel& MdSystem<dim>::pair_model(int a, int b) const {
  return pair_models_[static_cast<std::size_t>(a) * materials_.materials() + b];
}

template <int dim>
const ContactModel& MdSystem<dim>::wall_model(int a, int w) const {
  return wall_models_[static_cast<std::size_t>(a) * materials_.walls() + w];
}

template <int dim>
void MdSystem<dim>::update_neighbours() {
  auto& x = particles_.position;
  if (!list_.needs_rebuild(x, cell_.box(), cell_.lees_edwards_offset())) return;
  // A non-finite centre asks for a rebuild (its displacement is not below the skin): it is
  // reported here, as a numerical failure, before the search would reject it as input.
  check_finite("drift");
  const std::size_t n = particles_.size();
  // Wrap the centres into the cell on periodic axes (only here, where the list is rebuilt
  // anyway), remembering by how many cell lengths each moved, so that the histories can be
  // matched with the new images (CellBoundary::wrap).
  std::vector<std::array<int, dim>> wrapped(n);
  for (std::size_t i = 0; i < n; ++i) wrapped[i] = cell_.wrap(x[i]);
  const std::vector<NeighbourPair<dim>> old_pairs = list_.pairs();
  std::vector<std::size_t> old_rows;
  const bool had_list = !old_pairs.empty() || list_.builds() > 0;
  if (had_list) {
    old_rows.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) old_rows[i] = list_.row_begin(static_cast<int>(i));
  }
  std::vector<TangentialHistory<dim>> old_history = std::move(history_);
  std::vector<RollingHistory<dim>> old_rolling = std::move(rolling_history_);
  list_.build(x, particles_.radius, cell_.box(), cell_.lees_edwards_offset());
  const auto& pairs = list_.pairs();
  history_.assign(pairs.size(), TangentialHistory<dim>());
  rolling_history_.assign(rolling_ ? pairs.size() : 0, RollingHistory<dim>());
  history_set_.assign(pairs.size(), 0);
  if (!had_list) return;
  // Match by (i, j, image): both lists are grouped by i, so only row i is scanned.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    for (std::size_t q = old_rows[p.i]; q < old_rows[p.i + 1]; ++q) {
      const auto& o = old_pairs[q];
      if (o.j != p.j) continue;
      bool same = true;
      for (int d = 0; d < dim; ++d)
        same = same && o.image[d] + wrapped[p.j][d] - wrapped[p.i][d] == p.image[d];
      if (same) {
        history_[k] = old_history[q];
        if (rolling_ && q < old_rolling.size()) rolling_history_[k] = old_rolling[q];
        history_set_[k] = 1;
        break;
      }
    }
  }
}

template <int dim>
void MdSystem<dim>::refresh_forces() {
  // dt = 0: the incremental springs and rolling moments are evaluated without increment.
  compute_forces(0);
  check_finite("force evaluation");
}

template <int dim>
void MdSystem<dim>::check_finite(const char* stage) const {
  const auto& s = particles_;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char* what = nullptr;
    std::string value;
    if (!s.position[i].allFinite()) {
      what = "position";
      value = vector_text<dim>(s.position[i]);
    } else if (!s.velocity[i].allFinite()) {
      what = "velocity";
      value = vector_text<dim>(s.velocity[i]);
    } else if (!s.angular_velocity[i].allFinite()) {
      what = "angular velocity";
      value = vector_text<angular_dim<dim>>(s.angular_velocity[i]);
    } else if (!s.force[i].allFinite()) {
      what = "force";
      value = vector_text<dim>(s.force[i]);
    } else if (!s.torque[i].allFinite()) {
      what = "torque";
      value = vector_text<angular_dim<dim>>(s.torque[i]);
    }
    if (what) {
      std::ostringstream out;
      out.precision(10);
      out << "md: step " << steps_ << " (t = " << time_ << " s, " << stage << "): particle " << i
          << " has a non-finite " << what << " " << value << " (radius " << s.radius[i]
          << " m, mass " << s.mass[i] << " kg)";
      throw NumericalError(out.str());
    }
  }
}

namespace {

/// x − x is 0 for every finite x and NaN otherwise: folded into the kick loops, this flags a
/// non-finite value (a sum that overflows only costs the full check_finite scan).
inline bool not_finite(double sum) { return !(sum - sum == 0); }

template <int n>
inline double component_sum(const Eigen::Matrix<double, n, 1>& v) {
  double s = v[0];
  for (int d = 1; d < n; ++d) s += v[d];
  return s;
}

}  // namespace

template <int dim>
void MdSystem<dim>::step(bool record_contacts) {
  auto& s = particles_;
  const std::size_t n = s.size();
  const double h = 0.5 * dt_;
  ++steps_;
  time_ += dt_;
  // Finite values stay finite through the first kick and the drift unless they overflow;
  // what does not is caught after the second kick (a non-finite force makes a non-finite
  // velocity) or, for a centre, when it asks for a list rebuild (update_neighbours).
  if (!s.clamp.empty()) cell_.hold_clamped(s);
  if (!kicks_current_ || kick_mass_.size() != n) {
    kick_mass_.resize(n);
    kick_inertia_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      kick_mass_[i] = h / s.mass[i];
      // A held rotation: no kick, the angular velocity keeps its value.
      kick_inertia_[i] = !s.rotation_held.empty() && s.rotation_held[i] ? 0.0 : h / s.inertia[i];
    }
    kicks_current_ = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    s.velocity[i] += kick_mass_[i] * s.force[i];
    s.angular_velocity[i] += kick_inertia_[i] * s.torque[i];
    s.position[i] += dt_ * s.velocity[i];
  }
  // The walls' and the cell's motion; an affine map of the centres can overflow: the full scan.
  if (cell_.advance(dt_, s.position)) check_finite("drift");
  compute_forces(dt_, record_contacts || ledger_on_);
  bool bad = false;
  for (std::size_t i = 0; i < n; ++i) {
    s.velocity[i] += kick_mass_[i] * s.force[i];
    s.angular_velocity[i] += kick_inertia_[i] * s.torque[i];
    bad |= not_finite(component_sum<dim>(s.velocity[i]) +
                      component_sum<angular_dim<dim>>(s.angular_velocity[i]));
  }
  if (bad) check_finite("kick");
  if (ledger_on_) account_energy();
}

template <int dim>
void MdSystem<dim>::start_energy_ledger() {
  ledger_ = EnergyLedger();
  ledger_on_ = true;
}

template <int dim>
void MdSystem<dim>::run(long steps) {
  for (long k = 0; k < steps; ++k) step(k + 1 == steps);
}

template <int dim>
double MdSystem<dim>::translational_kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm();
  return e;
}

template <int dim>
double MdSystem<dim>::rotational_kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    e += 0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();
  return e;
}

template <int dim>
double MdSystem<dim>::elastic_energy() const {
  const auto& s = particles_;
  double e = 0;
  const auto& pairs = list_.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    const Vec<dim> branch = s.position[p.j] +
                            image_shift<dim>(p.image, cell_.box(), cell_.lees_edwards_offset()) -
                            s.position[p.i];
    const double overlap = s.radius[p.i] + s.radius[p.j] - branch.norm();
    const double r = s.radius[p.i] * s.radius[p.j] / (s.radius[p.i] + s.radius[p.j]);
    if (k < suspended_.size() && suspended_[k]) continue;
    ContactHistory<dim> h;
    h.tangential = history_[k];
    e += pair_model(s.material[p.i], s.material[p.j]).elastic_energy(overlap, r, h);
  }
  for (std::size_t w = 0; w < cell_.walls().size(); ++w)
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double overlap = s.radius[i] - cell_.walls()[w].distance(s.position[i]);
      e += wall_model(s.material[i], cell_.walls()[w].material)
               .elastic_energy(overlap, s.radius[i], wall_history_[w][i]);
    }
  for (const auto& x : interactions_) e += x->energy();
  return e;
}

template <int dim>
double MdSystem<dim>::gravitational_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    e -= particles_.mass[i] * parameters_.gravity.dot(particles_.position[i]);
  return e;
}

template <int dim>
double MdSystem<dim>::unbalanced_force_ratio() const {
  update_contacts();
  // Pairs held by interactions (bonds, bridges) carry forces as contacts do.
  ContactNetwork<dim> held;
  for (const auto& x : interactions_) x->add_to_network(held);
  const std::size_t contacts = contacts_.size() + wall_contact_count_ + held.size();
  if (contacts == 0) return std::numeric_limits<double>::infinity();
  double contact_sum = wall_contact_force_sum_;
  for (const auto& c : contacts_) contact_sum += c.force.force_on_i(c.normal).norm();
  for (std::size_t k = 0; k < held.size(); ++k)
    contact_sum += std::hypot(held.normal_force[k], held.tangential_force[k].norm());
  if (!(contact_sum > 0)) return std::numeric_limits<double>::infinity();
  double resultant_sum = 0;
  for (const auto& f : particles_.force) resultant_sum += f.norm();
  return (resultant_sum / particles_.size()) / (contact_sum / contacts);
}

template <int dim>
ContactNetwork<dim> MdSystem<dim>::contact_network() const {
  ContactNetwork<dim> network;
  network.method = "md";
  for (const auto& c : contacts())
    network.add(c.i, c.j, c.point, c.normal, c.branch, c.force.normal_force,
                c.force.tangential_force, ContactKind::contact);
  for (const auto& x : interactions_) x->add_to_network(network);
  return network;
}

template <int dim>
std::size_t MdSystem<dim>::bonded_contacts() const {
  if (interactions_.empty()) return 0;
  ContactNetwork<dim> held;
  for (const auto& x : interactions_) x->add_to_network(held);
  std::size_t bonds = 0;
  for (const ContactKind kind : held.kind) bonds += kind == ContactKind::cohesive_bond;
  return bonds;
}

template <int dim>
Vec<dim> MdSystem<dim>::servo_stiffness_sum() const {
  const auto& p = particles_;
  return dem::servo_stiffness_sum<dim>(contacts(), [&](const MdContact<dim>& c, double length) {
    const double overlap = p.radius[c.i] + p.radius[c.j] - length;
    const double r = p.radius[c.i] * p.radius[c.j] / (p.radius[c.i] + p.radius[c.j]);
    return pair_model(p.material[c.i], p.material[c.j]).normal_stiffness(overlap, r);
  });
}

template <int dim>
double MdSystem<dim>::pressure_over_stiffness(double pressure, double mean_diameter) const {
  const ContactModel& model = pair_model(0, 0);
  if (model.normal_law() == NormalLawKind::linear)
    return pressure * std::pow(mean_diameter, dim - 2) / model.parameters().normal_stiffness;
  return pressure / model.parameters().effective_youngs_modulus;
}

template <int dim>
MdSnapshot<dim> MdSystem<dim>::snapshot() const {
  MdSnapshot<dim> s;
  s.particles = particles_;
  static_cast<CellState<dim>&>(s) = cell_.state();
  s.neighbours = list_.state();
  s.history.resize(history_.size());
  for (std::size_t k = 0; k < history_.size(); ++k) {
    s.history[k].tangential = history_[k];
    if (rolling_) s.history[k].rolling = rolling_history_[k];
  }
  s.wall_history = wall_history_;
  s.contacts = contacts();
  s.wall_contact_force_sum = wall_contact_force_sum_;
  s.wall_contact_count = wall_contact_count_;
  s.stress_moment = stress_moment();
  s.time = time_;
  s.steps = steps_;
  s.friction_enabled = friction_enabled_;
  for (const auto& x : interactions_) s.interaction_states.push_back(x->state());
  return s;
}

template <int dim>
void MdSystem<dim>::restore(const MdSnapshot<dim>& s) {
  const auto count = [](std::size_t k) { return std::to_string(k); };
  require_input(s.particles.size() == particles_.size(),
                "md restart: the checkpoint has " + count(s.particles.size()) +
                    " particles, the scene " + count(particles_.size()));
  require_input(s.walls.size() == cell_.walls().size(),
                "md restart: the checkpoint has " + count(s.walls.size()) + " walls, the scene " +
                    count(cell_.walls().size()));
  require_input(s.interaction_states.size() == interactions_.size(),
                "md restart: the checkpoint has " + count(s.interaction_states.size()) +
                    " pair interactions (bonds, bridges), the scene " +
                    count(interactions_.size()));
  require_input(s.history.size() == s.neighbours.pairs.size(),
                "md restart: " + count(s.history.size()) + " contact histories for " +
                    count(s.neighbours.pairs.size()) + " neighbour pairs");
  require_input(s.wall_history.size() == cell_.walls().size(),
                "md restart: wall histories for " + count(s.wall_history.size()) + " walls");
  for (const auto& h : s.wall_history)
    require_input(h.size() == particles_.size(),
                  "md restart: wall history of " + count(h.size()) + " particles");
  s.particles.validate(materials_.materials());
  cell_.check_clamps(s.particles.clamp);
  particles_ = s.particles;
  kicks_current_ = false;
  list_.set_state(s.neighbours);
  history_.resize(s.history.size());
  rolling_history_.assign(rolling_ ? s.history.size() : 0, RollingHistory<dim>());
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    history_[k] = s.history[k].tangential;
    if (rolling_) rolling_history_[k] = s.history[k].rolling;
  }
  history_set_.assign(history_.size(), 1);
  ranges_builds_ = static_cast<std::size_t>(-1);  // the restored list may have other pairs
  wall_history_ = s.wall_history;
  contacts_ = s.contacts;
  contacts_current_ = true;
  contacts_recorded_ = true;
  wall_contact_force_sum_ = s.wall_contact_force_sum;
  wall_contact_count_ = s.wall_contact_count;
  stress_moment_ = s.stress_moment;
  cell_.set_state(s);
  time_ = s.time;
  steps_ = s.steps;
  if (s.friction_enabled != friction_enabled_) {
    friction_enabled_ = s.friction_enabled;
    build_models();
  }
  for (std::size_t k = 0; k < interactions_.size(); ++k)
    interactions_[k]->set_state(s.interaction_states[k]);
  suspended_builds_ = static_cast<std::size_t>(-1);
  update_suspended();
}

template double ContactModel::elastic_energy<2>(double, double, const ContactHistory<2>&) const;
template double ContactModel::elastic_energy<3>(double, double, const ContactHistory<3>&) const;
template class MdSystem<2>;
template class MdSystem<3>;

}  // namespace forcechain::dem
