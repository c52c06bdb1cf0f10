#pragma once
// The `analysis` stage: force and stress distributions with their fits, coordination and
// rattlers, particle stresses and pressure phases, and comparisons between the networks of
// the run (physics.md §1, §6, §7). Reads whatever the earlier stages made.
#include <string>
#include <vector>

#include "app/run_context.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class AnalysisStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  AnalysisStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  void analyse_network(RunContext<dim>& ctx, const ContactNetwork<dim>& network) const;
  void analyse_particles(RunContext<dim>& ctx, const std::string& method) const;
  void analyse_node_stress(RunContext<dim>& ctx) const;
  void compare(RunContext<dim>& ctx, const std::string& first, const std::string& second) const;

  std::vector<std::string> networks_;  // empty: all
  std::size_t bins_ = 40;
  double tail_threshold_ = 1;
  double force_reference_ = 0;  // [N]; 0: the mean of each sample
  double active_threshold_ = 1e-9;
  int stress_i_ = dim - 1, stress_j_ = dim - 1;
  std::string stress_component_;
  std::string particle_network_;
  std::vector<std::pair<std::string, std::string>> comparisons_;
};

}  // namespace forcechain::app
