#pragma once
// lattice/frame_beam.h — the frame-beam bond element (physics.md §2). No Trilinos, no CGAL here.
#include <vector>

#include "core/vec.h"
#include "lattice/bond_stiffness.h"

namespace forcechain::lattice {

/// Section of a frame beam. Timoshenko shear enters through φ_T = 12EI/(κ G A L²)
/// (0: Euler–Bernoulli); see timoshenko_shear_parameter.
/// 3D: the local frame is x along a→b, y along `principal_axis` (a principal axis of the
/// section), z = x × y. `inertia` is then I_z = ∫y² dA (bending in the x–y plane, as in 2D) and
/// `shear_parameter` its φ_y = 12EI_z/(κGAL²); the fields below it serve the 3D beam only and
/// are ignored in 2D.
struct BeamSection {
  double youngs_modulus;             // E [Pa]
  double area;                       // A [m^2]
  double inertia;                    // I [m^4]; 3D: I_z
  double shear_parameter = 0;        // φ_T [-]; 3D: φ_y = 12EI_z/(κGAL²)
  double inertia_y = 0;              // 3D: I_y = ∫z² dA [m^4] (bending in the x–z plane)
  double torsion_constant = 0;       // 3D: J [m^4] (Saint-Venant; the polar moment for a circle)
  double torsion_shear_modulus = 0;  // 3D: G [Pa] of the torsional stiffness GJ/L
  double shear_parameter_z = 0;      // 3D: φ_z = 12EI_y/(κGAL²) [-] (0: Euler–Bernoulli)
  // 3D: the local y axis, a unit vector ⟂ the bond; zero: any perpendicular, chosen
  // deterministically (right only for sections with I_y = I_z and φ_y = φ_z).
  Vec<3> principal_axis = Vec<3>::Zero();
};

/// φ_T = 12EI/(κ G A L²) of a beam of length L, shear modulus G and shear coefficient κ
/// (5/6 for a rectangular section). 3D: φ_y; φ_z is the same with I = I_y.
double timoshenko_shear_parameter(const BeamSection& section, double length, double shear_modulus,
                                  double shear_coefficient = 5.0 / 6.0);

/// Stiffness (global frame; DOFs u_x, u_y, θ at a then b) of a 2D frame element between
/// nodes a and b. In the local frame (x along a→b), with c = EI/(L³(1+φ)):
///   axial  EA/L·[1 −1; −1 1] on (u_a, u_b);
///   bending c·[12 6L −12 6L; 6L (4+φ)L² −6L (2−φ)L²; −12 −6L 12 −6L; 6L (2−φ)L² −6L (4+φ)L²]
///   on (v_a, θ_a, v_b, θ_b) — the exact static stiffness of an Euler–Bernoulli (φ = 0) or
///   Timoshenko beam (Przemieniecki, Theory of Matrix Structural Analysis, 1968, ch. 5).
/// 3D (DOFs u_x, u_y, u_z, θ_x, θ_y, θ_z at a then b): in the local frame (x, y, z) of
/// BeamSection, the 12×12 of Przemieniecki (1968) ch. 5, four uncoupled parts:
///   axial   EA/L·[1 −1; −1 1] on (u_a, u_b);
///   torsion GJ/L·[1 −1; −1 1] on (θx_a, θx_b);
///   x–y plane: the 2D bending block above with I = I_z, φ = φ_y on (v_a, θz_a, v_b, θz_b);
///   x–z plane: the same with I = I_y, φ = φ_z on (w_a, θy_a, w_b, θy_b) with the signs of the
///     w–θ couplings reversed (θ_y = −dw/dx): c_z·[12 −6L −12 −6L; −6L (4+φ)L² 6L (2−φ)L²;
///     −12 6L 12 6L; −6L (2−φ)L² 6L (4+φ)L²], c_z = EI_y/(L³(1+φ_z)).
/// To the global frame node by node and for u and θ alike: d_local = R d_global with R's rows
/// the unit vectors x, y, z (direction cosines), K = Qᵀ K_local Q, Q = diag(R, R, R, R).
template <int dim>
BondMatrix<dim> frame_beam_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                     const BeamSection& section);

/// One stretch of a piecewise-uniform frame beam, from node a towards node b.
struct BeamSegment {
  double length;                     // [m]
  double youngs_modulus;             // E [Pa]
  double shear_modulus;              // G [Pa]; 0: no shear compliance (Euler–Bernoulli)
  double torsion_shear_modulus = 0;  // 3D: G [Pa] of the torsion (needed with Euler–Bernoulli)
};

/// A zero-length spring inside a beam (an adherence layer where the beam crosses an outline):
/// axial and transverse stiffnesses [N/m] (3D: the transverse one in both directions); the
/// rotation (3D: the twist too) is continuous across it.
struct BeamJoint {
  double axial_stiffness;
  double shear_stiffness;
};

/// What a 3D section adds to a piecewise beam's area, inertia (I_z) and shear coefficient;
/// the meaning of BeamSection's fields of the same names. Unused in 2D.
struct BeamSectionAxes {
  double inertia_y = 0;                    // I_y [m^4]
  double torsion_constant = 0;             // J [m^4]
  Vec<3> principal_axis = Vec<3>::Zero();  // local y; zero: any perpendicular (I_y = I_z)
};

/// Stiffness (global frame, DOF order of frame_beam_stiffness) of a frame beam of one section
/// (area, inertia, shear coefficient κ) made of segments in series, with joints anywhere along
/// it: the exact static stiffness of that beam, from its flexibility as a cantilever clamped at
/// a and loaded by (N, V, M) at b,
///   u = N (Σ ℓ/(EA) + Σ 1/k_a),
///   [v; θ] = [∫(L−x)²/EI + Σ ℓ/(κGA) + Σ 1/k_s, ∫(L−x)/EI; ∫(L−x)/EI, ∫1/EI] [V; M],
/// inverted and carried to both nodes by the rigid-body transfer d = (u_b − u_a,
/// v_b − v_a − θ_a L, θ_b − θ_a). One uniform segment gives frame_beam_stiffness (Timoshenko's
/// φ_T = 12EI/(κGAL²)).
/// 3D (local frame of BeamSection, `axes` giving I_y, J and y): loaded by (N, V_y, V_z, T,
/// M_y, M_z) at b, the x–y plane is the 2D [v; θ_z] block with I_z = inertia; the x–z plane is
/// the same with I_y and the couplings reversed, [w; θ_y] = [f_ww, −f_wθ; −f_wθ, f_θθ][V_z; M_y];
/// the twist θ_x = T Σ ℓ/(G J) (G the segment's torsion_shear_modulus); a joint adds 1/k_s to
/// both transverse directions. The transfer is d = (u_b − u_a, v_b − v_a − θz_a L,
/// w_b − w_a + θy_a L, θ_b − θ_a).
template <int dim>
BondMatrix<dim> piecewise_frame_beam_stiffness(const Vec<dim>& a, const Vec<dim>& b, double area,
                                               double inertia, double shear_coefficient,
                                               const std::vector<BeamSegment>& segments,
                                               const std::vector<BeamJoint>& joints,
                                               const BeamSectionAxes& axes = {});

}  // namespace forcechain::lattice
