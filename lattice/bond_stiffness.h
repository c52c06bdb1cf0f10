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
/// and the bond's phase (physics.md §2). G = E/(2(1+ν)) and κ = 5/6 throughout.
/// 2D: the out-of-plane thickness t is the lattice's (lattice.thickness); the facet length is
/// ℓ = bond_area / t.
///  - beams: h = model.beam_height_ratio·L, or ℓ if that ratio is 0; A = h·t, I = t·h³/12;
///    Timoshenko: φ_T = 12EI/(κGAL²) (frame_beam.h);
///  - facet springs: k_n = E·ℓ·t/L, k_s = α·k_n, k_θ = E·(tℓ³/12)/L (facet_spring.h).
/// 3D: the facet is the polygon of area bond_area, centroid bond_facet_center and second-moment
/// tensor S = bond_facet_second_moment (InputError if the lattice lacks it where it is needed).
///  - beams, model.beam_height_ratio > 0: the square h × h, h = ratio·L: A = h², I_y = I_z = h⁴/12,
///    J = 0.1406 h⁴ (Saint-Venant's torsion constant of a square, Roark's Formulas for Stress and
///    Strain, table 10.7), any transverse axis;
///  - beams, ratio 0: the facet's own section: A = bond_area, I_z ≤ I_y the principal values of S
///    in the facet's plane, the axis y along the principal direction of I_z (I_z = ∫y² dA), and
///    J = I_y + I_z, the polar moment — exact for a circle, an over-estimate of the torsional
///    stiffness of any other section (a square's Saint-Venant J is 0.84 of its polar moment);
///    Timoshenko: φ_y = 12EI_z/(κGAL²), φ_z = 12EI_y/(κGAL²); the torsion GJ/L in both;
///  - facet springs: normal E/L and shear α·E/L per unit area spread over the facet
///    (facet_spring.h): (EA/L)(n⊗n + αP) and (E/L)[(J P − S) + α J n⊗n] at the centroid.
/// With model.interface_bonds = series an interface bond is its pieces in series
/// (series_bond.h): facet springs take the series modulus, beams the exact stiffness of the
/// piecewise beam (frame_beam.h; in 3D its torsion Σ ℓ/(G J) too); the adherence, if any, adds a
/// compliance per outline, a joint of axial stiffness k_i·A and shear k_i·A/(2(1+ν_i)).
template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model);

}  // namespace forcechain::lattice
