#pragma once
// The `md` stage: soft-contact molecular dynamics of the packing (physics.md §3) through a
// sequence of protocols — isotropic compaction, relaxation, triaxial (biaxial in 2D), simple
// shear (2D) — in a periodic cell or a box of walls, optionally with cohesive bonds or
// capillary bridges; checkpoints, restart, output series; the final packing and its contact
// network (method "md") for the stages after it.
#include <string>
#include <vector>

#include "app/run_context.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

struct MdStageParameters;  // everything read from the scene (md_stage.cpp)

template <int dim>
class MdStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads and checks the parameters; relative paths are taken from the scene's folder.
  MdStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  ~MdStage();
  MdStage(MdStage&&) noexcept;
  void run(RunContext<dim>& ctx) const;
  /// True if the stage continues from a checkpoint (set Restart) instead of the packing.
  bool restarts() const;

 private:
  std::unique_ptr<MdStageParameters> p_;
};

}  // namespace forcechain::app
