#pragma once
// The lattice against the continuum at the lattice's nodes (issue 5: the homogeneous limit):
// relative L2 differences of displacement and stress, weighted by the nodes' Voronoi volumes,
// and of the mean stresses (the effective-modulus difference at the same boundary data).
#include <map>
#include <string>
#include <vector>

#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "coupling/fem_elasticity.h"

namespace forcechain::coupling {

/// The distributions of σ_yy over a phase's nodes, each node weighted by its Voronoi volume.
struct PhaseStressComparison {
  std::size_t nodes = 0;
  double mean_lem = 0, mean_fem = 0;      // weighted mean σ_yy [Pa]
  double spread_lem = 0, spread_fem = 0;  // weighted standard deviation / |mean|
  double ks_distance = 0;  // sup |F_lem − F_fem| of the two weighted distribution functions
};

template <int dim>
struct LatticeContinuumComparison {
  double displacement = 0;  // ‖u_fem − u_lem‖ / ‖u_fem‖
  // The same less the (volume-weighted) mean of u_fem − u_lem: the fields' difference but for
  // a rigid translation (which a support at a single node fixes by that node's displacement).
  double displacement_modulo_translation = 0;
  double stress = 0;              // ‖σ_fem − σ_lem‖ / ‖σ_fem‖ (Frobenius per node)
  double stress_yy = 0;           // the same for σ_yy
  double mean_stress = 0;         // ‖σ̄_lem − σ̄_fem‖ / ‖σ̄_fem‖
  double mean_stress_yy = 0;      // (σ̄_lem,yy − σ̄_fem,yy) / |σ̄_fem,yy|
  double mean_stress_yy_fem = 0;  // σ̄_fem,yy [Pa]
  // σ_yy's distributions by the nodes' phase: "particle", "matrix" and "all".
  std::map<std::string, PhaseStressComparison> stress_yy_distribution;
  // The continuum's fields at the nodes (for the difference fields of the output).
  std::vector<Vec<dim>> fem_displacement;
  std::vector<Mat<dim>> fem_stress;
};

/// Collective over the FEM's communicator. Nodes on a circle (lattice.hole_radius,
/// disk_radius) are moved radially into the mesh by h²/(4R) first (h: the FEM's cell size),
/// since the mesh's boundary is a polygon (or quadratic) through points of the circle.
/// `evaluation_points`, when given, replace the node positions (one per node: a composite
/// mesh's points in its cells, mesh/composite_mesh.h).
template <int dim>
LatticeContinuumComparison<dim> compare_lattice_with_continuum(
    const LatticeGeometry<dim>& lattice, const LatticeSolution<dim>& lem,
    const FemElasticity<dim>& fem, double fem_cell_size,
    const std::vector<Vec<dim>>* evaluation_points = nullptr);

/// sup_x |F_a(x) − F_b(x)| of two weighted samples' distribution functions (Kolmogorov–
/// Smirnov distance; 0 for equal samples, 1 for disjoint ones).
double weighted_ks_distance(std::vector<std::pair<double, double>> a,
                            std::vector<std::pair<double, double>> b);

}  // namespace forcechain::coupling
