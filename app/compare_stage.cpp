#include "app/compare_stage.h"

#include <deal.II/base/parameter_handler.h>

#include "app/analysis_stage.h"
#include "app/parameters.h"

namespace forcechain::app {

template <int dim>
void CompareStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Compare");
  prm.declare_entry("Networks", "lem:md", dealii::Patterns::Anything(),
                    "Pairs of contact networks of this run to match by particle pair, "
                    "'a:b, c:d' (lem, md, cd).");
  prm.leave_subsection();
}

template <int dim>
CompareStage<dim>::CompareStage(dealii::ParameterHandler& prm, const std::string&) {
  prm.enter_subsection("Compare");
  const std::string text = prm.get("Networks");
  prm.leave_subsection();
  pairs_ = parse_network_pairs(text, entry_name("compare", "Networks"));
  require_entry(!pairs_.empty(), entry_name("compare", "Networks"), "(empty)",
                "at least one pair a:b");
}

template <int dim>
void CompareStage<dim>::run(RunContext<dim>& ctx) const {
  ScopedTimer timer(ctx.timings, "compare");
  for (const auto& [first, second] : pairs_) {
    compare_run_networks(ctx, first, second, "compare", "/compare",
                         entry_name("compare", "Networks"));
    const std::string key = "compare." + first + "_" + second;
    ctx.reporter.message(
        "compare",
        first + " against " + second + ": " + figure(ctx.summary.number(key + ".matched"), 6) +
            " contacts matched, Pearson " +
            figure(ctx.summary.number(key + ".normal_force_correlation"), 3) + " (normal), " +
            figure(ctx.summary.number(key + ".tangential_force_correlation"), 3) + " (tangential)");
  }
}

template class CompareStage<2>;
template class CompareStage<3>;

}  // namespace forcechain::app
