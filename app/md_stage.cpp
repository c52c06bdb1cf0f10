#include "app/md_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/granular_stage.h"
#include "app/parameters.h"
#include "core/errors.h"
#include "dem/capillary.h"
#include "dem/md_bonds.h"
#include "dem/md_protocols.h"
#include "io/md_checkpoint.h"
#include "io/md_series.h"

namespace forcechain::app {

using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::List;
using dealii::Patterns::Selection;

struct MdStageParameters {
  std::string boundary;
  std::vector<std::string> protocols;
  std::string normal_law;
  dem::Material material;
  dem::WallMaterial wall;
  double normal_damping_rate = 0, time_step = 0, time_step_factor = 0;
  bool allow_large_time_step = false;
  std::vector<double> pressures;  // one per protocol [Pa]
  double reference_pressure = 0, compaction_inertial_number = 0;
  double vertical_strain = 0, crop_margin = 0;
  dem::QuasistaticControl control;
  dem::CriticalStateCriterion criterion;
  long output_interval = 0, checkpoint_interval = 0;
  std::string restart;
  bool allow_unconverged = false;
  bool bonds = false;
  dem::BondLaw bond_law;
  double bond_formation_tolerance = 0;
  double water_content = 0, surface_tension = 0, contact_angle = 0, capillary_reach = 0;
};

namespace {

const char* kSection = "MD";

std::string where(const std::string& entry) { return entry_name("md", entry); }

double positive_or_infinite(double value) {
  return value > 0 ? value : std::numeric_limits<double>::infinity();
}

}  // namespace

template <int dim>
void MdStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection(kSection);
  prm.declare_entry("Boundary", "periodic", Selection("periodic|walls"),
                    "periodic: a deformable periodic cell (the packing must be periodic); walls: "
                    "2·dim rigid walls (stress- or strain-controlled) on the faces of the "
                    "packing's box, moved out where particles stick out of it.");
  prm.declare_entry("Crop margin", "0", Double(0),
                    "Boundary = walls: the sample of the LEM with the same Crop margin (lattice "
                    "section): the packing box shrunk by this many d_max on each side. Particles "
                    "with no part inside are left out; those across its bottom and top faces "
                    "are platen particles, clamped to the bottom and top walls on those faces "
                    "(moved with them vertically, no rotation, free sideways: where the LEM "
                    "prescribes displacements on particles cut flat); the lateral walls enclose "
                    "the rest. 0: walls around the whole packing.");
  prm.declare_entry(
      "Protocols", "isotropic compaction",
      List(Selection("isotropic compaction|relaxation|triaxial|biaxial|simple shear|"
                     "vertical compression"),
           1),
      "Run in order (physics.md §3): isotropic compaction to Pressure with friction off, then "
      "restored; relaxation: isotropic stress control at Pressure with friction on until "
      "equilibrium (loads or unloads the sample to it; 0 allowed: a wet packing at zero "
      "confinement); "
      "triaxial (3D) / biaxial (2D): axial compression along the last axis at constant lateral "
      "Pressure to the critical state; simple shear (2D, periodic) at constant normal Pressure "
      "to the critical state; vertical compression: the last axis shortened to Vertical strain "
      "(as the LEM's loading) with the lateral walls at Pressure (0: free), then held until "
      "equilibrium.");
  prm.declare_entry("Normal law", "linear", Selection("linear|hertz-mindlin"),
                    "Linear spring-dashpot (k_n, e) or Hertz–Mindlin (E, ν, e).");
  prm.declare_entry("Normal stiffness", "1e5", Double(0),
                    "k_n of the linear law [N/m; per unit thickness in 2D: Pa].");
  prm.declare_entry("Tangential stiffness ratio", "0.2857142857", Double(0),
                    "k_t/k_n of the linear law (2/7).");
  prm.declare_entry("Young's modulus", "70e9", Double(0), "E of the particles (Hertz) [Pa].");
  prm.declare_entry("Poisson ratio", "0.25", Double(-1, 0.5), "ν of the particles (Hertz).");
  prm.declare_entry("Density", "2600", Double(0), "ρ of the particles [kg/m³].");
  prm.declare_entry("Friction", "0.4", Double(0), "μ between particles.");
  prm.declare_entry("Rolling friction", "0", Double(0), "μ_r between particles (0: none).");
  prm.declare_entry("Restitution", "0.5", Double(0, 1),
                    "e of particle contacts (sets the normal dashpot).");
  prm.declare_entry("Wall friction", "0", Double(0), "μ between particles and walls.");
  prm.declare_entry("Wall restitution", "0.5", Double(0, 1), "e of wall contacts.");
  prm.declare_entry("Normal damping rate", "0", Double(0),
                    "> 0: the linear dashpot is rate·m* [1/s] (LAMMPS gran/hooke) instead of "
                    "from e.");
  prm.declare_entry("Time step", "0", Double(0), "dt [s]; 0: Time step factor·√(m_min/k_n,max).");
  prm.declare_entry("Time step factor", "0.05", Double(0, 1),
                    "c of dt = c·√(m_min/k_n,max); above 0.1 is an error (physics.md §3).");
  prm.declare_entry("Allow large time step", "false", Bool(),
                    "Run with c > 0.1 (contacts resolved by fewer than ~22 steps) instead of "
                    "stopping with exit 2.");
  prm.declare_entry("Pressure", "1e4", List(Double(0), 1),
                    "Target pressure of compaction and relaxation, lateral stress of triaxial "
                    "and vertical compression, normal stress of shear [Pa]: one value for every "
                    "protocol, or one per protocol in the order of Protocols (e.g. 10, 0: "
                    "compaction at 10 Pa, then relaxation at 0).");
  prm.declare_entry("Vertical strain", "1e-4", Double(0, 0.5),
                    "Vertical compression: engineering strain of the last axis (positive "
                    "shortens).");
  prm.declare_entry("Reference pressure", "0", Double(0),
                    "Scale of the tolerances and inertial number when Pressure = 0 [Pa].");
  prm.declare_entry("Inertial number", "1e-3", Double(0),
                    "I = γ̇ d √(ρ/p) of the loading (sets the strain rates; quasistatic ≪ 1).");
  prm.declare_entry("Compaction inertial number", "1e-2", Double(0),
                    "I of the frictionless phase of compaction.");
  prm.declare_entry("Pressure tolerance", "0.01", Double(0),
                    "Equilibrium: |p_d − p| ≤ tol·p on every axis.");
  prm.declare_entry("Unbalanced force tolerance", "1e-3", Double(0),
                    "Equilibrium: mean |F_i| / mean |f_c| below this.");
  prm.declare_entry("Kinetic energy tolerance", "1e-6", Double(0),
                    "Equilibrium: E_k/(p V_solid) below this.");
  prm.declare_entry("Background damping", "0", Double(0),
                    "Viscous damping rate on the particle velocities [1/s] (0: contacts only).");
  prm.declare_entry("Control interval", "10", Integer(1),
                    "Steps between servo updates and criterion checks.");
  prm.declare_entry("Servo time steps", "200", Double(1),
                    "Time constant of the stress servos, in time steps.");
  prm.declare_entry("Max steps", "10000000", Integer(1),
                    "Per protocol: not meeting the stop criterion within it is a failure (exit 3) "
                    "unless Allow unconverged.");
  prm.declare_entry("Allow unconverged", "false", Bool(),
                    "Report a protocol that reached Max steps instead of stopping with exit 3.");
  prm.declare_entry("Max strain", "0.5", Double(0),
                    "Triaxial axial strain / shear strain at which loading stops in any case.");
  prm.declare_entry("Min strain", "0.1", Double(0),
                    "Strain before the critical-state test starts.");
  prm.declare_entry("Critical state window", "0.1", Double(0),
                    "Strain window over which φ and the stress ratio must be steady.");
  prm.declare_entry("Solid fraction tolerance", "0.003", Double(0),
                    "Critical state: |fitted change of φ over the window| below this.");
  prm.declare_entry("Stress ratio tolerance", "0.03", Double(0),
                    "Critical state: |fitted change of q/p or σ_xy/σ_yy over the window|.");
  prm.declare_entry("Output interval", "0", Integer(0),
                    "Steps between md/particles_*.vtp + contacts_*.vtp (md.pvd); 0: none.");
  prm.declare_entry("Checkpoint interval", "0", Integer(0),
                    "Steps between checkpoints DIR/md_checkpoint.h5 (also written at the end of "
                    "each protocol when > 0); 0: none.");
  prm.declare_entry("Restart", "", Anything(),
                    "A checkpoint (md_checkpoint.h5) to continue from: its state replaces the "
                    "packing, and its protocol resumes where it stopped.");
  prm.declare_entry("Cohesive bonds", "false", Bool(),
                    "Bond every pair closer than Bond formation tolerance·R* at the start.");
  prm.declare_entry("Bond normal stiffness", "0", Double(0),
                    "k_n of the bonds [N/m]; 0: the contacts' Normal stiffness.");
  prm.declare_entry("Bond tangential stiffness", "0", Double(0),
                    "k_t of the bonds [N/m]; 0: Tangential stiffness ratio·k_n.");
  prm.declare_entry(
      "Bond bending stiffness", "0", Double(0),
      "k_b of the bonds [N·m/rad]; 0: k_n R*² (a bond as wide as R*; then every bond's "
      "stiffnesses scale with its R*/⟨R*⟩ as in md_bonds.h, the values given being "
      "those at ⟨R*⟩).");
  prm.declare_entry("Bond tensile strength", "0", Double(0), "[N]; 0: unbreakable.");
  prm.declare_entry("Bond shear strength", "0", Double(0), "[N]; 0: unbreakable.");
  prm.declare_entry("Bond formation tolerance", "1e-3", Double(0),
                    "Pairs with gap ≤ tolerance·R* are bonded.");
  prm.declare_entry("Water content", "0", Double(0, 1),
                    "Gravimetric water content w (> 0: capillary bridges, physics.md §5).");
  prm.declare_entry("Surface tension", "0.0728", Double(0), "γ_s [N/m] (water: 0.0728).");
  prm.declare_entry("Contact angle", "0", Double(0, 1.5707963), "θ [rad], 0: perfect wetting.");
  prm.declare_entry("Capillary max reach", "0.25", Double(0),
                    "Largest gap a bridge may span, in mean diameters (keeps the candidate list "
                    "short: a bridge of V_b spans at most δ_max = (1 + θ/2) V_b^(1/3)).");
  prm.leave_subsection();
}

template <int dim>
MdStage<dim>::MdStage(dealii::ParameterHandler& prm, const std::string& scene_dir)
    : p_(std::make_unique<MdStageParameters>()) {
  auto& p = *p_;
  prm.enter_subsection(kSection);
  p.boundary = prm.get("Boundary");
  p.protocols = split_list(prm.get("Protocols"));
  for (const auto& name : p.protocols) {
    require_entry(!(name == "triaxial" && dim == 2), where("Protocols"), name,
                  "biaxial in 2D (triaxial is the 3D test)");
    require_entry(!(name == "biaxial" && dim == 3), where("Protocols"), name,
                  "triaxial in 3D (biaxial is the 2D test)");
    require_entry(!(name == "simple shear" && (dim == 3 || p.boundary != "periodic")),
                  where("Protocols"), name, "simple shear in 2D with Boundary = periodic");
  }
  p.normal_law = prm.get("Normal law");
  p.material.name = "particles";
  p.material.normal_stiffness = prm.get_double("Normal stiffness");
  p.material.tangential_stiffness_ratio = prm.get_double("Tangential stiffness ratio");
  p.material.youngs_modulus = prm.get_double("Young's modulus");
  p.material.poisson_ratio = prm.get_double("Poisson ratio");
  p.material.density = prm.get_double("Density");
  p.material.friction = prm.get_double("Friction");
  p.material.rolling_friction = prm.get_double("Rolling friction");
  p.material.restitution = prm.get_double("Restitution");
  p.wall.name = "walls";
  p.wall.friction = prm.get_double("Wall friction");
  p.wall.restitution = prm.get_double("Wall restitution");
  p.normal_damping_rate = prm.get_double("Normal damping rate");
  p.time_step = prm.get_double("Time step");
  p.time_step_factor = prm.get_double("Time step factor");
  p.allow_large_time_step = prm.get_bool("Allow large time step");
  for (const auto& value : split_list(prm.get("Pressure"))) p.pressures.push_back(std::stod(value));
  require_entry(p.pressures.size() == 1 || p.pressures.size() == p.protocols.size(),
                where("Pressure"), prm.get("Pressure"),
                "one pressure, or one per protocol (" + std::to_string(p.protocols.size()) + ")");
  p.pressures.resize(p.protocols.size(), p.pressures.front());
  p.reference_pressure = prm.get_double("Reference pressure");
  p.vertical_strain = prm.get_double("Vertical strain");
  p.crop_margin = prm.get_double("Crop margin");
  require_entry(p.crop_margin == 0 || p.boundary == "walls", where("Crop margin"),
                figure(p.crop_margin), "0 with Boundary = periodic");
  p.compaction_inertial_number = prm.get_double("Compaction inertial number");
  auto& c = p.control;
  c.inertial_number = prm.get_double("Inertial number");
  c.pressure_tolerance = prm.get_double("Pressure tolerance");
  c.unbalanced_force_tolerance = prm.get_double("Unbalanced force tolerance");
  c.kinetic_energy_tolerance = prm.get_double("Kinetic energy tolerance");
  c.background_damping = prm.get_double("Background damping");
  c.control_interval = prm.get_integer("Control interval");
  c.servo_time_steps = prm.get_double("Servo time steps");
  c.max_steps = prm.get_integer("Max steps");
  p.allow_unconverged = prm.get_bool("Allow unconverged");
  auto& k = p.criterion;
  k.max_strain = prm.get_double("Max strain");
  k.min_strain = prm.get_double("Min strain");
  k.window = prm.get_double("Critical state window");
  k.solid_fraction_tolerance = prm.get_double("Solid fraction tolerance");
  k.stress_ratio_tolerance = prm.get_double("Stress ratio tolerance");
  k.sample_interval = k.window / 25;
  p.output_interval = prm.get_integer("Output interval");
  p.checkpoint_interval = prm.get_integer("Checkpoint interval");
  p.restart = resolve_input_path(prm.get("Restart"), scene_dir);
  prm.set("Restart", p.restart);
  if (!p.restart.empty())
    require_entry(std::filesystem::is_regular_file(p.restart), where("Restart"), p.restart,
                  "an existing checkpoint file");
  p.bonds = prm.get_bool("Cohesive bonds");
  const double kn = p.material.normal_stiffness;
  const double bond_kn = prm.get_double("Bond normal stiffness");
  p.bond_law.stiffness.normal = bond_kn > 0 ? bond_kn : kn;
  const double bond_kt = prm.get_double("Bond tangential stiffness");
  p.bond_law.stiffness.tangential =
      bond_kt > 0 ? bond_kt : p.material.tangential_stiffness_ratio * p.bond_law.stiffness.normal;
  p.bond_law.stiffness.bending = prm.get_double("Bond bending stiffness");  // 0: from R*
  p.bond_law.strength.tensile = positive_or_infinite(prm.get_double("Bond tensile strength"));
  p.bond_law.strength.shear = positive_or_infinite(prm.get_double("Bond shear strength"));
  p.bond_formation_tolerance = prm.get_double("Bond formation tolerance");
  p.water_content = prm.get_double("Water content");
  p.surface_tension = prm.get_double("Surface tension");
  p.contact_angle = prm.get_double("Contact angle");
  p.capillary_reach = prm.get_double("Capillary max reach");
  require_entry(!(p.bonds && p.water_content > 0), where("Cohesive bonds"), "true",
                "either cohesive bonds or capillary bridges (Water content > 0), not both");
  prm.leave_subsection();
  // The laws check their coefficients here, before any stage runs (style.md).
  p.material.validate();
  p.wall.validate();
  dem::QuasistaticControl check = c;
  for (double pressure : p.pressures)
    (void)dem::make_isotropic_protocol<dim>("md", pressure, std::max(p.reference_pressure, 1.0),
                                            true, p.compaction_inertial_number, check);
  if (p.water_content > 0) dem::CapillaryLaw(p.surface_tension, p.contact_angle);
}

template <int dim>
MdStage<dim>::~MdStage() = default;
template <int dim>
MdStage<dim>::MdStage(MdStage&&) noexcept = default;

template <int dim>
bool MdStage<dim>::restarts() const {
  return !p_->restart.empty();
}

namespace {

template <int dim>
std::unique_ptr<dem::MdProtocol<dim>> make_protocol(const MdStageParameters& p, std::size_t k) {
  const std::string& name = p.protocols[k];
  const double pressure = p.pressures[k];
  if (name == "isotropic compaction")
    return dem::make_isotropic_protocol<dim>(name, pressure, p.reference_pressure, true,
                                             p.compaction_inertial_number, p.control);
  if (name == "relaxation")
    return dem::make_isotropic_protocol<dim>(name, pressure, p.reference_pressure, false,
                                             p.compaction_inertial_number, p.control);
  if (name == "vertical compression")
    return dem::make_vertical_compression_protocol<dim>(p.vertical_strain, pressure,
                                                        p.reference_pressure, p.control);
  if (name == "triaxial" || name == "biaxial")
    return dem::make_triaxial_protocol<dim>(pressure, p.control, p.criterion);
  if constexpr (dim == 2) {
    if (name == "simple shear")
      return dem::make_simple_shear_protocol(pressure, p.control, p.criterion);
  }
  throw InputError("md: protocol \"" + name + "\" is not available in " + std::to_string(dim) +
                   "D");
}

}  // namespace

template <int dim>
void MdStage<dim>::run(RunContext<dim>& ctx) const {
  const auto& p = *p_;
  const SampleSpec spec{"md", p.boundary, p.crop_margin};

  // Materials, particles, walls.
  dem::MaterialTable materials;
  materials.add(p.material);
  materials.add_wall(p.wall);
  dem::MdParameters<dim> parameters;
  parameters.normal_law =
      p.normal_law == "linear" ? dem::NormalLawKind::linear : dem::NormalLawKind::hertz_mindlin;
  parameters.time_step = p.time_step;
  parameters.time_step_factor = p.time_step_factor;
  parameters.allow_large_time_step = p.allow_large_time_step;
  parameters.normal_damping_rate = p.normal_damping_rate;

  std::optional<io::MdCheckpoint<dim>> checkpoint;
  if (!p.restart.empty()) {
    ScopedTimer timer(ctx.timings, "md.restart");
    checkpoint = io::read_md_checkpoint<dim>(p.restart);
    ctx.summary.set("md.restart", p.restart);
  }
  const GranularStart<dim> start =
      checkpoint ? prepare_sample<dim>(ctx, spec, materials, &checkpoint->snapshot.particles,
                                       &checkpoint->snapshot)
                 : prepare_sample<dim>(ctx, spec, materials);

  dem::MdSystem<dim> system(start.particles, start.box, start.walls, materials, parameters);
  report_platens<dim>(ctx, spec, system);
  InteractionSpec interactions;
  interactions.bonds = p.bonds;
  interactions.bond_law = p.bond_law;
  interactions.bond_formation_tolerance = p.bond_formation_tolerance;
  interactions.water_content = p.water_content;
  interactions.surface_tension = p.surface_tension;
  interactions.contact_angle = p.contact_angle;
  interactions.capillary_reach = p.capillary_reach;
  add_interactions<dim>(
      ctx, "md", interactions, system,
      [&](std::unique_ptr<dem::MdInteraction<dim>> x) { system.add_interaction(std::move(x)); },
      checkpoint ? &checkpoint->snapshot.interaction_states : nullptr, p.restart);

  ResumePoint resume;
  // The contact network at the end of each protocol phase (the frictionless and the frictional
  // state of a compaction, ...): a study reads the states on the way, not only the last.
  std::vector<PhaseContactNetwork<dim>> phases;
  if (checkpoint) {
    system.restore(checkpoint->snapshot);
    resume = resume_point(checkpoint->protocol, p.protocols, "md", p.restart);
    phases = checkpoint->phases;
  }
  ctx.summary.set("md.particles", system.particles().size());
  ctx.summary.set("md.time_step", system.time_step());
  ctx.summary.set("md.time_step_factor", system.time_step() / system.time_step_scale());
  ctx.summary.set("md.boundary", p.boundary);
  ctx.reporter.message("md", std::to_string(system.particles().size()) +
                                 " particles, dt = " + figure(system.time_step()) + " s (c = " +
                                 figure(system.time_step() / system.time_step_scale(), 3) + "), " +
                                 p.boundary + ", " + p.normal_law + " law");

  dem::MdSample<dim> sample(system,
                            spec.periodic() ? dem::MdBoundary::periodic : dem::MdBoundary::walls);
  std::optional<io::MdSeriesWriter<dim>> series;
  if (p.output_interval > 0 && ctx.is_root()) series.emplace(ctx.output_dir);
  const std::string checkpoint_path = ctx.output_path("md_checkpoint.h5");

  ProtocolLoop<dim> loop;
  loop.stage = "md";
  loop.protocols = p.protocols;
  loop.make_protocol = [&](std::size_t k) { return make_protocol<dim>(p, k); };
  loop.control = p.control;
  loop.output_interval = p.output_interval;
  loop.checkpoint_interval = p.checkpoint_interval;
  loop.allow_unconverged = p.allow_unconverged;
  loop.friction = p.material.friction;
  loop.write_checkpoint = [&](const io::MdProtocolState& state,
                              const std::vector<PhaseContactNetwork<dim>>& ended) {
    io::write_md_checkpoint<dim>(checkpoint_path, system.snapshot(), state, ended);
  };
  if (series) loop.write_output = [&] { series->write(system); };
  const bool converged = run_protocols<dim>(ctx, sample, loop, resume, phases);

  const double scale = std::max(p.pressures.back(), p.reference_pressure);
  record_final_figures<dim>(ctx.summary, "md", sample, scale > 0 ? scale : 1, converged);
  ctx.summary.set("md.neighbour_builds", system.neighbour_list().builds());
  for (const auto& x : system.interactions())
    for (const auto& [name, value] : x->figures()) ctx.summary.set("md." + name, value);
  if (series) series->write(system);
  export_final_state<dim>(ctx, "md", sample, start, std::move(phases));
}

template class MdStage<2>;
template class MdStage<3>;

}  // namespace forcechain::app
