#pragma once
// What the stages of one run share: the data flowing between them, the figures they record
// and the reporter they print through (style.md: data flows through the shared types).
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/contact_network.h"
#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "core/packing.h"
#include "core/progress.h"
#include "core/summary.h"
#include "core/timings.h"
#include "coupling/fem_elasticity.h"
#include "coupling/lattice_calibration.h"
#include "coupling/lattice_comparison.h"
#include "io/hdf5_file.h"
#include "lattice/lem_model.h"

namespace forcechain::app {

template <int dim>
struct RunContext {
  std::string scene_path;
  std::string output_dir;
  std::uint64_t seed = 0;
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0;
  Reporter reporter;
  Timings timings;
  Summary summary;

  std::optional<Packing<dim>> packing;
  std::optional<LatticeGeometry<dim>> lattice;
  std::optional<LatticeSolution<dim>> lem;
  std::optional<lattice::LemModel> lem_model;           // the lem stage's bond model (phase moduli)
  std::map<std::string, ContactNetwork<dim>> contacts;  // by method: "lem", "md", "cd"
  // By method: its networks at the end of each phase of its loading (md: every protocol phase).
  std::map<std::string, std::vector<PhaseContactNetwork<dim>>> contact_phases;
  std::shared_ptr<coupling::FemElasticity<dim>> fem;             // the fem stage's solved model
  std::optional<coupling::LatticeCalibration<dim>> calibration;  // the lattice's moduli
  // The fem stage's comparison with the LEM at the lattice nodes (output: difference fields).
  std::optional<coupling::LatticeContinuumComparison<dim>> fem_comparison;
  // Groups that stages add to results.h5 beyond the shared types (e.g. /analysis), written by
  // the output stage into the same file.
  std::vector<std::function<void(io::H5File&)>> results_writers;

  bool is_root() const { return rank == 0; }
  std::string output_path(const std::string& name) const { return output_dir + "/" + name; }
};

}  // namespace forcechain::app
