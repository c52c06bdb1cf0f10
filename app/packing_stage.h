#pragma once
// The `packing` stage: generate (sequential deposition, random sequential addition) or import
// (CSV, HDF5, LAMMPS dump) the particles (physics.md §1).
#include <string>

#include "app/run_context.h"
#include "core/size_distribution.h"

namespace dealii {
class ParameterHandler;  // deal.II stays in the .cpp files (design.md)
}

namespace forcechain::app {

template <int dim>
class PackingStage {
 public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads and checks the parameters; relative paths are taken from the scene's folder.
  PackingStage(dealii::ParameterHandler& prm, const std::string& scene_dir);
  void run(RunContext<dim>& ctx) const;

 private:
  Packing<dim> make(RunContext<dim>& ctx) const;
  void record(RunContext<dim>& ctx) const;

  std::string source_;
  std::string file_;
  std::size_t particles_ = 0;
  SizeDistribution sizes_;
  double width_ = 0;
  double depth_ = 0;
  double trim_top_ = 0;
  Vec<dim> box_size_;
  double solid_fraction_ = 0;
  bool allow_overlaps_ = false;
  bool periodic_ = false;
  double overlap_tolerance_ = 0;
  double contact_tolerance_ = 0;
};

}  // namespace forcechain::app
