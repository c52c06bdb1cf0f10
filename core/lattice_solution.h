#pragma once
// What an LEM solve gives (physics.md §2): node displacements and rotations, bond forces
// and moments, node stresses, reactions.
#include <map>
#include <string>
#include <vector>

#include "core/vec.h"

namespace forcechain {

template <int dim>
struct LatticeSolution {
  static constexpr int rotations = dim == 2 ? 1 : 3;
  using Rot = Eigen::Matrix<double, rotations, 1>;

  std::vector<Vec<dim>> displacement;              // [m]
  std::vector<Rot> rotation;                       // [rad]
  std::vector<Vec<dim>> bond_force;                // force of node b on node a, global frame [N]
  std::vector<Rot> bond_moment;                    // moment of the bond on node a [N·m]
  std::vector<Mat<dim>> node_stress;               // σ^a = (1/V^a) Σ_b r^ab ⊗ f^ab [Pa]
  std::map<std::string, Vec<dim>> reaction_force;  // Σ of nodal reactions per boundary set [N]
  Mat<dim> mean_stress = Mat<dim>::Zero();         // volume average of node stresses [Pa]
  double elastic_energy = 0;                       // ½ uᵀ K u [J]

  // Solver figures.
  int iterations = 0;
  double relative_residual = 0;  // true ‖b − A x‖/‖b‖
  bool converged = false;
  std::string solver_description;
};

}  // namespace forcechain
