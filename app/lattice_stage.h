#pragma once
// The `lattice` stage: sample nodes, triangulate (CGAL Delaunay), label phases, grow the
// cementing bridges to the target matrix fraction, remove void and floating pieces
// (physics.md §2).
#include <string>
#include <vector>

#include "app/run_context.h"
#include "mesh/lattice_builder.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class LatticeStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads and checks the parameters; relative paths are taken from the scene's folder.
  LatticeStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  void run_box(RunContext<dim>& ctx) const;  // Domain = box: homogeneous, no packing
  std::string random_stream_name() const;    // of the points: Realization's own stream
  // The keys of the built lattice that both domains record.
  void summarise(const LatticeGeometry<dim>& lattice, double spacing, Summary& s) const;
  mesh::LatticeParameters lattice_parameters(double bond_length, const Box<dim>& domain) const;

  std::string type_;
  bool box_domain_ = false;
  Box<dim> box_;
  double bond_length_ = 0.05;
  mesh::LatticeShape shape_ = mesh::LatticeShape::box;
  double radius_ = 0;
  double load_arc_degrees_ = 6;
  double nodes_per_d_min_ = 8;
  std::size_t max_failures_ = 2000;
  long realization_ = 0;
  double thickness_ = 1;
  double crop_margin_ = 0;
  double matrix_volume_fraction_ = 0;
  double matrix_fraction_tolerance_ = 1e-3;
  bool fill_pores_ = false;
  double bridge_gap_ = 0.1;
  bool conforming_ = false;  // Pore boundaries = conforming
  bool remove_floating_ = true;
  std::vector<std::string> anchored_sets_;
};

}  // namespace forcechain::app
