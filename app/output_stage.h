#pragma once
// The `output` stage: VTK files for ParaView and results.h5 (design.md, outputs of a run).
#include <string>
#include <vector>

#include "app/run_context.h"
#include "io/vtk_output.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class OutputStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads and checks the parameters; relative paths are taken from the scene's folder.
  OutputStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  std::vector<std::string> vtk_files_;
  bool results_file_ = true;
  io::VtkCompression compression_ = io::VtkCompression::lz4;
  int compression_level_ = 5;
  int writer_threads_ = 2;
};

}  // namespace forcechain::app
