#pragma once
// The local stiffness of one lattice bond, dispatched on the element chosen in the scene.
// DOF order of a bond: node a (u_x, u_y, θ in 2D; u_x, u_y, u_z, θ_x, θ_y, θ_z in 3D),
// then node b, all in the global frame.
#include <Eigen/Core>

#include "core/lattice_geometry.h"
#include "lattice/lem_model.h"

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

/// Global-frame stiffness of bond `bond` of the lattice, from the element chosen in the model
/// and the bond's phase (physics.md §2). The out-of-plane thickness t is the lattice's
/// (lattice.thickness); the facet length is ℓ = bond_area / t.
///  - beams: h = model.beam_height_ratio·L, or ℓ if that ratio is 0; A = h·t, I = t·h³/12;
///    Timoshenko: G = E/(2(1+ν)), κ = 5/6, φ_T = 12EI/(κGAL²) (frame_beam.h);
///  - facet springs: k_n = E·ℓ·t/L, k_s = α·k_n, k_θ = E·(tℓ³/12)/L (facet_spring.h).
/// With model.interface_bonds = series an interface bond is its pieces in series
/// (series_bond.h): facet springs take the series modulus, beams the exact stiffness of the
/// piecewise beam (frame_beam.h); the adherence, if any, adds a compliance per outline.
template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model);

}  // namespace forcechain::lattice
