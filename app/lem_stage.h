#pragma once
// The `lem` stage: assemble the bond network into Tpetra, solve with Belos + MueLu (or
// Amesos2), and post-process bond forces, node stresses and particle contact forces
// (physics.md §2).
#include <vector>

#include "app/run_context.h"
#include "lattice/lem_model.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class LemStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads and checks the parameters; relative paths are taken from the scene's folder.
  LemStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;
  /// True if the stage reads its lattice from an earlier run (set Input), not from this one.
  bool reads_input() const { return !input_.empty(); }
  /// The bond model and solver as read (the calibration stage's patch tests use them).
  const lattice::LemModel& model() const { return model_; }
  const lattice::SolverParameters& solver() const { return solver_; }

 private:
  std::vector<lattice::BoundaryCondition> boundary_conditions(
      const LatticeGeometry<dim>& lattice) const;
  void record(RunContext<dim>& ctx) const;

  std::string input_;  // results.h5 of an earlier run whose lattice (and packing) this stage reads
  lattice::LemModel model_;
  lattice::SolverParameters solver_;
  double stress_balance_tolerance_ = 1e-4;
  std::string loading_;
  double vertical_strain_ = 0;
  std::vector<lattice::BoundaryCondition> custom_conditions_;
};

/// Parses "set:component:kind:value; ..." (component x, y, z, rx, ry, rz or rot; kind
/// displacement or force), e.g. "bottom:y:displacement:0; top:y:force:-10".
template <int dim>
std::vector<lattice::BoundaryCondition> parse_boundary_conditions(const std::string& text,
                                                                  const std::string& where);

}  // namespace forcechain::app
