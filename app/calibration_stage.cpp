#include "app/calibration_stage.h"

#include <deal.II/base/parameter_handler.h>

#include "app/parameters.h"
#include "core/errors.h"

namespace forcechain::app {

template <int dim>
void CalibrationStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Calibration");
  prm.declare_entry("Strain", "1e-4", dealii::Patterns::Double(0, 0.1),
                    "Magnitude of each uniform strain state imposed on the contour nodes "
                    "(u = ε x; the answer is linear in it).");
  prm.declare_entry("Contour rotations", "free", dealii::Patterns::Selection("free|held"),
                    "free: the contour nodes' rotations are unknowns (the sample's apparent "
                    "stiffness, with the surface effect its lattice BVPs share); held: they are "
                    "held at the strain's rotation, zero (a stiffer bound; exact on a "
                    "centrosymmetric lattice, e.g. FCC, and for facet springs with α = 1).");
  prm.leave_subsection();
}

template <int dim>
CalibrationStage<dim>::CalibrationStage(dealii::ParameterHandler& prm, const std::string& scene_dir)
    : lem_(prm, scene_dir) {
  prm.enter_subsection("Calibration");
  strain_ = prm.get_double("Strain");
  hold_contour_rotations_ = prm.get("Contour rotations") == "held";
  prm.leave_subsection();
  require_entry(strain_ > 0, entry_name("calibration", "Strain"), figure(strain_),
                "a positive strain");
}

template <int dim>
void CalibrationStage<dim>::run(RunContext<dim>& ctx) const {
  require_input(ctx.lattice.has_value(),
                "stage calibration needs a lattice: add lattice before calibration in Stages");
  const auto& model = lem_.model();
  const auto c =
      coupling::calibrate_lattice(*ctx.lattice, model, lem_.solver(), ctx.comm, ctx.timings,
                                  ctx.reporter, strain_, hold_contour_rotations_);
  auto& summary = ctx.summary;
  summary.set("calibration.youngs_modulus", c.youngs_modulus);
  summary.set("calibration.poisson_ratio", c.poisson_ratio);
  summary.set("calibration.bulk_modulus", c.bulk_modulus);
  summary.set("calibration.shear_modulus", c.shear_modulus);
  summary.set("calibration.anisotropy", c.anisotropy);
  summary.set("calibration.iterations", c.iterations);
  summary.set("calibration.max_relative_residual", c.max_relative_residual);
  summary.set("calibration.strain", c.strain);
  summary.set("calibration.contour_rotations",
              std::string(c.contour_rotations_held ? "held" : "free"));
  std::vector<double> voigt;  // row by row, Voigt order xx, yy, (zz), xy, (yz, xz)
  for (int i = 0; i < c.stiffness.rows(); ++i)
    for (int j = 0; j < c.stiffness.cols(); ++j) voigt.push_back(c.stiffness(i, j));
  summary.set("calibration.stiffness_voigt", voigt);
  ctx.calibration = c;
}

template class CalibrationStage<2>;
template class CalibrationStage<3>;

}  // namespace forcechain::app
