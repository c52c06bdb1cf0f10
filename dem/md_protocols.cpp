#include "dem/md_protocols.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "core/errors.h"

namespace forcechain::dem {

namespace {

double get(const std::map<std::string, double>& state, const std::string& key) {
  const auto it = state.find(key);
  require_input(it != state.end(), "md restart: protocol state has no \"" + key + "\"");
  return it->second;
}

// The strain series of a protocol as flat state entries "series.<k>.<field>".
void store_series(const std::vector<StrainSample>& series, std::map<std::string, double>& s) {
  s["series.size"] = static_cast<double>(series.size());
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string p = "series." + std::to_string(k) + ".";
    s[p + "strain"] = series[k].strain;
    s[p + "solid_fraction"] = series[k].solid_fraction;
    s[p + "stress_ratio"] = series[k].stress_ratio;
    s[p + "pressure"] = series[k].pressure;
    s[p + "coordination"] = series[k].coordination;
  }
}

std::vector<StrainSample> load_series(const std::map<std::string, double>& s) {
  std::vector<StrainSample> series(static_cast<std::size_t>(get(s, "series.size")));
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string p = "series." + std::to_string(k) + ".";
    series[k] = {get(s, p + "strain"), get(s, p + "solid_fraction"), get(s, p + "stress_ratio"),
                 get(s, p + "pressure"), get(s, p + "coordination")};
  }
  return series;
}

template <int dim>
StressServo make_servo(const GranularSample<dim>& sample, const QuasistaticControl& control,
                       double target, double max_rate) {
  const double tau = control.servo_time_steps * sample.system().time_step();
  return StressServo{target, max_rate, tau, 4 * tau};
}

template <int dim>
double control_time(const GranularSample<dim>& sample, const QuasistaticControl& control) {
  return control.control_interval * sample.system().time_step();
}

void store_integrals(const std::array<double, 3>& j, std::map<std::string, double>& s) {
  for (int d = 0; d < 3; ++d) s["servo_integral." + std::to_string(d)] = j[d];
}

void load_integrals(const std::map<std::string, double>& s, std::array<double, 3>& j) {
  for (int d = 0; d < 3; ++d) j[d] = get(s, "servo_integral." + std::to_string(d));
}

void check_control(const QuasistaticControl& c) {
  const auto positive = [](double x, const std::string& what) {
    require_input(std::isfinite(x) && x > 0,
                  "md: \"" + what + "\" = " + figure(x) + " must be positive");
  };
  positive(c.inertial_number, "Inertial number");
  positive(c.pressure_tolerance, "Pressure tolerance");
  positive(c.unbalanced_force_tolerance, "Unbalanced force tolerance");
  positive(c.kinetic_energy_tolerance, "Kinetic energy tolerance");
  positive(c.servo_time_steps, "Servo time steps");
  require_input(std::isfinite(c.background_damping) && c.background_damping >= 0,
                "md: \"Background damping\" = " + figure(c.background_damping) + " must be ≥ 0");
  require_input(c.control_interval >= 1, "md: \"Control interval\" = " +
                                             std::to_string(c.control_interval) + " must be ≥ 1");
  require_input(c.max_steps >= 1, "md: \"Max steps\" must be ≥ 1");
}

void check_criterion(const CriticalStateCriterion& c) {
  require_input(c.max_strain > 0 && c.window > 0 && c.sample_interval > 0 &&
                    c.sample_interval < c.window && c.min_strain >= 0 &&
                    c.solid_fraction_tolerance > 0 && c.stress_ratio_tolerance > 0,
                "md: critical state criterion needs max strain, window > sample interval > 0, "
                "min strain ≥ 0 and positive tolerances (max strain " +
                    figure(c.max_strain) + ", window " + figure(c.window) + ", sample interval " +
                    figure(c.sample_interval) + ")");
}

// ---------------------------------------------------------------------------------------
// Isotropic loading (compaction, relaxation)

template <int dim>
class IsotropicProtocol : public MdProtocol<dim> {
 public:
  IsotropicProtocol(std::string name, double pressure, double reference, bool frictionless_first,
                    double compaction_inertial_number, const QuasistaticControl& control)
      : name_(std::move(name)),
        pressure_(pressure),
        reference_(reference),
        compaction_inertial_number_(compaction_inertial_number),
        control_(control),
        phase_(frictionless_first ? 0 : 1) {
    check_control(control);
    require_input(std::isfinite(pressure) && pressure >= 0,
                  "md: " + name_ + " pressure " + figure(pressure) + " Pa must be ≥ 0");
    require_input(std::isfinite(reference) && reference >= 0 && std::max(pressure, reference) > 0,
                  "md: " + name_ + " at pressure " + figure(pressure) +
                      " Pa needs a positive reference pressure (the scale of its tolerances)");
    require_input(!frictionless_first ||
                      (std::isfinite(compaction_inertial_number) && compaction_inertial_number > 0),
                  "md: \"Compaction inertial number\" = " + figure(compaction_inertial_number) +
                      " must be positive");
  }

  std::string name() const override { return name_; }
  std::string phase() const override {
    return phase_ == 0 ? "frictionless" : (phase_ == 1 ? "frictional" : "done");
  }
  double pressure_scale() const override { return std::max(pressure_, reference_); }

  bool control(GranularSample<dim>& sample) override {
    if (phase_ == 2) {  // resumed from a checkpoint written at its end: status() reads last_
      last_ = sample.figures(pressure_scale());
      return true;
    }
    sample.system().set_friction_enabled(phase_ == 1);
    const MdFigures<dim> f = sample.figures(pressure_scale());
    last_ = f;
    const double scale = pressure_scale();
    bool at_pressure = true;
    for (int d = 0; d < dim; ++d)
      at_pressure = at_pressure && std::abs(f.axial_pressure[d] - pressure_) <=
                                       control_.pressure_tolerance * scale;
    // Frictionless packings near jamming creep by bursts of rearrangement for a long time
    // under a servo; compaction only has to bring them to the pressure at rest, and static
    // equilibrium is required once friction is back.
    const bool balanced = phase_ == 0
                              ? f.kinetic_energy_ratio <= 100 * control_.kinetic_energy_tolerance
                              : f.unbalanced_force_ratio <= control_.unbalanced_force_tolerance &&
                                    f.kinetic_energy_ratio <= control_.kinetic_energy_tolerance;
    if (at_pressure && balanced) {
      ++phase_;
      if (phase_ == 2) {
        sample.set_strain_rates(Vec<dim>::Zero());
        return true;
      }
      sample.system().set_friction_enabled(true);
    }
    const double inertial = phase_ == 0 ? compaction_inertial_number_ : control_.inertial_number;
    const StressServo servo =
        make_servo(sample, control_, pressure_, sample.strain_rate_for(inertial, scale));
    const Vec<dim> k = axial_stiffness(sample);
    Vec<dim> rates;
    for (int d = 0; d < dim; ++d)
      rates[d] = servo.strain_rate(f.axial_pressure[d], k[d], integral_[d],
                                   control_time(sample, control_));
    sample.set_strain_rates(rates);
    return false;
  }

  std::vector<std::pair<std::string, double>> figures() const override {
    return {{"target_pressure", pressure_}};
  }
  std::string status() const override {
    return phase() + ", p = " + figure(last_.pressure) + " Pa (target " + figure(pressure_) +
           "), φ = " + figure(last_.solid_fraction) + ", unbalanced " +
           figure(last_.unbalanced_force_ratio, 2) + ", E_k ratio " +
           figure(last_.kinetic_energy_ratio, 2);
  }
  std::map<std::string, double> state() const override {
    std::map<std::string, double> s{{"phase", phase_}};
    store_integrals(integral_, s);
    return s;
  }
  void set_state(const std::map<std::string, double>& s) override {
    phase_ = static_cast<int>(get(s, "phase"));
    load_integrals(s, integral_);
  }

 private:
  std::string name_;
  double pressure_, reference_, compaction_inertial_number_;
  QuasistaticControl control_;
  int phase_;  // 0 frictionless, 1 frictional, 2 done
  MdFigures<dim> last_;
  std::array<double, 3> integral_{};  // servo integrals per axis [Pa·s]
};

// ---------------------------------------------------------------------------------------
// Strain-driven protocols to the critical state (triaxial, simple shear)

template <int dim>
class CriticalStateProtocol : public MdProtocol<dim> {
 public:
  CriticalStateProtocol(double pressure, const QuasistaticControl& control,
                        const CriticalStateCriterion& criterion)
      : pressure_(pressure), control_(control), criterion_(criterion) {
    check_control(control);
    check_criterion(criterion);
    require_input(std::isfinite(pressure) && pressure > 0,
                  "md: confining pressure " + figure(pressure) + " Pa must be positive");
  }
  std::string phase() const override { return done_ ? "done" : "loading"; }
  double pressure_scale() const override { return pressure_; }

  bool control(GranularSample<dim>& sample) override {
    if (done_) return true;
    if (!started_) start(sample);
    const double strain = current_strain(sample);
    if (series_.empty() || strain >= series_.back().strain + criterion_.sample_interval) {
      const MdFigures<dim> f = sample.figures(pressure_);
      series_.push_back(
          {strain, f.solid_fraction, stress_ratio(sample, f), f.pressure, f.coordination});
      test_ = test_steadiness(series_, criterion_);
    }
    if (test_.steady || strain >= criterion_.max_strain) {
      done_ = true;
      sample.set_strain_rates(Vec<dim>::Zero());
      return true;
    }
    drive(sample);
    return false;
  }

  std::vector<std::pair<std::string, double>> figures() const override {
    const StrainSample last = series_.empty() ? StrainSample{} : series_.back();
    return {{"strain", last.strain},
            {"critical_state_reached", test_.steady ? 1.0 : 0.0},
            {"critical_state.solid_fraction", test_.mean.solid_fraction},
            {"critical_state.stress_ratio", test_.mean.stress_ratio},
            {"critical_state.pressure", test_.mean.pressure},
            {"critical_state.coordination", test_.mean.coordination},
            {"critical_state.solid_fraction_change", test_.solid_fraction_change},
            {"critical_state.stress_ratio_change", test_.stress_ratio_change}};
  }
  std::string status() const override {
    if (series_.empty()) return "loading";
    const auto& s = series_.back();
    return "strain " + figure(s.strain, 3) + ", φ = " + figure(s.solid_fraction) +
           ", ratio = " + figure(s.stress_ratio, 3) + ", p = " + figure(s.pressure) + " Pa";
  }
  std::map<std::string, double> state() const override {
    std::map<std::string, double> s{
        {"started", started_}, {"done", done_}, {"reference", reference_}, {"rate", rate_}};
    store_series(series_, s);
    store_integrals(integral_, s);
    return s;
  }
  void set_state(const std::map<std::string, double>& s) override {
    started_ = get(s, "started") != 0;
    done_ = get(s, "done") != 0;
    reference_ = get(s, "reference");
    rate_ = get(s, "rate");
    series_ = load_series(s);
    load_integrals(s, integral_);
    test_ = test_steadiness(series_, criterion_);
  }

 protected:
  virtual void start(GranularSample<dim>& sample) = 0;
  virtual double current_strain(const GranularSample<dim>& sample) const = 0;
  virtual double stress_ratio(const GranularSample<dim>& sample, const MdFigures<dim>& f) const = 0;
  virtual void drive(GranularSample<dim>& sample) = 0;

  double pressure_;
  QuasistaticControl control_;
  CriticalStateCriterion criterion_;
  bool started_ = false, done_ = false;
  double reference_ = 0;  // triaxial: L_a at the start; shear: the time shearing started
  double rate_ = 0;       // shear: γ̇
  std::vector<StrainSample> series_;
  SteadinessTest test_;
  std::array<double, 3> integral_{};  // servo integrals per axis [Pa·s]
};

template <int dim>
class TriaxialProtocol : public CriticalStateProtocol<dim> {
  using Base = CriticalStateProtocol<dim>;

 public:
  using Base::Base;
  std::string name() const override { return dim == 3 ? "triaxial" : "biaxial"; }

 protected:
  static constexpr int axial = dim - 1;
  void start(GranularSample<dim>& sample) override {
    this->started_ = true;
    this->reference_ = sample.extent()[axial];
  }
  double current_strain(const GranularSample<dim>& sample) const override {
    return -std::log(sample.extent()[axial] / this->reference_);
  }
  double stress_ratio(const GranularSample<dim>&, const MdFigures<dim>& f) const override {
    double lateral = 0;
    for (int d = 0; d < axial; ++d) lateral += f.axial_pressure[d] / axial;
    return f.pressure > 0 ? (f.axial_pressure[axial] - lateral) / f.pressure : 0;
  }
  void drive(GranularSample<dim>& sample) override {
    const double rate = sample.strain_rate_for(this->control_.inertial_number, this->pressure_);
    const MdFigures<dim> f = sample.figures(this->pressure_);
    // Lateral servos may need to follow dilatancy at a few times the axial rate.
    const StressServo servo = make_servo(sample, this->control_, this->pressure_, 4 * rate);
    const Vec<dim> k = axial_stiffness(sample);
    Vec<dim> rates;
    for (int d = 0; d < axial; ++d)
      rates[d] = servo.strain_rate(f.axial_pressure[d], k[d], this->integral_[d],
                                   control_time(sample, this->control_));
    rates[axial] = -rate;
    sample.set_strain_rates(rates);
  }
};

class SimpleShearProtocol : public CriticalStateProtocol<2> {
  using Base = CriticalStateProtocol<2>;

 public:
  using Base::Base;
  std::string name() const override { return "simple shear"; }

 protected:
  void start(GranularSample<2>& sample) override {
    require_input(sample.boundary() == MdBoundary::periodic,
                  "md: simple shear needs Boundary = periodic (Lees–Edwards cell)");
    started_ = true;
    reference_ = sample.system().time();  // the time shearing started
    rate_ = sample.strain_rate_for(control_.inertial_number, pressure_);  // γ̇, constant
  }
  double current_strain(const GranularSample<2>& sample) const override {
    // γ = ∫ γ̇ dt at the constant γ̇ of this protocol.
    return rate_ * (sample.system().time() - reference_);
  }
  double stress_ratio(const GranularSample<2>&, const MdFigures<2>& f) const override {
    return f.axial_pressure[1] > 0 ? f.stress(0, 1) / f.axial_pressure[1] : 0;
  }
  void drive(GranularSample<2>& sample) override {
    const MdFigures<2> f = sample.figures(pressure_);
    const StressServo servo = make_servo(sample, control_, pressure_, rate_);
    const Vec<2> k = axial_stiffness(sample);
    const double normal_rate =
        servo.strain_rate(f.axial_pressure[1], k[1], integral_[1], control_time(sample, control_));
    sample.set_strain_rates(Vec<2>(0, normal_rate), rate_);
  }
};

template <int dim>
class VerticalCompressionProtocol : public MdProtocol<dim> {
 public:
  VerticalCompressionProtocol(double strain, double lateral, double reference,
                              const QuasistaticControl& control)
      : strain_(strain), lateral_(lateral), reference_(reference), control_(control) {
    check_control(control);
    require_input(std::isfinite(strain) && strain > 0 && strain < 1,
                  "md: vertical strain " + figure(strain) + " must be in (0, 1)");
    require_input(std::isfinite(lateral) && lateral >= 0,
                  "md: lateral pressure " + figure(lateral) + " Pa must be ≥ 0");
    require_input(std::isfinite(reference) && std::max(lateral, reference) > 0,
                  "md: vertical compression needs a positive Pressure or Reference pressure "
                  "(the scale of its rate and tolerances)");
  }
  std::string name() const override { return "vertical compression"; }
  std::string phase() const override {
    return phase_ == 0 ? "loading" : (phase_ == 1 ? "holding" : "done");
  }
  double pressure_scale() const override { return std::max(lateral_, reference_); }

  bool control(GranularSample<dim>& sample) override {
    constexpr int axial = dim - 1;
    if (phase_ == 2) {  // resumed from a checkpoint written at its end: status() reads last_
      last_ = sample.figures(pressure_scale());
      return true;
    }
    if (reference_length_ == 0) reference_length_ = sample.extent()[axial];
    const MdFigures<dim> f = sample.figures(pressure_scale());
    last_ = f;
    const double length = sample.extent()[axial];
    const double target = reference_length_ * (1 - strain_);
    const double interval = control_time(sample, control_);
    double axial_rate = 0;
    if (phase_ == 0) {
      const double rate = sample.strain_rate_for(control_.inertial_number, pressure_scale());
      // The last interval stops on the target length: ε̇ = −ΔL/(L Δt) at most. Within a
      // billionth of the imposed shortening the target counts as reached: the walls' positions
      // round, and an exact landing could then be approached forever (seen: a 300-disk sample
      // loading for 10^7 steps).
      const double remaining = (length - target) / (length * interval);
      axial_rate = -std::min(rate, std::max(remaining, 0.0));
      if (length - target <= 1e-9 * (reference_length_ - target)) {
        phase_ = 1;
        axial_rate = 0;
      }
    }
    if (phase_ == 1 && f.unbalanced_force_ratio <= control_.unbalanced_force_tolerance &&
        f.kinetic_energy_ratio <= control_.kinetic_energy_tolerance) {
      phase_ = 2;
      sample.set_strain_rates(Vec<dim>::Zero());
      return true;
    }
    const double max_lateral = sample.strain_rate_for(control_.inertial_number, pressure_scale());
    const StressServo servo = make_servo(sample, control_, lateral_, 4 * max_lateral);
    const Vec<dim> k = axial_stiffness(sample);
    Vec<dim> rates;
    for (int d = 0; d < axial; ++d)
      rates[d] = servo.strain_rate(f.axial_pressure[d], k[d], integral_[d], interval);
    rates[axial] = axial_rate;
    sample.set_strain_rates(rates);
    return false;
  }
  std::vector<std::pair<std::string, double>> figures() const override {
    return {{"vertical_strain", strain_}, {"reference_length", reference_length_}};
  }
  std::string status() const override {
    return phase() + ", p = " + figure(last_.pressure) +
           " Pa, axial p = " + figure(last_.axial_pressure[dim - 1]) + " Pa, unbalanced " +
           figure(last_.unbalanced_force_ratio, 2) + ", E_k ratio " +
           figure(last_.kinetic_energy_ratio, 2);
  }
  std::map<std::string, double> state() const override {
    std::map<std::string, double> s{{"phase", phase_}, {"reference_length", reference_length_}};
    store_integrals(integral_, s);
    return s;
  }
  void set_state(const std::map<std::string, double>& s) override {
    phase_ = static_cast<int>(get(s, "phase"));
    reference_length_ = get(s, "reference_length");
    load_integrals(s, integral_);
  }

 private:
  double strain_, lateral_, reference_;
  QuasistaticControl control_;
  int phase_ = 0;
  double reference_length_ = 0;
  std::array<double, 3> integral_{};
  MdFigures<dim> last_;
};

}  // namespace

template <int dim>
std::unique_ptr<MdProtocol<dim>> make_vertical_compression_protocol(
    double vertical_strain, double lateral_pressure, double reference_pressure,
    const QuasistaticControl& control) {
  return std::make_unique<VerticalCompressionProtocol<dim>>(vertical_strain, lateral_pressure,
                                                            reference_pressure, control);
}

template std::unique_ptr<MdProtocol<2>> make_vertical_compression_protocol<2>(
    double, double, double, const QuasistaticControl&);
template std::unique_ptr<MdProtocol<3>> make_vertical_compression_protocol<3>(
    double, double, double, const QuasistaticControl&);

SteadinessTest test_steadiness(const std::vector<StrainSample>& series,
                               const CriticalStateCriterion& criterion) {
  SteadinessTest t;
  if (series.empty()) return t;
  const double end = series.back().strain;
  // Least-squares slopes over the samples within the window.
  double n = 0, sx = 0, sxx = 0, sp = 0, sxp = 0, sq = 0, sxq = 0;
  StrainSample mean;
  for (auto it = series.rbegin(); it != series.rend() && it->strain >= end - criterion.window;
       ++it) {
    const double x = it->strain;
    n += 1;
    sx += x;
    sxx += x * x;
    sp += it->solid_fraction;
    sxp += x * it->solid_fraction;
    sq += it->stress_ratio;
    sxq += x * it->stress_ratio;
    mean.strain += it->strain;
    mean.solid_fraction += it->solid_fraction;
    mean.stress_ratio += it->stress_ratio;
    mean.pressure += it->pressure;
    mean.coordination += it->coordination;
  }
  t.samples = static_cast<int>(n);
  mean.strain /= n;
  mean.solid_fraction /= n;
  mean.stress_ratio /= n;
  mean.pressure /= n;
  mean.coordination /= n;
  t.mean = mean;
  const double denominator = n * sxx - sx * sx;
  if (n < 5 || !(denominator > 0)) return t;
  t.solid_fraction_change = (n * sxp - sx * sp) / denominator * criterion.window;
  t.stress_ratio_change = (n * sxq - sx * sq) / denominator * criterion.window;
  const bool long_enough = end >= criterion.min_strain + criterion.window &&
                           series.front().strain <= end - criterion.window;
  t.steady = long_enough &&
             std::abs(t.solid_fraction_change) <= criterion.solid_fraction_tolerance &&
             std::abs(t.stress_ratio_change) <= criterion.stress_ratio_tolerance;
  return t;
}

template <int dim>
std::unique_ptr<MdProtocol<dim>> make_isotropic_protocol(const std::string& name, double pressure,
                                                         double reference_pressure,
                                                         bool frictionless_first,
                                                         double compaction_inertial_number,
                                                         const QuasistaticControl& control) {
  return std::make_unique<IsotropicProtocol<dim>>(
      name, pressure, reference_pressure, frictionless_first, compaction_inertial_number, control);
}

template <int dim>
std::unique_ptr<MdProtocol<dim>> make_triaxial_protocol(double lateral_pressure,
                                                        const QuasistaticControl& control,
                                                        const CriticalStateCriterion& criterion) {
  return std::make_unique<TriaxialProtocol<dim>>(lateral_pressure, control, criterion);
}

std::unique_ptr<MdProtocol<2>> make_simple_shear_protocol(double normal_pressure,
                                                          const QuasistaticControl& control,
                                                          const CriticalStateCriterion& criterion) {
  return std::make_unique<SimpleShearProtocol>(normal_pressure, control, criterion);
}

template <int dim>
ProtocolOutcome run_protocol(
    GranularSample<dim>& sample, MdProtocol<dim>& protocol, const QuasistaticControl& control,
    const std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&)>& observer,
    long steps_already_run,
    const std::function<void(const GranularSample<dim>&, const MdProtocol<dim>&, const PhaseEnd&)>&
        phase_end) {
  check_control(control);
  ProtocolOutcome outcome;
  auto& system = sample.system();
  while (true) {
    // A protocol changes its phase (and may switch friction on) inside control(); the forces
    // of the ending phase are those of the steps before it, computed with this friction.
    const std::string phase = protocol.phase();
    const bool friction = system.friction_enabled();
    const bool stop = protocol.control(sample);
    if (phase_end && protocol.phase() != phase && phase != "done")
      phase_end(sample, protocol, PhaseEnd{phase, friction, true});
    if (stop) {
      outcome.converged = true;
      break;
    }
    if (steps_already_run + outcome.steps >= control.max_steps) {
      // (A phase begun by this control has run no step: nothing of it to report.)
      if (phase_end && protocol.phase() == phase)
        phase_end(sample, protocol, PhaseEnd{phase, friction, false});
      break;
    }
    for (long k = 0; k < control.control_interval; ++k) {
      system.step(k + 1 == control.control_interval);  // contacts read at the control only
      sample.damp(control.background_damping);
    }
    outcome.steps += control.control_interval;
    if (observer) observer(sample, protocol);
  }
  return outcome;
}

template std::unique_ptr<MdProtocol<2>> make_isotropic_protocol<2>(const std::string&, double,
                                                                   double, bool, double,
                                                                   const QuasistaticControl&);
template std::unique_ptr<MdProtocol<3>> make_isotropic_protocol<3>(const std::string&, double,
                                                                   double, bool, double,
                                                                   const QuasistaticControl&);
template std::unique_ptr<MdProtocol<2>> make_triaxial_protocol<2>(double, const QuasistaticControl&,
                                                                  const CriticalStateCriterion&);
template std::unique_ptr<MdProtocol<3>> make_triaxial_protocol<3>(double, const QuasistaticControl&,
                                                                  const CriticalStateCriterion&);
template ProtocolOutcome run_protocol<2>(
    GranularSample<2>&, MdProtocol<2>&, const QuasistaticControl&,
    const std::function<void(const GranularSample<2>&, const MdProtocol<2>&)>&, long,
    const std::function<void(const GranularSample<2>&, const MdProtocol<2>&, const PhaseEnd&)>&);
template ProtocolOutcome run_protocol<3>(
    GranularSample<3>&, MdProtocol<3>&, const QuasistaticControl&,
    const std::function<void(const GranularSample<3>&, const MdProtocol<3>&)>&, long,
    const std::function<void(const GranularSample<3>&, const MdProtocol<3>&, const PhaseEnd&)>&);

}  // namespace forcechain::dem
