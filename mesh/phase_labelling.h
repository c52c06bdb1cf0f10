#pragma once
// Phases of a lattice in a packing and cementing bridges (physics.md §2 "Phases and
// labelling", "Cementing matrix"), and the detection of floating pieces (design.md
// "Numerical rules"), written once for disks and spheres over the geometry of
// mesh/phase_geometry.h. No CGAL here.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/lattice_geometry.h"
#include "core/packing.h"
#include "mesh/lattice_compaction.h"
#include "mesh/phase_geometry.h"

namespace forcechain::mesh {

struct LabellingParameters {
  double matrix_volume_fraction = 0;  // target ρ^m (matrix volume / box volume)
  // Pairs whose gap is below ratio·min(d_i, d_j) are eligible neighbours (overlaps included).
  double bridge_max_gap_ratio = 0.1;
  // If true: every non-particle node that a bridge can reach becomes matrix (pore filling);
  // matrix_volume_fraction is then ignored and ρ^m = pore_fraction_available.
  bool fill_pores = false;
  double tolerance = 1e-3;  // relative, on ρ^m
  // Largest half-width of a bridge relative to min(R_i, R_j). At w = 1 the bridge is as wide
  // as the smaller particle: wider "bridges" would reach round the particles' sides into the
  // neighbouring pores. This bounds pore_fraction_available.
  double max_width_factor = 1;
  // ≥ 0: the bridges' width factor w, taken as given instead of searched for on the lattice's
  // cells (a 2D lattice built conforming to the bridges of layout_bridges; in 3D, where there
  // is no conforming lattice, simply the bridges at that w); ρ^m is then reported, not imposed.
  double given_width_factor = -1;
};

struct LabellingReport {
  double target_matrix_volume_fraction = 0;
  double matrix_volume_fraction = 0;   // Σ V(matrix nodes)/box volume, after the removals
  double pore_fraction_available = 0;  // the most matrix that bridges can place (w = max)
  double width_factor = 0;             // w
  // (Σ V of particle nodes − Σ exact particle∩box volume)/exact (areas in 2D; overlaps counted
  // twice in the exact sum).
  double particle_volume_error = 0;
  std::size_t bridges = 0;  // pairs whose bridge holds at least one matrix node
  std::size_t particle_nodes = 0, matrix_nodes = 0;
  std::size_t removed_nodes = 0, removed_bonds = 0;
  std::size_t contact_bonds = 0;
};

/// Labels every node (particle i if |x − c_i| < r_i — the smallest power distance wins where
/// particles overlap —, else matrix if in a bridge, else void) of a 2D or 3D lattice, classifies
/// the bonds (same particle → particle; matrix–matrix → matrix; particle–matrix → interface;
/// particles i ≠ j → interface with bond_is_contact), measures each bond's length inside its end
/// nodes' particles (bond_particle_length), removes the bonds that touch a void node and then the
/// nodes left with no bond. Bridges join the pairs of the regular (weight r²) triangulation of
/// the centres whose gap is below bridge_max_gap_ratio·min(d_i, d_j) (bridge_candidate_pairs);
/// the bridge of (i, j) is {0 ≤ s ≤ |c_j − c_i|, distance to the axis ≤ w·min(r_i, r_j)}
/// outside both particles (a rectangle in 2D, a cylinder in 3D: BridgeAxis), with
/// one w for all pairs chosen so that ρ^m reaches its target within `tolerance`, or the
/// given_width_factor. Fills bridge_pairs (the bridges that hold matrix; all of them with a
/// given width factor), node_bridge and bridge_width_factor.
/// particle_volume_error is against ball_box_intersection_volume. Throws InputError if the
/// target exceeds pore_fraction_available or cannot be resolved on this lattice.
template <int dim>
LabellingReport label_phases(LatticeGeometry<dim>& lattice, const Packing<dim>& packing,
                             const LabellingParameters& parameters);

struct BridgeLayout {
  std::vector<std::array<int, 2>> pairs;  // bridge_candidate_pairs
  double width_factor = 0;                // w
  double matrix_volume_fraction = 0;      // of the bridges at w, outside the particles
  double pore_fraction_available = 0;     // at the largest w
};

/// The bridges of label_phases on the exact geometry instead of a lattice's cells (2D): the one w
/// at which the bridges' area outside the particles (SolidDomain::area, rows of height `row`)
/// is ρ^m of the box, by bisection to `tolerance` of ρ^m; the largest w if the pores are
/// filled. Throws InputError as label_phases does for a target beyond the pore fraction.
BridgeLayout layout_bridges(const Packing<2>& packing, const Box<2>& box,
                            const LabellingParameters& parameters, double row);

template <int dim>
struct ConnectivityReport {
  std::size_t clusters = 0;  // connected components of the bond graph (isolated nodes count)
  std::size_t floating_clusters = 0;  // clusters without a node of the anchored sets
  std::size_t floating_nodes = 0;
  std::vector<int> node_cluster;  // cluster index per node
  std::vector<bool> node_is_floating;
};

/// Connected components of the bond graph; a component is floating if it holds no node of
/// the named boundary sets (e.g. the Dirichlet sets {"bottom"}). An unknown set name is an
/// InputError.
template <int dim>
ConnectivityReport<dim> find_floating_pieces(const LatticeGeometry<dim>& lattice,
                                             const std::vector<std::string>& anchored_sets);

/// Moves the "corner" node (the default loading's horizontal and rotational support) to the
/// bottom node nearest the (x min, y min) edge (corner_node) among those whose piece of the bond
/// graph reaches the "top" set, if the corner there now lies in a piece that does not: a cap of
/// a particle cut by the box's edge and bonded to nothing else, or a particle without a bridge
/// at a low ρ^m. Anchored there, every piece that carries the load would float. Returns whether
/// it moved the corner; a no-op without the bottom, top and corner sets or without a piece from
/// bottom to top.
template <int dim>
bool anchor_corner_in_loaded_piece(LatticeGeometry<dim>& lattice);

/// Removes the floating nodes and their bonds (compact_lattice).
template <int dim>
CompactionCounts remove_floating_pieces(LatticeGeometry<dim>& lattice,
                                        const ConnectivityReport<dim>& report);

}  // namespace forcechain::mesh
