#pragma once
// lattice/facet_spring.h — the Voronoi-facet spring element of the rigid-body–spring lattice
// (physics.md §2). No Trilinos, no CGAL here.
#include "core/vec.h"
#include "lattice/bond_stiffness.h"

namespace forcechain::lattice {

/// The facet that a bond crosses and the springs that sit on it (2D: a segment of length ℓ
/// in a plate of thickness t). 3D will add the facet polygon's area and second moments.
template <int dim>
struct FacetSpring {
  Vec<dim> facet_center;  // centroid of the Voronoi facet [m]
  double facet_length;    // ℓ [m] (2D)
  double thickness;       // t [m] (2D)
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
/// Rigid-body motions give B u = 0 exactly, whatever c is. The 3D instantiation throws
/// std::logic_error ("not yet").
template <int dim>
BondMatrix<dim> facet_spring_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                       const FacetSpring<dim>& facet);

}  // namespace forcechain::lattice
