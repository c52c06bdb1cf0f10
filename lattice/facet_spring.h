#pragma once
// lattice/facet_spring.h — the Voronoi-facet spring element of the rigid-body–spring lattice
// (physics.md §2). No Trilinos, no CGAL here.
#include "core/vec.h"
#include "lattice/bond_stiffness.h"

namespace forcechain::lattice {

/// The facet that a bond crosses and the springs that sit on it (2D: a segment of length ℓ
/// in a plate of thickness t; 3D: the specialisation below).
template <int dim>
struct FacetSpring {
  Vec<dim> facet_center;  // centroid of the Voronoi facet [m]
  double facet_length;    // ℓ [m] (2D)
  double thickness;       // t [m] (2D)
  double youngs_modulus;  // E [Pa]
  double shear_ratio;     // α: shear stiffness / normal stiffness [-]
};

/// 3D: the facet is a polygon normal to the bond.
template <>
struct FacetSpring<3> {
  Vec<3> facet_center;  // centroid c of the Voronoi facet [m]
  double facet_area;    // A [m²]
  // S = ∫ r⊗r dA about the centroid, r in the facet's plane, global frame [m^4]
  // (LatticeGeometry::bond_facet_second_moment).
  Mat<3> facet_second_moment;
  double youngs_modulus;  // E [Pa]
  double shear_ratio;     // α: shear stiffness / normal stiffness [-]
};

/// Stiffness (global frame; DOFs u_x, u_y, θ at a then b) of a rigid-body–spring element
/// (Kawai 1978; Bolander & Saito 1998): both nodes are rigid bodies joined at the facet
/// centroid c by a normal, a shear and a rotational spring,
///   D = diag(k_n, k_s, k_θ) = diag(E·A/L, α·E·A/L, E·I_f/L),  A = ℓ·t,  I_f = t·ℓ³/12.
/// The spring elongations are the jumps, at c, of the two rigid-body motions:
///   [δ_n, δ_s, δ_θ] = B u,  with (u + θ ẑ×(c − x)) of node b minus that of node a projected on
///   n = (b − a)/L and s = ẑ×n, and δ_θ = θ_b − θ_a;   K = Bᵀ D B.
/// Rigid-body motions give B u = 0 exactly, whatever c is.
///
/// 3D (DOFs u_x, u_y, u_z, θ_x, θ_y, θ_z at a then b): the jumps at c are
///   δ = (u_b + θ_b×(c − x_b)) − (u_a + θ_a×(c − x_a)),  Δθ = θ_b − θ_a,
/// and D is that of normal and shear springs spread over the facet, E/L per unit area normally
/// and α·E/L tangentially: a point c + r of the facet opens by δ + Δθ×r, and with r measured
/// from the centroid (∫r dA = 0) the energy ½∫(δ + Δθ×r)ᵀ(E/L)(n⊗n + αP)(δ + Δθ×r) dA splits
/// into a translational and a rotational block,
///   D_δ = (E A/L)(n⊗n + α P),   D_θ = (E/L)[(J P − S) + α J n⊗n],
/// n = (b − a)/L, P = I − n⊗n, J = tr S (the polar moment): an in-plane Δθ opens the facet
/// normally by (Δθ×r)·n = Δθ·(r×n), and ∫(r×n)⊗(r×n) dA = J P − S (the in-plane tensor turned
/// a quarter turn); a twist Δθ·n slides it by |r| Δθ·n. Hence the bending stiffness about an
/// in-plane axis e is E I_e/L (I_e = J − eᵀSe = ∫(r·(n×e))² dA) and the torsion α E J/L.
/// S is taken as P S P (the facet's plane), which it is up to rounding.
template <int dim>
BondMatrix<dim> facet_spring_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                       const FacetSpring<dim>& facet);

}  // namespace forcechain::lattice
