#pragma once
// The `compare` stage (design.md: cross-checks between methods; issue 5): the contact networks
// of two methods on one packing (LEM and MD, say) matched by particle pair, with the Pearson
// correlations of their normal and tangential forces (compare.<a>_<b>.*, results.h5
// /compare/<a>_<b>; `forcechain report` plots the two PDFs and the matched forces).
#include <string>
#include <utility>
#include <vector>

#include "app/run_context.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class CompareStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  CompareStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  std::vector<std::pair<std::string, std::string>> pairs_;
};

}  // namespace forcechain::app
