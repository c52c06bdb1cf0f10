#include "app/output_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <map>
#include <thread>
#include <utility>

#include "app/parameters.h"
#include "io/results_file.h"
#include "io/vtk_output.h"

namespace forcechain::app {

template <int dim>
void OutputStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Output");
  prm.declare_entry(
      "VTK files", "lattice, cells, particles, contacts, fem",
      dealii::Patterns::List(dealii::Patterns::Selection("lattice|cells|particles|contacts|fem"),
                             0),
      "Which ParaView files to write: lattice.vtu (bonds and nodes), cells.vtu "
      "(Voronoi cells with node stress: the stress map), particles.vtp, contacts.vtp, fem.vtu "
      "(the continuum model's displacement and cell stresses, when the fem stage ran).");
  prm.declare_entry("Results file", "true", dealii::Patterns::Bool(),
                    "Write results.h5 with all the data of the run.");
  prm.declare_entry(
      "VTK compression", "lz4", dealii::Patterns::Selection("lz4|zlib|none"),
      "How the VTK files' binary data are compressed (ParaView ≥ 5.5 reads all three): lz4 "
      "compresses several times faster than zlib into files about a third larger "
      "(bench/README.md, \"Output\"); none writes the largest files.");
  prm.declare_entry("VTK compression level", "5", dealii::Patterns::Integer(1, 9),
                    "1 (fastest) … 9 (smallest), for lz4 and zlib.");
  prm.declare_entry("Writer threads", "2", dealii::Patterns::Integer(1, 64),
                    "How many files are written at once (each file by one thread; results.h5 "
                    "is one of them).");
  prm.leave_subsection();
}

template <int dim>
OutputStage<dim>::OutputStage(dealii::ParameterHandler& prm, const std::string& scene_dir) {
  prm.enter_subsection("Output");
  vtk_files_ = split_list(prm.get("VTK files"));
  results_file_ = prm.get_bool("Results file");
  const std::string compression = prm.get("VTK compression");
  compression_ = compression == "none"   ? io::VtkCompression::none
                 : compression == "zlib" ? io::VtkCompression::zlib
                                         : io::VtkCompression::lz4;
  compression_level_ = prm.get_integer("VTK compression level");
  writer_threads_ = prm.get_integer("Writer threads");
  prm.leave_subsection();
  // Before any stage runs: the md stage's series are written with it too.
  io::set_vtk_compression(compression_, compression_level_);
}

template <int dim>
void OutputStage<dim>::run(RunContext<dim>& ctx) const {
  auto wants = [&](const std::string& name) {
    return std::find(vtk_files_.begin(), vtk_files_.end(), name) != vtk_files_.end();
  };
  // fem.vtu: each rank writes its cells into the one file (collective).
  const bool fem_file = ctx.fem && wants("fem");
  if (fem_file) {
    ScopedTimer timer(ctx.timings, "output.fem");
    ctx.fem->output_results(ctx.output_path("fem.vtu"));
  }
  if (!ctx.is_root()) return;  // every rank holds the same data: rank 0 writes it once
  ScopedTimer timer(ctx.timings, "output");
  const LatticeSolution<dim>* solution = ctx.lem ? &*ctx.lem : nullptr;
  // Each file is one task; the tasks only read the context, so they run on writer threads.
  std::vector<std::pair<std::string, std::function<void()>>> files;
  std::vector<std::string> written;
  if (fem_file) written.push_back("fem.vtu");
  if (ctx.lattice && wants("lattice"))
    files.emplace_back("lattice.vtu", [&] {
      io::write_lattice_vtu(ctx.output_path("lattice.vtu"), *ctx.lattice, solution);
    });
  if (ctx.lattice && wants("cells"))
    files.emplace_back("cells.vtu", [&] {
      // With the fem stage's comparison: the continuum at each node and the lattice's
      // difference from it, to colour the stress map by (ParaView: the same view as fem.vtu).
      std::map<std::string, std::vector<double>> fem_fields;
      if (ctx.fem_comparison && solution) {
        const auto& c = *ctx.fem_comparison;
        const int v = dim - 1;  // the vertical: yy in 2D, zz in 3D
        const std::string vv = dim == 2 ? "yy" : "zz";
        auto& fem_yy = fem_fields["fem_stress_" + vv];
        auto& diff_yy = fem_fields["stress_" + vv + "_minus_fem"];
        auto& diff_u = fem_fields["displacement_minus_fem"];
        for (std::size_t a = 0; a < c.fem_stress.size(); ++a) {
          fem_yy.push_back(c.fem_stress[a](v, v));
          diff_yy.push_back(solution->node_stress[a](v, v) - c.fem_stress[a](v, v));
          diff_u.push_back((solution->displacement[a] - c.fem_displacement[a]).norm());
        }
      }
      io::write_cells_vtu(ctx.output_path("cells.vtu"), *ctx.lattice, solution, fem_fields);
    });
  if (ctx.packing && wants("particles"))
    files.emplace_back("particles.vtp", [&] {
      io::write_particles_vtp(ctx.output_path("particles.vtp"), *ctx.packing, {});
    });
  if (ctx.packing && wants("contacts"))
    for (const auto& [method, network] : ctx.contacts) {
      const std::string name =
          ctx.contacts.size() == 1 ? "contacts.vtp" : "contacts_" + method + ".vtp";
      files.emplace_back(name, [&ctx, &network = network, name] {
        io::write_contacts_vtp(ctx.output_path(name), *ctx.packing, network);
      });
    }
  if (results_file_)
    files.emplace_back("results.h5", [&] {
      io::ResultsView<dim> view;
      view.packing = ctx.packing ? &*ctx.packing : nullptr;
      view.lattice = ctx.lattice ? &*ctx.lattice : nullptr;
      view.solution = solution;
      for (const auto& [method, network] : ctx.contacts) view.contacts[method] = &network;
      for (const auto& [method, phases] : ctx.contact_phases) view.contact_phases[method] = &phases;
      view.write_extra = ctx.results_writers;
      io::write_results(ctx.output_path("results.h5"), view);
    });

  // The largest first (results.h5, then the bonds and the cells), so that the threads finish
  // together.
  std::rotate(files.rbegin(), files.rbegin() + (results_file_ ? 1 : 0), files.rend());
  std::vector<double> seconds(files.size(), 0.0);
  std::vector<std::exception_ptr> failure(files.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < files.size();) {
      const auto start = std::chrono::steady_clock::now();
      try {
        files[k].second();
      } catch (...) {
        failure[k] = std::current_exception();
      }
      seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min<int>(writer_threads_, int(files.size())); ++t)
    threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  for (const auto& f : failure)
    if (f) std::rethrow_exception(f);  // the first file's failure, as a serial run would give
  for (std::size_t k = 0; k < files.size(); ++k) {
    ctx.timings.add("output." + files[k].first, seconds[k]);
    written.push_back(files[k].first);
  }
  ctx.summary.set("output.files", written);
}

template class OutputStage<2>;
template class OutputStage<3>;

}  // namespace forcechain::app
