#pragma once
// The lattice's effective elastic moduli from patch tests (design.md: coupling/, "lattice
// calibration"; issue 5's homogeneous limit): the contour nodes are displaced as a uniform
// strain, u = ε x (rotations free), one strain state per independent component, and the
// volume-averaged stress — exact for an equilibrated lattice, σ̄ = (1/V) Σ x ⊗ F over the
// contour reactions — gives the apparent stiffness C (kinematic bound for a heterogeneous
// sample). Its isotropic projection gives E and ν: in 2D these are the lattice's in-plane
// ("2D") moduli, which a plane-stress continuum with the same E and ν reproduces exactly.
#include <mpi.h>

#include <vector>

#include "core/lattice_geometry.h"
#include "core/progress.h"
#include "core/timings.h"
#include "lattice/lem_model.h"

namespace forcechain::coupling {

template <int dim>
struct LatticeCalibration {
  static constexpr int components = dim * (dim + 1) / 2;  // Voigt: xx, yy, (zz), xy, (yz, xz)
  // σ̄ = C ε in Voigt form, shear as engineering strain γ = 2ε_ij [Pa].
  Eigen::Matrix<double, components, components> stiffness;
  double youngs_modulus = 0;  // of the isotropic projection [Pa]
  double poisson_ratio = 0;
  double bulk_modulus = 0;   // 2D: λ + μ (in-plane); 3D: λ + 2μ/3 [Pa]
  double shear_modulus = 0;  // μ [Pa]
  // ‖C − C_iso‖/‖C‖ (Frobenius, over the fourth-order tensors): 0 for an isotropic lattice.
  double anisotropy = 0;
  double strain = 0;                    // magnitude of each imposed strain state
  bool contour_rotations_held = false;  // the contour nodes' rotations held at zero
  int iterations = 0;                   // summed over the solves
  double max_relative_residual = 0;
  double seconds = 0;
};

/// Imposes each of the `components` unit strain states (times `strain`) on the nodes of the
/// sets bottom, top, left, right (front, back), hole and rim that the lattice has, and solves
/// with `solver`. The contour's rotations are free, or with `hold_contour_rotations` held at
/// zero (the strain states' rotation): that can only stiffen C (more constraints, Clapeyron:
/// C_II = 2W/(V ε²)), and makes u = ε x exact where θ = 0 is the interior's equilibrium (a
/// centrosymmetric lattice; facet springs with α = 1 on any lattice). Throws as solve_lem
/// (InputError, NumericalError); collective over comm.
template <int dim>
LatticeCalibration<dim> calibrate_lattice(const LatticeGeometry<dim>& lattice,
                                          const lattice::LemModel& model,
                                          const lattice::SolverParameters& solver, MPI_Comm comm,
                                          Timings& timings, const Reporter& reporter,
                                          double strain = 1e-4,
                                          bool hold_contour_rotations = false);

/// E and ν of the isotropic tensor with these bulk (2D: λ + μ; 3D: λ + 2μ/3) and shear moduli.
template <int dim>
void isotropic_moduli(double bulk_modulus, double shear_modulus, double& youngs_modulus,
                      double& poisson_ratio);

}  // namespace forcechain::coupling
