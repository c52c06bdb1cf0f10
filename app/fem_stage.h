#pragma once
// The `fem` stage: the continuum model (coupling/fem_elasticity.h, deal.II) on the lattice's
// domain (or a box, or the composite mesh of the packing's particles and bridges,
// mesh/composite_mesh.h) under the LEM's loading, and, when the LEM ran, the comparison of the
// two at the lattice nodes (issue 5: the homogeneous-limit and heterogeneous cross-checks).
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/run_context.h"
#include "coupling/fem_elasticity.h"
#include "lattice/lem_model.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class FemStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  FemStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  // The lattice's shape in its box (mesh/lattice_builder.h): box, plate with a hole, disk.
  struct FemShape {
    coupling::FemDomainKind kind = coupling::FemDomainKind::box;
    double radius = 0;               // of the hole or the disk [m]
    double load_arc = 0;             // disk [rad]
    std::optional<Vec<dim>> corner;  // the lattice's corner node (a composite mesh)
  };
  coupling::FemProblem<dim> problem(const Box<dim>& box, double thickness, double cell_size,
                                    const coupling::FemMaterial& material,
                                    coupling::PlaneModel plane, const FemShape& shape) const;
  void compare_with_lattice(RunContext<dim>& ctx, const coupling::FemElasticity<dim>& fem,
                            double cell_size, const std::vector<Vec<dim>>* points) const;
  /// Domain = composite: the mesh of the packing's particles and the lattice's bridges in the
  /// problem; returns the lattice nodes' points inside its cells.
  std::vector<Vec<dim>> mesh_composite(RunContext<dim>& ctx, double cell_size,
                                       coupling::FemProblem<dim>& problem) const;
  /// The phases' continuum moduli from the LEM's bond model (Material = lattice phases).
  std::map<int, coupling::FemMaterial> phase_materials(RunContext<dim>& ctx) const;

  std::string domain_;  // "lattice", "box" or "composite"
  Box<dim> box_;
  coupling::FemMesh mesh_;
  double cell_size_ = 0;
  coupling::FemMaterial material_;
  coupling::PlaneModel plane_ = coupling::PlaneModel::strain;
  std::string material_kind_;  // given, lattice calibration, lattice phases
  double thickness_ = 1;
  std::string loading_;
  double vertical_strain_ = 0;
  std::vector<lattice::BoundaryCondition> custom_conditions_;
  coupling::FemSolverParameters solver_;
};

}  // namespace forcechain::app
