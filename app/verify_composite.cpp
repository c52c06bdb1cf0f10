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
constexpr double matrix_modulus = 1e9;     // [Pa]
// The continuum's largest triangle edge for every row: the lattice's mean bond length at 8
// nodes per d_min. Halving it moves the continuum's mean σ_yy by 0.4 % at k^p/k^m = 100 and by
// < 1e-4 at 10: the floor of the mean-stress differences.
constexpr double fem_cell_size = 1.2e-4;

// The continuum's own error in σ̄_yy at that cell size (against half of it): the mean-stress
// differences below twice this are not the lattice's, and are left out of its order.
double continuum_error(double contrast) { return contrast > 10 ? 4e-3 : 1e-4; }

// Lattices of one packing per claimed row: the mean-stress difference of series bonds on the
// cut lattice scatters by about ±0.6 % of σ̄ at 8 nodes per d_min from one realization to the
// next (k^p/k^m = 100).
constexpr int series_realizations = 3;

// scenes/verify/lem-vs-fem-composite.prm at `nodes` lattice nodes per minimum diameter.
std::string scene(int nodes, const std::string& interface_bonds, const std::string& pore_boundaries,
                  double contrast, int realization) {
  std::ostringstream s;
  s << "set Dimension = 2\nset Seed = 1\nset Stages = packing, lattice, lem, fem\n"
    << "subsection Packing\n  set Source = deposition\n  set Particles = 150\n"
    << "  set Size distribution = uniform by volume\n  set Minimum diameter = " << minimum_diameter
    << "\n  set Maximum diameter = " << 3 * minimum_diameter << "\n  set Trim top = 1\nend\n"
    << "subsection Lattice\n  set Type = random\n  set Nodes per minimum diameter = " << nodes
    << "\n  set Crop margin = 0.5\n  set Matrix volume fraction = 0.05\n  set Realization = "
    << realization << "\n  set Pore boundaries = " << pore_boundaries << "\nend\n"
    << "subsection LEM\n  set Element = facet spring\n  set Shear ratio = 1\n"
    << "  set Interface bonds = " << interface_bonds
    << "\n  set Particle Young's modulus = " << contrast * matrix_modulus
    << "\n  set Matrix Young's modulus = " << matrix_modulus << "\n"
    << "  set Loading = vertical compression\n  set Vertical strain = 1e-4\n"
    << "  subsection Solver\n    set Tolerance = 1e-10\n  end\nend\n"
    << "subsection FEM\n  set Domain = composite\n  set Cell shape = simplex\n"
    << "  set Degree = 2\n  set Cell size = " << fem_cell_size
    << "\n  set Material = lattice phases\n  set Vertical strain = 1e-4\nend\n";
  return s.str();
}

Summary read_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  return Summary::from_json(text.str());
}

}  // namespace

coupling::VerificationRow run_scene_row(const std::string& scene_text,
                                        const std::filesystem::path& dir, MPI_Comm comm,
                                        Summary& summary) {
  namespace fs = std::filesystem;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const fs::path scene_path = dir / "scene.prm";
  if (rank == 0) {
    fs::create_directories(dir);
    write_text_file_atomically(scene_path.string(), scene_text);
  }
  MPI_Barrier(comm);
  RunOptions options;
  options.scene_path = scene_path.string();
  options.output_dir = dir.string();
  options.quiet = true;
  run_scene(options, comm);
  summary = read_summary(dir);
  coupling::VerificationRow row;
  row.cell_size = summary.number("lattice.resolution") * minimum_diameter;  // mean bond length
  row.dofs = static_cast<long long>(summary.number("lattice.dofs"));
  row.iterations = static_cast<int>(summary.number("lem.iterations"));
  // The lattice's time: build, labelling and the LEM (a continuum or an analysis is not in it).
  for (const char* t : {"lattice.bridges", "lattice.build", "lattice.label", "lattice.connectivity",
                        "lem.setup", "lem.assemble", "lem.solve", "lem.postprocess"})
    row.seconds += summary.number_in("timings", t, 0.0);
  return row;
}

coupling::VerificationCase composite_verification_case(
    const std::string& output_dir, MPI_Comm comm,
    const std::function<void(const std::string&)>& progress) {
  coupling::VerificationCase c;
  c.name = "lem-vs-fem-composite";
  c.description =
      "a cemented packing (102 disks, d_max = 3 d_min, ρ^m = 0.05, facet springs α = 1) against "
      "the continuum of its particles and bridges (P2, triangles of at most 1.2e-4 m, fixed), "
      "vertical compression, at k^p/k^m = 10 and 100, over the lattice's nodes per d_min: "
      "interface bonds in series on a lattice conforming to the pores (the defaults), in "
      "series on the box's lattice cut at the pores, and as a phase of their own on it (the "
      "reference study's lattice)";
  c.parameter = "nodes per d_min";
  c.error = "mean-stress difference |σ̄_LEM − σ̄_FEM|/|σ̄_FEM|";
  c.second_error =
      "relative L2 difference of u at the lattice nodes but for a rigid translation (the "
      "horizontal support is one node, whose own fluctuation moves all of a lattice)";
  c.criterion =
      "with interface bonds in series on the conforming lattice, the mean σ_yy within 5 % of "
      "the continuum's at 8 nodes "
      "per d_min for both contrasts, and its difference falling at a least-squares order of at "
      "least 1 in the bond length over 8 to 24 nodes per d_min (the lattice then converges to "
      "the continuum of its own geometry), over the rows where the difference is above twice "
      "the continuum's own error (1e-4 of σ̄ at k^p/k^m = 10, 4e-3 at 100: its change when "
      "its cells are halved); those rows are means over three lattices of the packing; the "
      "cut lattice and the phase model are shown beside them, with no claim (the phase model "
      "is a different material: an interface phase of its own)";
  const std::vector<int> resolutions = {8, 12, 16, 24};
  for (const std::string option : {"phase", "series-cut", "series"})
    for (const double contrast : {10.0, 100.0}) {
      const std::string variant = option + "-" + figure(contrast);
      const bool claimed = option == "series";  // series bonds, conforming lattice
      const std::string interface_bonds = option == "phase" ? "phase" : "series";
      const std::string pore_boundaries = claimed ? "conforming" : "cut";
      const int realizations = claimed ? series_realizations : 1;
      std::vector<double> h, mean_stress, displacement, stress_yy;
      for (int nodes : resolutions) {
        coupling::VerificationRow row;
        row.variant = variant;
        row.parameter = nodes;
        std::vector<std::pair<std::string, double>> sums;
        std::vector<double> differences;
        for (int k = 0; k < realizations; ++k) {
          const auto dir = std::filesystem::path(output_dir) /
                           ("composite-" + variant + "-" + std::to_string(nodes) +
                            (k ? "-" + std::to_string(k) : ""));
          Summary s;
          const auto one = run_scene_row(
              scene(nodes, interface_bonds, pore_boundaries, contrast, k), dir, comm, s);
          row.cell_size += one.cell_size / realizations;
          row.dofs = one.dofs;
          row.iterations = one.iterations;
          row.seconds += one.seconds / realizations;
          differences.push_back(s.number("fem.mean_stress_vs_lattice"));
          const std::pair<std::string, double> figures[] = {
              {"mean_stress_difference", s.number("fem.mean_stress_vs_lattice")},
              {"displacement_modulo_translation",
               s.number("fem.l2_error_vs_lattice.displacement_modulo_translation")},
              {"mean_stress_yy_ratio",
               s.number("lem.mean_stress.yy") / s.number("fem.mean_stress.yy")},
              {"displacement", s.number("fem.l2_error_vs_lattice.displacement")},
              {"stress_yy_l2", s.number("fem.l2_error_vs_lattice.stress_yy")},
              {"ks_all", s.number("fem.stress_yy_distribution.all.ks_distance")},
              {"ks_particle", s.number("fem.stress_yy_distribution.particle.ks_distance")},
              {"ks_matrix", s.number("fem.stress_yy_distribution.matrix.ks_distance")}};
          if (sums.empty())
            for (const auto& [name, value] : figures) sums.push_back({name, 0.0});
          for (std::size_t f = 0; f < sums.size(); ++f)
            sums[f].second += figures[f].second / realizations;
        }
        row.error = sums[0].second;
        row.stress_error = sums[1].second;
        row.figures.assign(sums.begin() + 2, sums.end());
        double spread = 0;
        for (double d : differences) spread = std::max(spread, std::abs(d - row.error));
        row.figures.push_back({"realizations", double(realizations)});
        row.figures.push_back({"mean_stress_difference_scatter", spread});
        if (claimed && nodes == 8) row.error_bound = 0.05;
        progress(c.name + ": " + variant + ", " + std::to_string(nodes) +
                 " nodes per d_min, mean-stress difference " + figure(row.error, 3) +
                 (realizations > 1 ? " (mean of " + std::to_string(realizations) + ", ± " +
                                         figure(spread, 2) + ")"
                                   : "") +
                 ", u " + figure(row.stress_error, 3));
        // The order counts the rows whose difference is the lattice's, not the continuum's.
        if (row.error > 2 * continuum_error(contrast)) {
          h.push_back(row.cell_size);
          mean_stress.push_back(row.error);
          displacement.push_back(row.stress_error);
          stress_yy.push_back(row.figures[2].second);
        }
        c.rows.push_back(row);
      }
      const double order = h.size() >= 2 ? coupling::log_slope(h, mean_stress) : 0.0;
      c.figures.push_back({"order_mean_stress." + variant, order});
      c.figures.push_back({"order_displacement." + variant, coupling::log_slope(h, displacement)});
      c.figures.push_back({"order_stress_yy." + variant, coupling::log_slope(h, stress_yy)});
      c.figures.push_back({"order_rows." + variant, double(h.size())});
      if (claimed && !(order >= 1))
        c.failures.push_back("the mean-stress difference of " + variant + " falls at order " +
                             figure(order, 3) + " (below 1)");
    }
  coupling::finish_case(c);
  return c;
}

}  // namespace forcechain::app
