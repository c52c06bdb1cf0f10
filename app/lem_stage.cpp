#include "app/lem_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <optional>
#include <utility>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/parameters.h"
#include "io/results_file.h"
#include "lattice/contact_forces.h"
#include "lattice/lem_solver.h"
#include "lattice/postprocess.h"

namespace forcechain::app {

using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

template <int dim>
void LemStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("LEM");
  prm.declare_entry("Input", "", Anything(),
                    "results.h5 of an earlier run: solve its lattice (and use its packing for the "
                    "contact forces) instead of this run's. Empty: the lattice stage of this run.");
  prm.declare_entry("Element", "euler-bernoulli beam",
                    Selection("euler-bernoulli beam|timoshenko beam|facet spring"),
                    "Bond element (physics.md §2).");
  prm.declare_entry("Particle Young's modulus", "1e10", Double(0), "E^p of particle bonds [Pa].");
  prm.declare_entry("Matrix Young's modulus", "1e8", Double(0), "E^m of matrix bonds [Pa].");
  prm.declare_entry("Interface Young's modulus", "0", Double(0),
                    "[Pa]; 0: that of the matrix. Interface bonds = phase: of every interface "
                    "and contact bond; series: of the piece of a bond in the overlap of two "
                    "touching particles' outlines.");
  prm.declare_entry(
      "Interface bonds", "series", Selection("phase|series"),
      "How a bond that crosses a particle outline (particle-matrix, or between two particles) "
      "gets its stiffness. series: its segments in series, each with its own phase's modulus, "
      "cut where the bond crosses the outlines (exact for a bar of two materials; the lattice "
      "converges to the continuum of the same particles and bridges, scenes/verify/README.md); "
      "the Interface Young's modulus is then that of two touching outlines' overlap. phase: the "
      "Interface Young's modulus over the whole bond, an interface phase of its own (the "
      "reference study's lattice; half of the bond lies in the particle, a soft skin around "
      "every particle).");
  prm.declare_entry("Interface stiffness", "0", Double(0),
                    "Interface bonds = series: the particle-matrix adherence as a compliance of "
                    "each outline a bond crosses, a layer of normal stiffness k_i per unit area "
                    "[Pa/m] (shear k_i·Shear ratio for facet springs, k_i/(2(1+ν)) for beams). "
                    "0: perfect adherence (no compliance).");
  prm.declare_entry("Poisson ratio", "0.25", Double(-1, 0.5),
                    "Of the bond material: sets the Timoshenko shear modulus G = E/(2(1+ν)).");
  prm.declare_entry("Beam height ratio", "0", Double(0),
                    "Beams: section height h = ratio·L (2D: h × t; 3D: a square h × h); 0 takes "
                    "the Voronoi facet's (2D: its width; 3D: the facet polygon's area and "
                    "principal second moments, torsion from their sum).");
  prm.declare_entry("Shear ratio", "1", Double(0), "Facet springs: shear stiffness α·E·A/L.");
  prm.declare_entry("Particle strength", "0", Double(0), "Normal-force threshold [N]; 0: none.");
  prm.declare_entry("Matrix strength", "0", Double(0), "Normal-force threshold [N]; 0: none.");
  prm.declare_entry("Interface strength", "0", Double(0), "Normal-force threshold [N]; 0: none.");
  prm.declare_entry("Loading", "vertical compression",
                    Selection("vertical compression|bonded platens|custom"),
                    "vertical compression: bottom held vertically, the corner node also "
                    "horizontally and in rotation, top displaced down by Vertical strain × height, "
                    "lateral faces free. bonded platens: bottom and top also held horizontally "
                    "(no slip; rotations free). custom: Boundary conditions.");
  prm.declare_entry("Vertical strain", "1e-4", Double(-0.1, 0.1),
                    "Vertical compression: imposed strain (positive shortens the sample).");
  prm.declare_entry("Boundary conditions", "", Anything(),
                    "Loading = custom: 'set:component:kind:value; ...', set in bottom, top, left, "
                    "right, corner; component x, y, rot; kind displacement [m, rad] or force "
                    "(total over the set) [N, N·m].");
  prm.enter_subsection("Solver");
  prm.declare_entry("Type", "cg", Selection("cg|direct"),
                    "Belos CG, or Amesos2 (KLU2) direct (serial).");
  prm.declare_entry(
      "Preconditioner", "muelu", Selection("muelu|jacobi|none"),
      "MueLu smoothed aggregation with the rigid-body near-nullspace, Jacobi, or none.");
  prm.declare_entry("Tolerance", "1e-8", Double(0, 1), "Relative residual ‖b − Ax‖/‖b‖ to reach.");
  prm.declare_entry("Maximum iterations", "2000", Integer(1),
                    "Iteration cap of the Krylov solver.");
  prm.declare_entry(
      "Parameter file", "", Anything(),
      "Optional Teuchos XML file with sublists MueLu and Belos that override the defaults.");
  prm.declare_entry("Allow unconverged", "false", Bool(),
                    "Report an unconverged solve instead of stopping with exit 3.");
  prm.declare_entry("Initial guess", "affine", Selection("affine|zero"),
                    "CG's start: affine = the affine displacement field fitted to the prescribed "
                    "displacements (or those alone, whichever is nearer the solution in energy), "
                    "which leaves the heterogeneity's share of the residual (1-3 % of |b| on the "
                    "cemented samples); zero = from u = 0.");
  prm.declare_entry("Fine level", "node blocks", Selection("node blocks|muelu"),
                    "Who does the finest multigrid level with MueLu (its Chebyshev sweeps and "
                    "residual) and CG's products: node blocks = forcechain, on the symmetric "
                    "node blocks of the stiffness, 3×3 in 2D and 6×6 in 3D (the same "
                    "preconditioner to round-off, a third faster in 2D); muelu = MueLu's own, on "
                    "Tpetra's scalar matrix. Node blocks need MueLu's default Chebyshev smoother "
                    "on level 0; with another smoother in the Parameter file MueLu's is used, and "
                    "the solver line of the log says why.");
  prm.declare_entry(
      "Particle coarse space", "auto", Selection("auto|on|off"),
      "Deflate the multigrid preconditioner by each particle's rigid-body motions, an exact "
      "coarse space (one rank; the balancing form, two more products per iteration): a "
      "particle held by one or two thin bridges turns at almost no energy, and those "
      "near-mechanisms are where CG stalls. auto: on in 3D (61 to 43 iterations on the "
      "reference 3D sample), off in 2D, whose hierarchy keeps the particles apart to its "
      "coarse level (19 against 20 iterations at 2000 disks).");
  prm.declare_entry(
      "Stress balance tolerance", "1e-4", Double(0, 1),
      "After the solve, |mean node vertical stress (σ_yy in 2D, σ_zz in 3D) − top "
      "reaction/area|/|reaction/area| must be below "
      "this, else the solve is repeated with a tolerance tightened by the ratio (twice at "
      "most, down to 1e-13), then exit 3. At high stiffness contrast the residual of the "
      "stiff particles hides unbalanced forces in the matrix: at 10^6 a 1e-8 residual left "
      "1.7e-3 from zero, 3e-5 from the affine start (1e-7 to 1e-6 at contrast 100). The "
      "repeated solve starts from the first solution. 0: no check. Not with custom loading or a "
      "disk "
      "(it "
      "needs the top reaction).");
  prm.leave_subsection();
  prm.leave_subsection();
}

template <int dim>
std::vector<lattice::BoundaryCondition> parse_boundary_conditions(const std::string& text,
                                                                  const std::string& where) {
  std::vector<lattice::BoundaryCondition> conditions;
  for (const auto& item : split_list(text, ';')) {
    const auto f = split_list(item, ':');
    require_entry(f.size() == 4, where, item, "set:component:kind:value");
    lattice::BoundaryCondition bc;
    bc.set = f[0];
    const std::vector<std::string> components =
        dim == 2 ? std::vector<std::string>{"x", "y", "rot"}
                 : std::vector<std::string>{"x", "y", "z", "rx", "ry", "rz"};
    bc.component = -1;
    for (std::size_t c = 0; c < components.size(); ++c)
      if (f[1] == components[c]) bc.component = int(c);
    require_entry(bc.component >= 0, where, item,
                  dim == 2 ? "component x, y or rot" : "component x, y, z, rx, ry or rz");
    require_entry(f[2] == "displacement" || f[2] == "force", where, item,
                  "kind displacement or force");
    bc.kind = f[2] == "force" ? lattice::LoadKind::force : lattice::LoadKind::displacement;
    try {
      bc.value = std::stod(f[3]);
    } catch (const std::logic_error&) {
      require_entry(false, where, item, "a number as the value");
    }
    conditions.push_back(bc);
  }
  return conditions;
}

template <int dim>
LemStage<dim>::LemStage(dealii::ParameterHandler& prm, const std::string& scene_dir) {
  prm.enter_subsection("LEM");
  input_ = resolve_input_path(prm.get("Input"), scene_dir);
  prm.set("Input", input_);
  const std::string element = prm.get("Element");
  model_.element = element == "facet spring"      ? lattice::BondElement::facet_spring
                   : element == "timoshenko beam" ? lattice::BondElement::timoshenko_beam
                                                  : lattice::BondElement::euler_bernoulli_beam;
  const double nu = prm.get_double("Poisson ratio");
  model_.particle = {prm.get_double("Particle Young's modulus"), nu,
                     prm.get_double("Particle strength")};
  model_.matrix = {prm.get_double("Matrix Young's modulus"), nu, prm.get_double("Matrix strength")};
  const double interface_e = prm.get_double("Interface Young's modulus");
  model_.interface = {interface_e > 0 ? interface_e : model_.matrix.youngs_modulus, nu,
                      prm.get_double("Interface strength")};
  model_.interface_bonds = prm.get("Interface bonds") == "series" ? lattice::InterfaceBonds::series
                                                                  : lattice::InterfaceBonds::phase;
  model_.interface_stiffness = prm.get_double("Interface stiffness");
  model_.beam_height_ratio = prm.get_double("Beam height ratio");
  model_.shear_ratio = prm.get_double("Shear ratio");
  loading_ = prm.get("Loading");
  vertical_strain_ = prm.get_double("Vertical strain");
  const std::string conditions = prm.get("Boundary conditions");
  custom_conditions_ =
      parse_boundary_conditions<dim>(conditions, entry_name("lem", "Boundary conditions"));
  prm.enter_subsection("Solver");
  solver_.solver = prm.get("Type");
  solver_.preconditioner = prm.get("Preconditioner");
  solver_.tolerance = prm.get_double("Tolerance");
  solver_.max_iterations = prm.get_integer("Maximum iterations");
  solver_.xml_file = resolve_input_path(prm.get("Parameter file"), scene_dir);
  prm.set("Parameter file", solver_.xml_file);
  solver_.allow_unconverged = prm.get_bool("Allow unconverged");
  solver_.initial_guess = prm.get("Initial guess");
  solver_.muelu_fine_level = prm.get("Fine level") == "muelu";
  solver_.particle_coarse_space = prm.get("Particle coarse space");
  stress_balance_tolerance_ = prm.get_double("Stress balance tolerance");
  prm.leave_subsection();
  prm.leave_subsection();

  if (!input_.empty())
    require_entry(std::filesystem::is_regular_file(input_), entry_name("lem", "Input"), input_,
                  "an existing results.h5 of an earlier run");
  require_entry(model_.particle.youngs_modulus > 0, entry_name("lem", "Particle Young's modulus"),
                std::to_string(model_.particle.youngs_modulus), "a positive modulus");
  require_entry(model_.matrix.youngs_modulus > 0, entry_name("lem", "Matrix Young's modulus"),
                std::to_string(model_.matrix.youngs_modulus), "a positive modulus");
  if (loading_ == "custom")
    require_entry(!custom_conditions_.empty(), entry_name("lem", "Boundary conditions"), "(empty)",
                  "at least one condition when Loading = custom");
  if (!solver_.xml_file.empty())
    require_entry(std::ifstream(solver_.xml_file).good(),
                  entry_name("lem/solver", "Parameter file"), solver_.xml_file,
                  "a readable Teuchos XML file");
}

template <int dim>
std::vector<lattice::BoundaryCondition> LemStage<dim>::boundary_conditions(
    const LatticeGeometry<dim>& lattice) const {
  if (loading_ == "custom") return custom_conditions_;
  // Vertical compression (physics.md §2): bottom held vertically, one node also horizontally
  // and in rotation (no rigid-body motion), top displaced vertically, lateral faces free.
  const int vertical = dim - 1;
  const double height = lattice.box.extent()[vertical];
  std::vector<lattice::BoundaryCondition> bcs;
  bcs.push_back({"bottom", vertical, lattice::LoadKind::displacement, 0.0});
  if (loading_ != "bonded platens")
    for (int c = 0; c < lattice::dofs_per_node<dim>; ++c)
      if (c != vertical) bcs.push_back({"corner", c, lattice::LoadKind::displacement, 0.0});
  bcs.push_back({"top", vertical, lattice::LoadKind::displacement, -vertical_strain_ * height});
  if (loading_ == "bonded platens")  // no slip on either platen: every translation held
    for (int c = 0; c < dim; ++c)
      if (c != vertical) {
        bcs.push_back({"bottom", c, lattice::LoadKind::displacement, 0.0});
        bcs.push_back({"top", c, lattice::LoadKind::displacement, 0.0});
      }
  return bcs;
}

namespace {

// |mean node σ_vv − top reaction/area| / |reaction/area| (v vertical), if there is a top
// reaction: Σ_a V^a σ^a = Σ_a x_a ⊗ F_a holds for an equilibrated lattice, so this measures the
// forces the solve left unbalanced.
template <int dim>
std::optional<std::pair<double, double>> stress_balance(const LatticeGeometry<dim>& lattice,
                                                        const LatticeSolution<dim>& s) {
  const int vertical = dim - 1;
  const auto top = s.reaction_force.find("top");
  // The identity needs a flat top face: a disk's load arc is not one (its nodes' heights differ
  // by R(1 − cos θ), 0.5 % at 6°).
  if (top == s.reaction_force.end() || lattice.disk_radius > 0) return std::nullopt;
  // Σ_a V^a σ^a_vv = H·F_top for a sample of height H whose other faces carry no vertical
  // load, with or without a hole: the mean over the domain's volume is H·F_top/(V t).
  const double area = lattice.volume() / lattice.box.extent()[vertical] * lattice.thickness;
  const double boundary_stress = top->second[vertical] / area;
  const double mean = s.mean_stress(vertical, vertical);
  return std::pair{boundary_stress,
                   std::abs(mean - boundary_stress) / std::max(std::abs(boundary_stress), 1e-300)};
}

}  // namespace

template <int dim>
void LemStage<dim>::record(RunContext<dim>& ctx) const {
  const auto& s = *ctx.lem;
  auto& summary = ctx.summary;
  summary.set("lem.iterations", s.iterations);
  summary.set("lem.relative_residual", s.relative_residual);
  summary.set("lem.converged", s.converged);
  summary.set("lem.solver", s.solver_description);
  summary.set("lem.interface_bonds",
              model_.interface_bonds == lattice::InterfaceBonds::series ? "series" : "phase");
  for (const auto& [set, force] : s.reaction_force)
    summary.set("lem.reaction_force." + set, std::vector<double>(force.data(), force.data() + dim));
  const char* axes = "xyz";
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j)
      summary.set(std::string("lem.mean_stress.") + axes[i] + axes[j], s.mean_stress(i, j));
  summary.set("lem.elastic_energy", s.elastic_energy);
  // Boundary stress from the top reaction (Cauchy, tension positive): Σ_a V^a σ^a = Σ_a x_a ⊗ F_a
  // for an equilibrated lattice, so it must equal the box average of the node stresses.
  const auto& lattice = *ctx.lattice;
  if (const auto balance = stress_balance(lattice, s)) {
    // The vertical component: σ_yy in 2D, σ_zz in 3D.
    summary.set(dim == 2 ? "lem.boundary_stress_yy" : "lem.boundary_stress_zz", balance->first);
    summary.set("lem.mean_vs_boundary_stress_error", balance->second);
  }
  const auto overstressed = lattice::overstressed_bonds(lattice, model_, s);
  summary.set("lem.overstressed_bonds", overstressed.size());
  const auto& contacts = ctx.contacts.at("lem");
  summary.set("lem.contacts", contacts.size());
}

template <int dim>
void LemStage<dim>::run(RunContext<dim>& ctx) const {
  if (!input_.empty()) {
    ScopedTimer timer(ctx.timings, "lem.input");
    ctx.lattice = io::read_lattice_h5<dim>(input_);
    if (!ctx.packing && io::H5File::open_read(input_).exists("/packing"))
      ctx.packing = io::read_packing_h5<dim>(input_);
    ctx.summary.set("lem.input", input_);
  }
  require_input(ctx.lattice.has_value(),
                "stage lem needs a lattice: add lattice before lem in Stages, or set Input");
  const auto& model = model_;
  const auto conditions = boundary_conditions(*ctx.lattice);
  auto solver = solver_;
  ctx.lem = lattice::solve_lem(*ctx.lattice, model, conditions, solver, ctx.comm, ctx.timings,
                               ctx.reporter);
  ctx.lem_model = model;
  // The stress balance check (parameter "Stress balance tolerance"): tighten and solve again.
  int resolves = 0;
  for (auto balance = stress_balance(*ctx.lattice, *ctx.lem);
       stress_balance_tolerance_ > 0 && loading_ != "custom" && balance && ctx.lem->converged &&
       balance->second > stress_balance_tolerance_;
       balance = stress_balance(*ctx.lattice, *ctx.lem)) {
    constexpr double floor = 1e-13;  // CG's true residual stalls near 1e-15 (measured)
    if (resolves == 2 || solver.tolerance <= floor) {
      if (solver_.allow_unconverged) break;
      throw NumericalError("lem: the node stresses and the top reaction disagree by " +
                           figure(balance->second, 3) + " (Stress balance tolerance " +
                           figure(stress_balance_tolerance_, 3) + ") after solving to " +
                           figure(solver.tolerance, 3) +
                           ": the residual leaves that much force unbalanced");
    }
    const double tighter =
        std::max(floor, solver.tolerance * 0.1 * stress_balance_tolerance_ / balance->second);
    ctx.reporter.message("lem", "stress balance error " + figure(balance->second, 3) + " above " +
                                    figure(stress_balance_tolerance_, 3) + ": solving again to " +
                                    figure(tighter, 3));
    solver.tolerance = tighter;
    // From the looser solution: only the tighter part of the convergence is left to do.
    const LatticeSolution<dim> looser = std::move(*ctx.lem);
    ctx.lem = lattice::solve_lem(*ctx.lattice, model, conditions, solver, ctx.comm, ctx.timings,
                                 ctx.reporter, &looser);
    ctx.lem->iterations += looser.iterations;  // lem.iterations: every CG iteration run
    ++resolves;
  }
  ctx.summary.set("lem.stress_balance_resolves", resolves);
  ctx.summary.set("lem.final_tolerance", solver.tolerance);
  if (ctx.packing) {
    ScopedTimer timer(ctx.timings, "lem.contact_forces");
    ctx.contacts["lem"] = lattice::lattice_contact_forces(*ctx.packing, *ctx.lattice, *ctx.lem);
  } else {
    ctx.contacts["lem"] = ContactNetwork<dim>{};
  }
  record(ctx);
}

template class LemStage<2>;
template class LemStage<3>;
template std::vector<lattice::BoundaryCondition> parse_boundary_conditions<2>(const std::string&,
                                                                              const std::string&);
template std::vector<lattice::BoundaryCondition> parse_boundary_conditions<3>(const std::string&,
                                                                              const std::string&);

}  // namespace forcechain::app
