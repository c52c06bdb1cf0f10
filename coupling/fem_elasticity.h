#pragma once
// The continuum cross-check of the lattice (design.md: coupling/, the `fem` stage): small-strain
// isotropic linear elasticity by deal.II 9.4 on a box, a plate with a circular hole or a disk,
// plane strain or plane stress in 2D, Q_k elements on quadrilaterals/hexahedra or P_k on
// triangles/tetrahedra (k = 1, 2), distributed over MPI ranks (a shared triangulation,
// Trilinos matrices, CG + ML smoothed aggregation with the translations as its near
// nullspace). One driver class in the deal.II tutorials' shape: setup, assemble, solve,
// output_results. deal.II stays inside fem_elasticity.cpp.
#include <mpi.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/timings.h"
#include "core/vec.h"

namespace forcechain::coupling {

template <int dim>
using VectorField = std::function<Vec<dim>(const Vec<dim>&)>;

enum class FemCellShape { hypercube, simplex };
enum class FemDomainKind { box, plate_with_hole, disk, given };
enum class PlaneModel { strain, stress };

/// The domain and its mesh. Boundary sets by name:
/// - box: "left", "right" (x), "bottom", "top" (y), "front", "back" (z, 3D);
/// - plate_with_hole (2D, hole centred in the box): the box's four faces and "hole";
/// - disk (2D): "boundary" (also "rim"); with a load arc, "top" and "bottom" are the rim's
///   faces whose centres lie within load_arc of the vertical axis (|x − x_c| ≤ R sin load_arc),
///   and "boundary" is the rest;
/// - given (simplex cells only: a composite mesh of particles and matrix): "left", "right",
///   "bottom", "top" (faces on the box of box_min, box_max) and "surface" (the rest: pores).
struct FemMesh {
  FemDomainKind domain = FemDomainKind::box;
  FemCellShape shape = FemCellShape::hypercube;
  int degree = 1;       // polynomial degree k of Q_k / P_k: 1 or 2
  int refinements = 0;  // global refinements of the coarse mesh below
  // box: cells per axis of the coarse mesh (rectangular cells; simplex: each split into 2 or 6)
  std::array<int, 3> cells = {1, 1, 1};
  Vec<3> box_min = Vec<3>::Zero(), box_max = Vec<3>::Ones();  // box and plate [m]
  double hole_radius = 0;                                     // plate_with_hole [m]
  Vec<3> center = Vec<3>::Zero();                             // disk [m]
  double radius = 1;                                          // disk [m]
  double load_arc = 0;  // disk: half-angle of the "top" and "bottom" faces [rad]; 0: none
  // given: the vertices (first dim coordinates used), the cells' dim + 1 vertex indices
  // (counter-clockwise in 2D) and each cell's material id (a key of FemProblem::materials).
  std::vector<Vec<3>> vertices;
  std::vector<std::array<int, 4>> cells_of_mesh;
  std::vector<int> cell_material;
};

struct FemMaterial {
  double youngs_modulus = 1e9;  // E [Pa]
  double poisson_ratio = 0.25;  // ν
};

/// Prescribed displacement on a boundary set, for the components in `components`.
template <int dim>
struct FemDirichlet {
  std::string boundary;
  std::array<bool, dim> components{};
  VectorField<dim> displacement;  // [m]
};

/// Surface traction t = σ n on a boundary set [Pa]; boundaries without one are free.
template <int dim>
struct FemTraction {
  std::string boundary;
  VectorField<dim> traction;
};

/// One displacement component held at the mesh vertex nearest to `point` (rigid-body modes of
/// a traction-loaded body; the value must be the exact solution's there).
template <int dim>
struct FemPointConstraint {
  Vec<dim> point;
  int component = 0;
  double value = 0;
};

struct FemSolverParameters {
  std::string solver = "cg";  // "cg" (CG + ML AMG) or "direct" (Amesos KLU)
  double tolerance = 1e-10;   // relative residual ‖b − Ku‖/‖b‖
  int max_iterations = 5000;
};

template <int dim>
struct FemProblem {
  FemMesh mesh;
  FemMaterial material;
  // Per material id (FemMesh::cell_material): a heterogeneous body; empty: `material` everywhere.
  std::map<int, FemMaterial> materials;
  // The volume mean_stress() divides by (the box of a porous sample); 0: the mesh's.
  double mean_stress_volume = 0;
  PlaneModel plane = PlaneModel::strain;  // 2D only
  double thickness = 1;                   // 2D [m]: reactions and energy per this thickness
  std::vector<FemDirichlet<dim>> dirichlet;
  std::vector<FemTraction<dim>> traction;
  std::vector<FemPointConstraint<dim>> point_constraints;
  VectorField<dim> body_force;  // [N/m³]; empty: none
  FemSolverParameters solver;
};

/// What a solve reports (rank-independent; the same on every rank).
struct FemReport {
  long long dofs = 0, cells = 0;
  int iterations = 0;
  double relative_residual = 0;  // true ‖b − Ku‖/‖b‖ after the solve
  bool converged = false;
  double elastic_energy = 0;  // ½ ∫ σ:ε dV (times thickness in 2D) [J]
  std::string solver_description;
};

/// Thrown when the solve does not reach its tolerance (exit 3 in the app); carries the figures.
struct FemSolveFailure : NumericalError {
  using NumericalError::NumericalError;
};

template <int dim>
class FemElasticity {
 public:
  /// Validates the problem (InputError naming what is wrong: degree, refinements, material,
  /// an unknown boundary name, a domain not available in this dimension).
  FemElasticity(const FemProblem<dim>& problem, MPI_Comm comm = MPI_COMM_WORLD);
  ~FemElasticity();
  FemElasticity(const FemElasticity&) = delete;
  FemElasticity& operator=(const FemElasticity&) = delete;

  /// setup → assemble → solve; timings as "fem.setup", "fem.assemble", "fem.solve". Throws
  /// FemSolveFailure when CG does not converge.
  const FemReport& run(Timings& timings);
  const FemReport& report() const;

  /// Displacement and stress at points of the domain (collective; every rank gets all).
  /// Stress: gradients averaged over the cells sharing the point; with per-cell materials,
  /// the stress of one cell holding the point. Points outside: InputError.
  std::vector<Vec<dim>> displacement_at(const std::vector<Vec<dim>>& points) const;
  std::vector<Mat<dim>> stress_at(const std::vector<Vec<dim>>& points) const;

  /// ‖u − u_exact‖_L2 and ‖σ − σ_exact‖_L2 over the domain (quadrature of degree + 3).
  double displacement_l2_error(const VectorField<dim>& exact) const;
  /// (1/V) ∫ σ dV over the domain [Pa].
  Mat<dim> mean_stress() const;
  double stress_l2_error(const std::function<Mat<dim>(const Vec<dim>&)>& exact) const;

  /// fem.vtu (displacement, stress, von Mises, material id), written atomically by rank 0's
  /// rename after a collective write.
  void output_results(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Plane-strain/plane-stress/3D isotropic stress of a strain: σ = λ tr(ε) I + 2 μ ε, with
/// plane stress through λ* = 2λμ/(λ + 2μ).
template <int dim>
Mat<dim> isotropic_stress(const Mat<dim>& strain, const FemMaterial& material, PlaneModel plane);

}  // namespace forcechain::coupling
