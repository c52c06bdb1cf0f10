#pragma once
// The local stiffness of one lattice bond, dispatched on the element chosen in the scene.
// DOF order of a bond: node a (u_x, u_y, θ in 2D; u_x, u_y, u_z, θ_x, θ_y, θ_z in 3D),
// then node b, all in the global frame.
#include <Eigen/Core>

#include "lattice/lem_model.h"
#include "mesh/lattice_geometry.h"

namespace forcechain::lattice {

template <int dim>
constexpr int dofs_per_node = dim == 2 ? 3 : 6;

template <int dim>
using BondMatrix = Eigen::Matrix<double, 2 * dofs_per_node<dim>, 2 * dofs_per_node<dim>>;
template <int dim>
using BondVector = Eigen::Matrix<double, 2 * dofs_per_node<dim>, 1>;

/// Phase properties of bond `bond` (from its kind).
template <int dim>
const PhaseProperties& bond_phase(const LatticeGeometry<dim>& lattice, std::size_t bond,
                                  const LemModel& model);

/// Global-frame stiffness of bond `bond` of the lattice.
template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model);

}  // namespace forcechain::lattice
