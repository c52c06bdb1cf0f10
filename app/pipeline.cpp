#include "app/pipeline.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <sstream>

#include "app/analysis_stage.h"
#include "app/calibration_stage.h"
#include "app/compare_stage.h"
#include "app/fem_stage.h"
#include "app/lattice_stage.h"
#include "app/lem_stage.h"
#include "app/md_stage.h"
#include "app/output_stage.h"
#include "app/packing_stage.h"
#include "app/parameters.h"
#include "core/atomic_file.h"
#include "core/errors.h"

namespace forcechain::app {

const std::vector<std::string>& known_stages() {
  static const std::vector<std::string> stages{"packing", "lattice",  "calibration", "lem",   "md",
                                               "fem",     "analysis", "compare",     "output"};
  return stages;
}

namespace {

// Stage → the stages whose output it reads (one of them must run before it).
const std::map<std::string, std::vector<std::string>>& stage_inputs() {
  static const std::map<std::string, std::vector<std::string>> inputs{
      {"packing", {}},      {"lattice", {"packing"}}, {"calibration", {"lattice"}},
      {"lem", {"lattice"}}, {"md", {"packing"}},      {"fem", {}},
      {"analysis", {}},     {"compare", {}},          {"output", {}}};
  return inputs;
}

void declare_global(dealii::ParameterHandler& prm) {
  prm.declare_entry("Dimension", "2", dealii::Patterns::Integer(2, 3), "2 (disks) or 3 (spheres).");
  prm.declare_entry("Seed", "1", dealii::Patterns::Integer(0),
                    "Seed of every random stream of the run.");
  std::string names;
  for (const auto& s : known_stages()) names += (names.empty() ? "" : "|") + s;
  prm.declare_entry("Stages", "packing, lattice, lem, analysis, output",
                    dealii::Patterns::List(dealii::Patterns::Selection(names), 1),
                    "The stages to run, in order; a stage not named is not built, not run and "
                    "writes nothing.");
  prm.enter_subsection("Report");
  prm.declare_entry("Cut plane", "y = mid", dealii::Patterns::Anything(),
                    "3D: the plane on which `forcechain report` draws the node-stress and phase "
                    "maps, 'axis = position' with axis x, y or z and position in metres or mid "
                    "(the middle of the lattice's box); the Voronoi cells it cuts are drawn. The "
                    "default, a vertical plane, shows the vertical stress σ_zz along the chains.");
  prm.leave_subsection();
}

// "axis = position" of Report/Cut plane: checked here, drawn by the report.
void check_cut_plane(const std::string& text) {
  const std::string where = entry_name("report", "Cut plane");
  const auto parts = split_list(text, '=');
  require_entry(parts.size() == 2 && (parts[0] == "x" || parts[0] == "y" || parts[0] == "z"), where,
                text, "'axis = position' with axis x, y or z");
  if (parts[1] == "mid") return;
  std::size_t used = 0;
  try {
    std::stod(parts[1], &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  require_entry(used == parts[1].size() && used > 0, where, text,
                "a position in metres or mid after '='");
}

template <int dim>
void declare_stages(dealii::ParameterHandler& prm, const std::vector<std::string>& only) {
  auto wanted = [&](const std::string& s) {
    return only.empty() || std::find(only.begin(), only.end(), s) != only.end();
  };
  if (wanted("packing")) PackingStage<dim>::declare_parameters(prm);
  if (wanted("lattice")) LatticeStage<dim>::declare_parameters(prm);
  if (wanted("lem") || wanted("calibration")) LemStage<dim>::declare_parameters(prm);
  if (wanted("calibration")) CalibrationStage<dim>::declare_parameters(prm);
  if (wanted("md")) MdStage<dim>::declare_parameters(prm);
  if (wanted("fem")) FemStage<dim>::declare_parameters(prm);
  if (wanted("analysis")) AnalysisStage<dim>::declare_parameters(prm);
  if (wanted("compare")) CompareStage<dim>::declare_parameters(prm);
  if (wanted("output")) OutputStage<dim>::declare_parameters(prm);
}

// deal.II's exception text carries its own source location; the user needs only the
// "additional information" part, which names the file, line, entry and pattern.
std::string scene_error(const dealii::ExceptionBase& e) {
  std::ostringstream info;
  e.print_info(info);
  std::string text = info.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto start = text.find_first_not_of(" \n");
  return start == std::string::npos ? e.get_exc_name() : text.substr(start);
}

void parse_scene(dealii::ParameterHandler& prm, const std::string& path, bool skip_undefined) {
  require_input(std::filesystem::is_regular_file(path), "scene " + path + ": no such file");
  try {
    prm.parse_input(path, "", skip_undefined);
  } catch (const dealii::ExceptionBase& e) {
    throw InputError("scene " + path + ": " + scene_error(e));
  }
}

std::string lem_input(dealii::ParameterHandler& prm) {
  prm.enter_subsection("LEM");
  const std::string input = prm.get("Input");
  prm.leave_subsection();
  return input;
}

std::string fem_material(dealii::ParameterHandler& prm) {
  prm.enter_subsection("FEM");
  const std::string material = prm.get("Material");
  prm.leave_subsection();
  return material;
}

bool lattice_on_box(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Lattice");
  const bool box = prm.get("Domain") == "box";
  prm.leave_subsection();
  return box;
}

std::string md_restart(dealii::ParameterHandler& prm) {
  prm.enter_subsection("MD");
  const std::string restart = prm.get("Restart");
  prm.leave_subsection();
  return restart;
}

template <int dim>
struct Pipeline {
  dealii::ParameterHandler prm;
  std::vector<std::string> stages;
  std::string cut_plane;  // Report/Cut plane, for forcechain report (3D)
  std::optional<PackingStage<dim>> packing;
  std::optional<LatticeStage<dim>> lattice;
  std::optional<CalibrationStage<dim>> calibration;
  std::optional<LemStage<dim>> lem;
  std::optional<MdStage<dim>> md;
  std::optional<FemStage<dim>> fem;
  std::optional<AnalysisStage<dim>> analysis;
  std::optional<CompareStage<dim>> compare;
  std::optional<OutputStage<dim>> output;

  // Everything is read and checked here, before any stage runs or any file is written.
  explicit Pipeline(const std::string& scene) {
    declare_global(prm);
    declare_stages<dim>(prm, {});
    parse_scene(prm, scene, false);
    stages = split_list(prm.get("Stages"));
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const auto& s = stages[k];
      for (std::size_t l = 0; l < k; ++l)
        require_input(stages[l] != s, "scene " + scene + ": \"Stages\" names " + s + " twice");
      if (s == "lem" && !lem_input(prm).empty()) continue;  // reads an earlier run's lattice
      if (s == "lattice" && lattice_on_box(prm)) continue;  // needs no packing
      // The FEM's material from an earlier stage: the calibration's moduli or the LEM's phases.
      for (const auto& [material, stage] :
           {std::pair{"lattice calibration", "calibration"}, std::pair{"lattice phases", "lem"}})
        if (s == "fem" && fem_material(prm) == material)
          require_input(std::find(stages.begin(), stages.begin() + k, stage) != stages.begin() + k,
                        "scene " + scene + ": FEM/Material = " + material + " needs the " + stage +
                            " stage before fem in \"Stages\"");
      if (s == "md" && !md_restart(prm).empty()) continue;  // continues from a checkpoint
      for (const auto& input : stage_inputs().at(s)) {
        const bool before =
            std::find(stages.begin(), stages.begin() + k, input) != stages.begin() + k;
        require_input(before, "scene " + scene + ": stage " + s + " needs the output of " + input +
                                  ", which \"Stages\" does not run before it");
      }
    }
    auto runs = [&](const std::string& s) {
      return std::find(stages.begin(), stages.end(), s) != stages.end();
    };
    const std::string dir = std::filesystem::path(scene).parent_path().string();
    try {
      prm.enter_subsection("Report");
      cut_plane = prm.get("Cut plane");
      prm.leave_subsection();
      check_cut_plane(cut_plane);
      if (runs("packing")) packing.emplace(prm, dir);
      if (runs("lattice")) lattice.emplace(prm, dir);
      if (runs("calibration")) calibration.emplace(prm, dir);
      if (runs("lem")) lem.emplace(prm, dir);
      if (runs("md")) md.emplace(prm, dir);
      if (runs("fem")) fem.emplace(prm, dir);
      if (runs("analysis")) analysis.emplace(prm, dir);
      if (runs("compare")) compare.emplace(prm, dir);
      if (runs("output")) output.emplace(prm, dir);
    } catch (const InputError& e) {
      throw InputError("scene " + scene + ": " + e.what());
    }
  }

  void run(RunContext<dim>& ctx) {
    for (const auto& s : stages) {
      ctx.reporter.message(s, "start");
      if (s == "packing") packing->run(ctx);
      if (s == "lattice") lattice->run(ctx);
      if (s == "calibration") calibration->run(ctx);
      if (s == "lem") lem->run(ctx);
      if (s == "md") md->run(ctx);
      if (s == "fem") fem->run(ctx);
      if (s == "analysis") analysis->run(ctx);
      if (s == "compare") compare->run(ctx);
      if (s == "output") output->run(ctx);
      ctx.timings.record_memory(s);
    }
  }
};

std::string scene_name(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

template <int dim>
void run_dim(const RunOptions& options, MPI_Comm comm) {
  Pipeline<dim> pipeline(options.scene_path);
  RunContext<dim> ctx;
  MPI_Comm_rank(comm, &ctx.rank);
  ctx.comm = comm;
  ctx.scene_path = options.scene_path;
  ctx.output_dir =
      options.output_dir.empty() ? "out/" + scene_name(options.scene_path) : options.output_dir;
  ctx.seed = pipeline.prm.get_integer("Seed");
  ctx.reporter = Reporter(options.quiet, ctx.rank == 0);
  if (ctx.is_root()) {
    std::error_code error;
    std::filesystem::create_directories(ctx.output_dir, error);
    require_input(!error, "--output " + ctx.output_dir + ": cannot create the directory (" +
                              error.message() + ")");
  }
  if (!options.allocator.empty()) ctx.reporter.message("run", "memory: " + options.allocator);
  MPI_Barrier(comm);

  {
    ScopedTimer total(ctx.timings, "total");
    pipeline.run(ctx);
  }

  if (!ctx.is_root()) return;
  ctx.summary.set("scene", options.scene_path);
  ctx.summary.set("dim", dim);
  ctx.summary.set("version", std::string(FORCECHAIN_VERSION));
  ctx.summary.set("stages", pipeline.stages);
  if (dim == 3) ctx.summary.set("report.cut_plane", pipeline.cut_plane);
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  ctx.summary.set("mpi_ranks", ranks);
  ctx.summary.set("threads", options.threads);
  if (!options.allocator.empty()) ctx.summary.set("allocator", options.allocator);
  for (const auto& [name, seconds] : ctx.timings.seconds())
    ctx.summary.set_in("timings", name, seconds);
  for (const auto& [name, mark] : ctx.timings.memory()) {
    ctx.summary.set_in("memory.peak_mib", name, mark.peak_mib);
    ctx.summary.set_in("memory.resident_mib", name, mark.resident_mib);
  }
  std::ostringstream resolved;
  pipeline.prm.print_parameters(resolved, dealii::ParameterHandler::PRM);
  write_text_file_atomically(ctx.output_path("scene.resolved.prm"), resolved.str());
  write_text_file_atomically(ctx.output_path("summary.json"), ctx.summary.to_json());
  ctx.reporter.message(
      "run", "wrote " + ctx.output_dir + " in " + std::to_string(ctx.timings.get("total")) + " s");
}

}  // namespace

void run_scene(const RunOptions& options, MPI_Comm comm) {
  dealii::ParameterHandler probe;
  probe.declare_entry("Dimension", "2", dealii::Patterns::Integer(2, 3), "");
  parse_scene(probe, options.scene_path, true);
  if (probe.get_integer("Dimension") == 3)
    run_dim<3>(options, comm);
  else
    run_dim<2>(options, comm);
}

void print_default_scene(std::ostream& out, int dim, const std::vector<std::string>& stages) {
  for (const auto& s : stages)
    require_input(stage_inputs().count(s) > 0, "params: unknown stage " + s);
  dealii::ParameterHandler prm;
  declare_global(prm);
  if (dim == 3)
    declare_stages<3>(prm, stages);
  else
    declare_stages<2>(prm, stages);
  prm.print_parameters(out, dealii::ParameterHandler::PRM);
}

}  // namespace forcechain::app
