#include "app/verify_composite.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/pipeline.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/summary.h"

namespace forcechain::app {

namespace {

constexpr double minimum_diameter = 1e-3;  // [m]
// The continuum's largest triangle edge for every row: the lattice's mean bond length at 8
// nodes per d_min (halving it changed the mean-stress difference by < 1e-4).
constexpr double fem_cell_size = 1.2e-4;

// scenes/verify/lem-vs-fem-composite.prm at `nodes` lattice nodes per minimum diameter.
std::string scene(int nodes) {
  std::ostringstream s;
  s << "set Dimension = 2\nset Seed = 1\nset Stages = packing, lattice, lem, fem\n"
    << "subsection Packing\n  set Source = deposition\n  set Particles = 150\n"
    << "  set Size distribution = uniform by volume\n  set Minimum diameter = " << minimum_diameter
    << "\n  set Maximum diameter = " << 3 * minimum_diameter << "\n  set Trim top = 1\nend\n"
    << "subsection Lattice\n  set Type = random\n  set Nodes per minimum diameter = " << nodes
    << "\n  set Crop margin = 0.5\n  set Matrix volume fraction = 0.05\nend\n"
    << "subsection LEM\n  set Element = facet spring\n  set Shear ratio = 1\n"
    << "  set Particle Young's modulus = 1e10\n  set Matrix Young's modulus = 1e9\n"
    << "  set Loading = vertical compression\n  set Vertical strain = 1e-4\n"
    << "  subsection Solver\n    set Tolerance = 1e-10\n  end\nend\n"
    << "subsection FEM\n  set Domain = composite\n  set Cell shape = simplex\n"
    << "  set Degree = 2\n  set Cell size = " << fem_cell_size
    << "\n  set Material = lattice phases\n  set Vertical strain = 1e-4\nend\n";
  return s.str();
}

}  // namespace

coupling::VerificationCase composite_verification_case(
    const std::string& output_dir, MPI_Comm comm,
    const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  coupling::VerificationCase c;
  c.name = "lem-vs-fem-composite";
  c.description =
      "a cemented packing (102 disks, d_max = 3 d_min, ρ^m = 0.05, k^p/k^m = 10, facet springs "
      "α = 1) against the continuum of its particles and bridges (P2, fixed mesh), vertical "
      "compression; over the lattice's nodes per d_min";
  c.parameter = "nodes per d_min";
  c.error = "mean-stress difference |σ̄_LEM − σ̄_FEM|/|σ̄_FEM|";
  c.second_error = "relative L2 difference of u at the lattice nodes";
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  for (int nodes : {8, 12, 16}) {
    const fs::path dir = fs::path(output_dir) / ("composite-" + std::to_string(nodes));
    const fs::path scene_path = dir / "scene.prm";
    if (rank == 0) {
      fs::create_directories(dir);
      write_text_file_atomically(scene_path.string(), scene(nodes));
    }
    MPI_Barrier(comm);
    RunOptions options;
    options.scene_path = scene_path.string();
    options.output_dir = dir.string();
    options.quiet = true;
    run_scene(options, comm);
    std::ifstream in(dir / "summary.json");
    std::stringstream text;
    text << in.rdbuf();
    const Summary s = Summary::from_json(text.str());
    coupling::VerificationRow row;
    row.parameter = nodes;
    row.cell_size = s.number("lattice.resolution") * minimum_diameter;  // mean bond length
    row.dofs = static_cast<long long>(s.number("lattice.dofs"));
    row.iterations = static_cast<int>(s.number("lem.iterations"));
    row.error = s.number("fem.mean_stress_vs_lattice");
    row.stress_error = s.number("fem.l2_error_vs_lattice.displacement");
    // The lattice's time: build, labelling and the LEM (the fixed continuum is not in it).
    for (const char* t : {"lattice.build", "lattice.label", "lattice.connectivity", "lem.setup",
                          "lem.assemble", "lem.solve", "lem.postprocess"})
      row.seconds += s.number_in("timings", t, 0.0);
    progress(c.name + ": " + std::to_string(nodes) + " nodes per d_min, mean-stress difference " +
             figure(row.error, 3) + ", u " + figure(row.stress_error, 3));
    c.rows.push_back(row);
  }
  coupling::finish_case(c);
  return c;
}

}  // namespace forcechain::app
