#pragma once
// From node displacements and rotations to bond forces, node stresses, reactions and energy
// (physics.md §2). Plain Eigen: the solver (lem_solver) calls this after its solve.
#include <vector>

#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "lattice/bond_stiffness.h"
#include "lattice/lem_model.h"

namespace forcechain::lattice {

/// The DOFs of bond `bond` (node a then node b, order of bond_stiffness.h) from the solution.
template <int dim>
BondVector<dim> bond_displacements(const LatticeGeometry<dim>& lattice,
                                   const LatticeSolution<dim>& solution, std::size_t bond);

/// Forces and moments that the bond exerts on its nodes: −K_b u_b (node a, then node b).
template <int dim>
BondVector<dim> bond_end_forces(const LatticeGeometry<dim>& lattice, const LemModel& model,
                                const LatticeSolution<dim>& solution, std::size_t bond);

/// The point where the bond's force crosses the Voronoi facet between its nodes: the facet
/// centroid for facet springs (where the springs sit: physics.md §2), the bond midpoint for
/// beams (a Voronoi facet bisects its bond).
template <int dim>
Vec<dim> bond_force_point(const LatticeGeometry<dim>& lattice, const LemModel& model,
                          std::size_t bond);

/// Fills, from solution.displacement and solution.rotation:
///  - bond_force[b]: force of the bond on its node a (= force of node b on node a), global
///    frame; bond_moment[b]: moment of the bond on node a;
///  - node_stress[a] = (1/(V^a·t)) Σ_b r^ab ⊗ f^ab (3D: 1/V^a), f^ab the force of bond ab on a,
///    r^ab from a to bond_force_point (physics.md §2 says the bond midpoint; for facet springs
///    the facet centroid is the point where the force acts, and it makes the stress of a
///    uniform strain exact node by node on an irregular Voronoi lattice, where the midpoint
///    errs by a few per cent — both give the same volume average). Zero where V^a = 0;
///  - mean_stress = Σ V^a σ^a / |box|: void carries no stress, so this is the macroscopic
///    stress of the domain; it equals (1/(|box| t)) Σ_a x_a ⊗ R^a (R^a the external force on
///    node a), the boundary traction average, whatever fraction of the box is void;
///  - reaction_force[set] = −Σ_{a ∈ set} Σ_b f^ab: the force that the supports (or the loads)
///    exert on the set's nodes, for every set of lattice.boundary_nodes;
///  - elastic_energy = ½ Σ_b u_bᵀ K_b u_b.
template <int dim>
void postprocess(const LatticeGeometry<dim>& lattice, const LemModel& model,
                 LatticeSolution<dim>& solution);

/// Normal force of a bond from solution.bond_force, compression positive: −f·(x_b − x_a)/L.
template <int dim>
double bond_normal_force(const LatticeGeometry<dim>& lattice, const LatticeSolution<dim>& solution,
                         std::size_t bond);

/// Bonds whose |normal force| exceeds their phase's strength (phases with strength 0 are
/// never overstressed), in increasing order. Needs solution.bond_force (postprocess).
template <int dim>
std::vector<std::size_t> overstressed_bonds(const LatticeGeometry<dim>& lattice,
                                            const LemModel& model,
                                            const LatticeSolution<dim>& solution);

}  // namespace forcechain::lattice
