#pragma once
// The `calibration` stage: the lattice's effective E and ν from patch tests
// (coupling/lattice_calibration.h) with the LEM's bond model and solver, reported as
// calibration.*; the fem stage takes them as its material with Material = lattice calibration
// (issue 5: the homogeneous limit).
#include <string>

#include "app/lem_stage.h"
#include "app/run_context.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class CalibrationStage {
 public:
  /// Declares its own subsection; it reads the bond model from the LEM subsection, which the
  /// pipeline declares whenever this stage is wanted.
  static void declare_parameters(dealii::ParameterHandler& prm);
  CalibrationStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  LemStage<dim> lem_;  // the bond model and solver
  double strain_ = 1e-4;
  bool hold_contour_rotations_ = false;
};

}  // namespace forcechain::app
