#include "app/verify_distributions.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "analysis/fits.h"
#include "app/verify_composite.h"
#include "core/errors.h"
#include "io/hdf5_file.h"

namespace forcechain::app {

namespace {

// scenes/paper/lem2d-cemented.prm with 1200 disks deposited (about 1000 below the trimmed
// top), at `nodes` lattice nodes per d_min, with the given element and interface bonds: the
// phase model on the paper scenes' lattice (cut at the pores), series bonds on the default
// one (conforming to them).
std::string scene(int nodes, const std::string& element, const std::string& interface_bonds) {
  const char* pores = interface_bonds == "phase" ? "cut" : "conforming";
  std::ostringstream s;
  s << "set Dimension = 2\nset Seed = 2010\nset Stages = packing, lattice, lem, output\n"
    << "subsection Packing\n  set Source = deposition\n  set Particles = 1200\n"
    << "  set Size distribution = uniform by volume\n  set Minimum diameter = 1e-3\n"
    << "  set Maximum diameter = 3e-3\n  set Trim top = 1\nend\n"
    << "subsection Lattice\n  set Type = random\n  set Nodes per minimum diameter = " << nodes
    << "\n  set Crop margin = 1\n  set Matrix volume fraction = 0.01\n"
    // ρ^m moves in whole nodes: 2 % of the target at 6 nodes per d_min.
    << "  set Matrix fraction tolerance = 0.03\n  set Pore boundaries = " << pores << "\nend\n"
    << "subsection LEM\n  set Element = " << element
    << "\n  set Interface bonds = " << interface_bonds
    << "\n  set Particle Young's modulus = 1e10\n  set Matrix Young's modulus = 1e8\n"
    << "  set Loading = vertical compression\n  set Vertical strain = 1e-4\n"
    << "  subsection Solver\n    set Tolerance = 1e-8\n    set Maximum iterations = 5000\n"
    << "  end\nend\n"
    << "subsection Output\n  set VTK files =\n  set Results file = true\nend\n";
  return s.str();
}

double relative_binomial_error(double share, std::size_t n) {
  return n > 0 ? std::sqrt(share * (1 - share) / double(n)) : 0.0;
}

}  // namespace

DistributionFigures distribution_figures(const std::vector<double>& stress_yy,
                                         const std::vector<double>& normal_force) {
  require_input(!stress_yy.empty() && !normal_force.empty(),
                "lem-distribution-resolution: a run without node stresses or contact forces");
  DistributionFigures f;
  double mean = 0;
  for (double s : stress_yy) mean += s;
  mean /= double(stress_yy.size());
  require_input(mean < 0, "lem-distribution-resolution: the mean σ_yy " + figure(mean, 3) +
                              " is not compressive");
  std::vector<double> compression, tension;
  for (double s : stress_yy) (s > 0 ? tension : compression).push_back(s / mean);
  for (double& t : tension) t = -t;  // σ/|⟨σ⟩| > 0
  const auto c = analysis::fit_exponential_tail_mle(compression, 1.0);
  f.beta_compression = c.value("beta");
  f.beta_compression_error = c.error("beta");
  const auto t = analysis::fit_exponential_tail_mle(tension, 0.0);
  f.beta_tension = t.value("beta");
  f.beta_tension_error = t.error("beta");
  f.tensile_share = double(tension.size()) / double(stress_yy.size());
  f.tensile_share_error = relative_binomial_error(f.tensile_share, stress_yy.size());
  std::vector<double> forces;
  double force_mean = 0;
  for (double fn : normal_force)
    if (fn > 0) {
      forces.push_back(fn);
      force_mean += fn;
    }
  require_input(!forces.empty(), "lem-distribution-resolution: no compressive contact force");
  force_mean /= double(forces.size());
  for (double& fn : forces) fn /= force_mean;
  const auto n = analysis::fit_exponential_tail_mle(forces, 1.0);
  f.beta_force = n.value("beta");
  f.beta_force_error = n.error("beta");
  return f;
}

double converged_resolution(const std::vector<double>& resolution,
                            const std::vector<double>& values, const std::vector<double>& errors) {
  const std::size_t n = values.size();
  if (n < 2) return 0;
  const double finest = values.back(), finest_error = errors.back();
  std::size_t from = n - 1;
  for (std::size_t k = n - 1; k-- > 0;) {
    const double tolerance =
        std::max(0.05 * std::abs(finest), 2 * std::hypot(errors[k], finest_error));
    if (!(std::abs(values[k] - finest) <= tolerance)) break;
    from = k;
  }
  return from == n - 1 ? 0 : resolution[from];
}

coupling::VerificationCase distribution_resolution_case(
    const std::string& output_dir, MPI_Comm comm,
    const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  coupling::VerificationCase c;
  c.name = "lem-distribution-resolution";
  c.description =
      "a cemented sample made as the reference one (deposition, d_max = 3 d_min, ρ^m = 0.01, "
      "k^p/k^m = 100, about 1000 disks), vertical compression, beams and facet springs with "
      "interface bonds as a phase (on the paper scenes' lattice, cut at the pores) and in "
      "series (on the default one, conforming to them); over the lattice's nodes per d_min";
  c.parameter = "nodes per d_min";
  c.error = "|β_c − β_c(finest)|/β_c(finest), β_c the σ_yy PDF's compressive tail exponent";
  c.second_error = "|β_f − β_f(finest)|/β_f(finest), β_f the contact-force PDF's exponent";
  const std::vector<int> resolutions = {6, 8, 12, 16, 24};
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"beam", "euler-bernoulli beam"}, {"facet", "facet spring"}};
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  for (const auto& [element_name, element] : variants)
    for (const std::string option : {"phase", "series"}) {
      const std::string variant = element_name + "-" + option;
      std::vector<coupling::VerificationRow> rows;
      std::vector<DistributionFigures> figures;
      for (int nodes : resolutions) {
        const fs::path dir =
            fs::path(output_dir) / ("distribution-" + variant + "-" + std::to_string(nodes));
        Summary s;
        auto row = run_scene_row(scene(nodes, element, option), dir, comm, s);
        row.variant = variant;
        row.parameter = nodes;
        std::vector<double> stress_yy, normal_force;
        if (rank == 0) {
          const auto file = io::H5File::open_read((dir / "results.h5").string());
          const auto stress = file.read<double>("/lem/node_stress");  // M × 2 × 2
          for (std::size_t a = 0; 4 * a + 3 < stress.values.size(); ++a)
            stress_yy.push_back(stress.values[4 * a + 3]);
          normal_force = file.read<double>("/contacts/lem/normal_force").values;
        }
        // The data was read: the case keeps each run's summary and scene, not its 100 MB.
        if (rank == 0) fs::remove(dir / "results.h5");
        figures.push_back(rank == 0 ? distribution_figures(stress_yy, normal_force)
                                    : DistributionFigures{});
        const auto& f = figures.back();
        row.figures = {{"beta_compression", f.beta_compression},
                       {"beta_tension", f.beta_tension},
                       {"tensile_share", f.tensile_share},
                       {"beta_force", f.beta_force},
                       {"beta_compression_error", f.beta_compression_error},
                       {"beta_force_error", f.beta_force_error}};
        progress(c.name + ": " + variant + ", " + std::to_string(nodes) + " nodes per d_min, β_c " +
                 figure(f.beta_compression, 3) + ", β_t " + figure(f.beta_tension, 3) +
                 ", tensile " + figure(f.tensile_share, 3) + ", β_f " + figure(f.beta_force, 3) +
                 ", " + figure(row.seconds, 3) + " s");
        rows.push_back(row);
      }
      // Each row's errors against the finest row of its variant, and where each figure settles.
      const auto& finest = figures.back();
      std::vector<double> n(resolutions.begin(), resolutions.end());
      const auto series = [&](auto member, auto error_member) {
        std::vector<double> v, e;
        for (const auto& f : figures) {
          v.push_back(f.*member);
          e.push_back(f.*error_member);
        }
        return converged_resolution(n, v, e);
      };
      for (std::size_t k = 0; k < rows.size(); ++k) {
        rows[k].error = std::abs(figures[k].beta_compression / finest.beta_compression - 1);
        rows[k].stress_error = std::abs(figures[k].beta_force / finest.beta_force - 1);
        c.rows.push_back(rows[k]);
      }
      const std::pair<std::string, double> converged[] = {
          {"beta_compression", series(&DistributionFigures::beta_compression,
                                      &DistributionFigures::beta_compression_error)},
          {"beta_tension",
           series(&DistributionFigures::beta_tension, &DistributionFigures::beta_tension_error)},
          {"tensile_share",
           series(&DistributionFigures::tensile_share, &DistributionFigures::tensile_share_error)},
          {"beta_force",
           series(&DistributionFigures::beta_force, &DistributionFigures::beta_force_error)}};
      // The paper scenes' lattice (beams, interface phase, cut at the pores) runs at 12 nodes
      // per d_min: its figures must have settled there.
      const double claimed_by = element_name == "beam" && option == "phase" ? 12 : 16;
      for (const auto& [name, from] : converged) {
        c.figures.push_back({"converged_from." + variant + "." + name, from});
        // Reported, not claimed: the criterion says why.
        if (name == "beta_tension" || (name == "tensile_share" && option != "phase")) continue;
        if (!(from > 0 && from <= claimed_by))
          c.failures.push_back(variant + ": " + name +
                               (from > 0 ? " settles only from " + figure(from) + " nodes per d_min"
                                         : " has not settled at 24 nodes per d_min"));
      }
    }
  c.criterion =
      "in every variant the compressive tail exponent β_c and the contact-force exponent β_f "
      "have settled by 16 nodes per d_min, and with the interface as a phase on the cut lattice "
      "the tensile share too (by 12 with beams: the paper scenes' lattice and resolution): from "
      "there on each row is within max(5 %, two combined standard errors) of the 24-node row "
      "(the standard errors of the exponential tails by maximum likelihood, β/√n, and the "
      "binomial one of the tensile share); converged_from.<variant>.<figure> gives the coarsest "
      "resolution from which it holds (0: not even 16). Reported with no claim: the tensile "
      "exponent β_t, and the tensile share of series bonds on the conforming lattice. The "
      "tension is carried where bridges meet particles and at the contacts' edges, re-entrant "
      "corners of the solid where the continuum's stress is singular: on the cut lattice each "
      "refinement resolves more of its tail; on the conforming one, whose outline has those "
      "corners sharp, the tail's exponent settles early and the share of tensile nodes keeps "
      "falling with the bond length";
  coupling::finish_case(c);
  return c;
}

}  // namespace forcechain::app
