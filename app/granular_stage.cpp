#include "app/granular_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "app/parameters.h"
#include "core/errors.h"
#include "dem/capillary.h"
#include "dem/md_capillary.h"
#include "dem/particle_state.h"

namespace forcechain::app {

namespace {

/// `box` grown to hold every particle whole.
template <int dim>
Box<dim> holding(Box<dim> box, const std::vector<Vec<dim>>& centre,
                 const std::vector<double>& radius) {
  for (std::size_t i = 0; i < centre.size(); ++i)
    for (int d = 0; d < dim; ++d) {
      box.min[d] = std::min(box.min[d], centre[i][d] - radius[i]);
      box.max[d] = std::max(box.max[d], centre[i][d] + radius[i]);
    }
  return box;
}

}  // namespace

template <int dim>
GranularStart<dim> prepare_sample(const RunContext<dim>& ctx, const SampleSpec& spec,
                                  const dem::MaterialTable& materials,
                                  const ParticleState<dim>* restart_particles,
                                  const CellState<dim>* restart_cell) {
  const std::string& stage = spec.stage;
  const bool periodic = spec.periodic();
  const bool restart = restart_particles && restart_cell;
  GranularStart<dim> out;
  Box<dim> faces;  // Crop margin: the cropped domain, whose bottom and top hold the platens
  if (restart) {
    out.particles = *restart_particles;
    out.box = restart_cell->box;
  } else {
    require_input(ctx.packing.has_value(), "stage " + stage +
                                               " needs a packing: add packing before " + stage +
                                               " in Stages, or set Restart");
    const Packing<dim>& packing = *ctx.packing;
    out.box = packing.box;
    for (int d = 0; d < dim; ++d)
      require_input(out.box.periodic[d] == periodic,
                    stage + ": Boundary = " + spec.boundary + " needs a packing that is " +
                        (periodic ? "periodic on every axis (Packing/Periodic = true)"
                                  : "not periodic (Packing/Periodic = false)"));
    Packing<dim> plain = packing;
    plain.label.clear();  // one material
    std::vector<int> clamp;
    if (spec.crop_margin > 0) {
      // The LEM's cropped domain: what lies outside goes, the particles across its bottom and
      // top faces are clamped to the walls there (walls 2(dim−1) and 2(dim−1) + 1).
      const double margin = 2 * packing.max_radius() * spec.crop_margin;
      Box<dim> domain = packing.box;
      domain.min.array() += margin;
      domain.max.array() -= margin;
      require_entry((domain.extent().array() > 0).all(), entry_name(stage, "Crop margin"),
                    figure(spec.crop_margin), "a margin that leaves a non-empty domain");
      Packing<dim> kept;
      out.original_packing = packing;
      constexpr int vertical = dim - 1;
      for (std::size_t i = 0; i < plain.size(); ++i) {
        const Vec<dim>& c = plain.center[i];
        const double r = plain.radius[i];
        bool inside = true;
        for (int d = 0; d < dim; ++d)
          inside = inside && c[d] + r > domain.min[d] && c[d] - r < domain.max[d];
        if (!inside) continue;
        kept.add(c, r);
        out.original_index.push_back(int(i));
        const bool bottom = c[vertical] - r < domain.min[vertical];
        const bool top = c[vertical] + r > domain.max[vertical];
        require_input(!(bottom && top), stage + ": Crop margin = " + figure(spec.crop_margin) +
                                            " leaves a sample lower than one particle");
        clamp.push_back(bottom ? 2 * vertical : (top ? 2 * vertical + 1 : -1));
      }
      require_input(!kept.center.empty(),
                    stage + ": Crop margin = " + figure(spec.crop_margin) + " leaves no particle");
      faces = domain;
      // The system's box holds every centre (platen particles may have theirs outside).
      out.box = holding(domain, kept.center, kept.radius);
      kept.box = out.box;
      plain = kept;
    }
    out.particles = dem::particles_from_packing(plain, materials);
    out.particles.clamp = clamp;
  }
  if (restart) {
    out.walls = restart_cell->walls;
  } else if (!periodic) {
    // The walls enclose the box and every particle: a trimmed deposition keeps particles
    // that stick out of its top by less than a radius, which must not start overlapping a
    // wall.
    Box<dim> enclosing = holding(out.box, out.particles.position, out.particles.radius);
    if (spec.crop_margin > 0) {
      // The platen walls lie on the cropped faces (their particles straddle them).
      enclosing.min[dim - 1] = faces.min[dim - 1];
      enclosing.max[dim - 1] = faces.max[dim - 1];
    }
    out.walls = dem::box_walls<dim>(enclosing);
  }
  return out;
}

template <int dim>
void report_platens(RunContext<dim>& ctx, const SampleSpec& spec,
                    const dem::GranularSystem<dim>& system) {
  const auto& clamp = system.particles().clamp;
  if (clamp.empty()) return;
  const auto& walls = system.walls();
  std::vector<int> held(walls.size(), 0);
  for (int w : clamp)
    if (w >= 0) ++held[static_cast<std::size_t>(w)];
  for (std::size_t w = 0; w < held.size(); ++w)
    if (held[w] > 0)
      ctx.summary.set(spec.stage + ".platen_particles." + walls[w].name,
                      static_cast<long long>(held[w]));
  ctx.reporter.message(
      spec.stage, std::to_string(system.particles().size()) +
                      " particles in the cropped sample (Crop margin " + figure(spec.crop_margin) +
                      "), " + std::to_string(held[2 * dim - 2]) + " clamped to the bottom wall, " +
                      std::to_string(held[2 * dim - 1]) + " to the top");
}

template <int dim>
void add_interactions(RunContext<dim>& ctx, const std::string& stage, const InteractionSpec& spec,
                      const dem::GranularSystem<dim>& system,
                      const std::function<void(std::unique_ptr<dem::MdInteraction<dim>>)>& add,
                      const std::vector<std::vector<double>>* restart_states,
                      const std::string& restart_path) {
  const auto& s = system.particles();
  if (spec.bonds) {
    dem::BondLaw law = spec.bond_law;
    if (law.stiffness.bending == 0) {
      // A bond as wide as R*: k_b = k_n R*², each bond scaled by R*/⟨R*⟩ (md_bonds.h).
      double radius = 0;
      for (double r : s.radius) radius += r;
      law.reference_radius = 0.5 * radius / s.size();
      law.stiffness.bending = law.stiffness.normal * law.reference_radius * law.reference_radius;
    }
    if (restart_states) {
      // The bonds of the run that wrote the checkpoint, not those of its present contacts.
      require_input(!restart_states->empty(),
                    stage + ": checkpoint " + restart_path + " holds no cohesive bonds");
      add(std::make_unique<dem::CohesiveBonds<dim>>(
          s.position, s.radius, system.box(), system.lees_edwards_offset(), law,
          dem::CohesiveBonds<dim>::pairs_of_state(restart_states->front())));
    } else {
      add(std::make_unique<dem::CohesiveBonds<dim>>(s.position, s.radius, system.box(),
                                                    system.lees_edwards_offset(), law,
                                                    spec.bond_formation_tolerance));
    }
  }
  if (spec.water_content > 0) {
    double solid_mass = 0;
    for (double m : s.mass) solid_mass += m;
    const double volume = dem::liquid_volume_from_water_content(spec.water_content, solid_mass);
    double diameter = 0;
    for (double r : s.radius) diameter += 2 * r;
    dem::CapillaryParameters capillary;
    capillary.max_reach = spec.capillary_reach * diameter / s.size();
    add(std::make_unique<dem::CapillaryBridges<dim>>(
        s.position, s.radius, system.box(), system.lees_edwards_offset(),
        dem::CapillaryLaw(spec.surface_tension, spec.contact_angle), volume, capillary));
    ctx.summary.set(stage + ".liquid_volume", volume);
  }
}

ResumePoint resume_point(const io::MdProtocolState& saved,
                         const std::vector<std::string>& protocols, const std::string& stage,
                         const std::string& restart_path) {
  const auto& values = saved.values;
  require_input(values.count("protocol_index") && values.count("protocol_steps"),
                stage + ": checkpoint " + restart_path + " has no protocol position");
  ResumePoint out;
  out.protocol = static_cast<std::size_t>(values.at("protocol_index"));
  out.steps = static_cast<long>(values.at("protocol_steps"));
  require_input(out.protocol < protocols.size() && protocols[out.protocol] == saved.protocol,
                stage + ": checkpoint " + restart_path + " stopped in protocol \"" +
                    saved.protocol + "\", which is not protocol " +
                    std::to_string(out.protocol + 1) + " of this scene's Protocols");
  for (const auto& [key, value] : values)
    if (key.rfind("protocol.", 0) == 0) out.state[key.substr(9)] = value;
  return out;
}

namespace {

/// Where the kinetic energy sits when a protocol did not come to rest (the hint names the
/// usual cause in wet and loose packings), for its summary key and message.
template <int dim>
std::string energy_hint(Summary& summary, const std::string& key,
                        const dem::GranularSystem<dim>& system) {
  const dem::KineticEnergyConcentration e = dem::kinetic_energy_concentration(system, 10);
  summary.set(key + "kinetic_energy_top_share", e.share);
  std::string hint = "; the " + std::to_string(e.particles) + " most energetic particles hold " +
                     figure(100 * e.share, 3) + " % of E_k, " + std::to_string(e.underconstrained) +
                     " of them with fewer than " + std::to_string(dim + 1) + " contacts";
  if (e.share > 0.5 && 2 * e.underconstrained >= e.particles)
    hint +=
        " (rattlers, or particles held by bridges rolling on their neighbours: "
        "motions no contact law damps; Background damping ends them)";
  return hint;
}

}  // namespace

template <int dim>
bool run_protocols(RunContext<dim>& ctx, dem::GranularSample<dim>& sample,
                   const ProtocolLoop<dim>& loop, const ResumePoint& resume,
                   std::vector<PhaseContactNetwork<dim>>& phases) {
  const std::string& stage = loop.stage;
  const dem::QuasistaticControl& control = loop.control;
  auto& system = sample.system();
  bool all_converged = true;
  for (std::size_t k = resume.protocol; k < loop.protocols.size(); ++k) {
    const std::string& name = loop.protocols[k];
    auto protocol = loop.make_protocol(k);
    const long already = k == resume.protocol ? resume.steps : 0;
    if (k == resume.protocol && !resume.state.empty()) protocol->set_state(resume.state);
    const auto write_checkpoint = [&](long steps_done) {
      if (!ctx.is_root()) return;
      io::MdProtocolState state;
      state.protocol = name;
      state.phase = protocol->phase();
      state.values["protocol_index"] = static_cast<double>(k);
      state.values["protocol_steps"] = static_cast<double>(steps_done);
      for (const auto& [key, value] : protocol->state()) state.values["protocol." + key] = value;
      state.scene = ctx.scene_path;
      loop.write_checkpoint(state, phases);
    };
    ScopedTimer timer(ctx.timings, stage + "." + name);
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    long steps_done = already;
    const long step0 = system.steps();
    const auto observer = [&](const dem::GranularSample<dim>& s, const dem::MdProtocol<dim>& pr) {
      steps_done = already + (s.system().steps() - step0);
      const long step = s.system().steps();
      if (loop.write_output && loop.output_interval > 0 &&
          step % loop.output_interval < control.control_interval)
        loop.write_output();
      if (loop.checkpoint_interval > 0 &&
          step % loop.checkpoint_interval < control.control_interval)
        write_checkpoint(steps_done);
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() >= 2.0) {
        last = now;
        const double seconds = std::chrono::duration<double>(now - start).count();
        ctx.reporter.message(stage, name + ": step " + std::to_string(step) + " (" +
                                        figure((step - step0) / seconds, 3) + " steps/s), " +
                                        pr.status());
      }
    };
    const auto phase_end = [&](const dem::GranularSample<dim>& s, const dem::MdProtocol<dim>& pr,
                               const dem::PhaseEnd& end) {
      PhaseContactNetwork<dim> record;
      record.protocol = name;
      record.protocol_index = static_cast<int>(k);
      record.phase = end.phase;
      record.friction = end.friction_enabled ? loop.friction : 0.0;
      record.converged = end.converged;
      record.steps = s.system().steps();
      const dem::MdFigures<dim> f = s.figures(pr.pressure_scale());
      record.solid_fraction = f.solid_fraction;
      record.pressure = f.pressure;
      record.network = s.system().contact_network();
      phases.push_back(std::move(record));
    };
    const dem::ProtocolOutcome outcome =
        dem::run_protocol<dim>(sample, *protocol, control, observer, already, phase_end);
    steps_done = already + outcome.steps;
    const dem::MdFigures<dim> f = sample.figures(protocol->pressure_scale());
    const std::string key = stage + ".protocols." + std::to_string(k) + ".";
    ctx.summary.set(key + "name", name);
    ctx.summary.set(key + "converged", outcome.converged);
    ctx.summary.set(key + "steps", static_cast<long long>(steps_done));
    ctx.summary.set(key + "solid_fraction", f.solid_fraction);
    ctx.summary.set(key + "pressure", f.pressure);
    for (const auto& [figure_name, value] : protocol->figures())
      ctx.summary.set(key + figure_name, value);
    const std::string energy_sits =
        outcome.converged ? std::string() : energy_hint<dim>(ctx.summary, key, system);
    ctx.reporter.message(stage, name + (outcome.converged ? " done" : " NOT converged") +
                                    " after " + std::to_string(steps_done) +
                                    " steps: " + protocol->status() + energy_sits);
    if (loop.checkpoint_interval > 0) write_checkpoint(steps_done);
    if (!outcome.converged) {
      all_converged = false;
      if (!loop.allow_unconverged) {
        // Record what was reached before failing (exit 3 with the figures).
        throw NumericalError(stage + ": " + name +
                             " did not meet its stop criterion within Max steps = " +
                             std::to_string(control.max_steps) + ": " + protocol->status() +
                             "; unbalanced force ratio " + figure(f.unbalanced_force_ratio, 3) +
                             " (tolerance " + figure(control.unbalanced_force_tolerance, 3) +
                             "), E_k ratio " + figure(f.kinetic_energy_ratio, 3) + " (tolerance " +
                             figure(control.kinetic_energy_tolerance, 3) + ")" + energy_sits +
                             "; raise Max steps or set Allow unconverged = true");
      }
    }
  }
  return all_converged;
}

template <int dim>
void record_final_figures(Summary& summary, const std::string& stage,
                          const dem::GranularSample<dim>& sample, double pressure_scale,
                          bool converged) {
  const dem::MdFigures<dim> f = sample.figures(pressure_scale);
  const auto set = [&](const std::string& name, const auto& value) {
    summary.set(stage + "." + name, value);
  };
  set("solid_fraction", f.solid_fraction);
  set("pressure", f.pressure);
  set("stress", std::vector<double>(f.stress.data(), f.stress.data() + dim * dim));
  set("coordination", f.coordination);
  set("inertial_number", f.inertial_number);
  set("p_over_kn", f.p_over_kn);
  set("kinetic_energy", f.kinetic_energy);
  set("kinetic_energy_ratio", f.kinetic_energy_ratio);
  set("unbalanced_force_ratio", f.unbalanced_force_ratio);
  set("steps", static_cast<long long>(f.steps));
  set("time", f.time);
  if (sample.boundary() == dem::MdBoundary::walls)
    for (const auto& wall : sample.system().walls())
      set("wall_normal_force." + wall.name, wall.normal_force());
  set("converged", converged);
}

template <int dim>
void export_final_state(RunContext<dim>& ctx, const std::string& stage,
                        const dem::GranularSample<dim>& sample, const GranularStart<dim>& start,
                        std::vector<PhaseContactNetwork<dim>> phases) {
  const auto& system = sample.system();
  const bool periodic = sample.boundary() == dem::MdBoundary::periodic;
  Packing<dim> final_packing;
  final_packing.box = system.box();
  if (!periodic) {
    for (int d = 0; d < dim; ++d) {
      final_packing.box.min[d] = system.walls()[2 * d].point[d];
      final_packing.box.max[d] = system.walls()[2 * d + 1].point[d];
    }
  }
  const auto& state = system.particles();
  for (std::size_t i = 0; i < state.size(); ++i) {
    Vec<dim> c = state.position[i];
    if (periodic) system.cell().wrap(c);
    final_packing.add(c, state.radius[i]);
  }
  auto network = system.contact_network();
  if (ctx.contacts.count("lem") && start.original_packing &&
      start.original_index.size() != start.original_packing->size()) {
    // The LEM's network numbers the particles of the whole packing, this stage's those of its
    // cropped sample: to compare them on one packing, these go back to the whole numbering
    // and the packing keeps every particle (those the sample moved at their final positions).
    Packing<dim> whole = *start.original_packing;
    whole.box = final_packing.box;
    for (std::size_t k = 0; k < start.original_index.size(); ++k)
      whole.center[std::size_t(start.original_index[k])] = final_packing.center[k];
    const auto renumber = [&](ContactNetwork<dim>& n) {
      for (auto& pair : n.pairs)
        for (int& i : pair) i = start.original_index[std::size_t(i)];
    };
    renumber(network);
    for (auto& phase : phases) renumber(phase.network);
    final_packing = whole;
    ctx.summary.set(stage + ".particles_renumbered_to_the_packing", true);
  }
  ctx.packing = final_packing;
  ctx.contacts[stage] = network;
  ctx.summary.set(stage + ".contacts", ctx.contacts[stage].size());
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const auto& phase = phases[k];
    const std::string key = stage + ".phases." + std::to_string(k) + ".";
    ctx.summary.set(key + "protocol", phase.protocol);
    ctx.summary.set(key + "protocol_index", static_cast<long long>(phase.protocol_index));
    ctx.summary.set(key + "phase", phase.phase);
    ctx.summary.set(key + "friction", phase.friction);
    ctx.summary.set(key + "converged", phase.converged);
    ctx.summary.set(key + "steps", phase.steps);
    ctx.summary.set(key + "solid_fraction", phase.solid_fraction);
    ctx.summary.set(key + "pressure", phase.pressure);
    ctx.summary.set(key + "contacts", phase.network.size());
  }
  ctx.contact_phases[stage] = std::move(phases);
}

#define FORCECHAIN_GRANULAR_STAGE(D)                                                              \
  template GranularStart<D> prepare_sample<D>(const RunContext<D>&, const SampleSpec&,            \
                                              const dem::MaterialTable&, const ParticleState<D>*, \
                                              const CellState<D>*);                               \
  template void report_platens<D>(RunContext<D>&, const SampleSpec&,                              \
                                  const dem::GranularSystem<D>&);                                 \
  template void add_interactions<D>(                                                              \
      RunContext<D>&, const std::string&, const InteractionSpec&, const dem::GranularSystem<D>&,  \
      const std::function<void(std::unique_ptr<dem::MdInteraction<D>>)>&,                         \
      const std::vector<std::vector<double>>*, const std::string&);                               \
  template bool run_protocols<D>(RunContext<D>&, dem::GranularSample<D>&, const ProtocolLoop<D>&, \
                                 const ResumePoint&, std::vector<PhaseContactNetwork<D>>&);       \
  template void record_final_figures<D>(Summary&, const std::string&,                             \
                                        const dem::GranularSample<D>&, double, bool);             \
  template void export_final_state<D>(RunContext<D>&, const std::string&,                         \
                                      const dem::GranularSample<D>&, const GranularStart<D>&,     \
                                      std::vector<PhaseContactNetwork<D>>);
FORCECHAIN_GRANULAR_STAGE(2)
FORCECHAIN_GRANULAR_STAGE(3)
#undef FORCECHAIN_GRANULAR_STAGE

}  // namespace forcechain::app
