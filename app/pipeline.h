#pragma once
// The stage pipeline: reads a scene, checks every parameter before any work, runs the stages
// named in `Stages` in order and writes scene.resolved.prm and summary.json (design.md).
#include <mpi.h>

#include <ostream>
#include <string>
#include <vector>

namespace forcechain::app {

struct RunOptions {
  std::string scene_path;
  std::string output_dir;  // empty: out/<scene name>
  int threads = 1;
  bool quiet = false;
  std::string allocator;  // what the executable allocates with (core/allocator.h), if known
};

/// The stages this build knows, in their natural order.
const std::vector<std::string>& known_stages();

/// Runs a scene; throws InputError (exit 2), NumericalError (exit 3) or anything else (1).
void run_scene(const RunOptions& options, MPI_Comm comm);

/// Writes the documented default scene (every parameter, its default, pattern and
/// documentation) for the named stages, or all of them if `stages` is empty.
void print_default_scene(std::ostream& out, int dim, const std::vector<std::string>& stages);

}  // namespace forcechain::app
