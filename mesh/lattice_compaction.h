#pragma once
// Removing nodes and bonds from a lattice while keeping every per-node and per-bond array,
// the boundary sets and node_bridge consistent. The one place where indices are remapped:
// the phase labelling (void nodes) and the floating-piece removal both go through it.
#include <cstddef>
#include <vector>

#include "core/lattice_geometry.h"

namespace forcechain::mesh {

struct CompactionCounts {
  std::size_t removed_nodes = 0;
  std::size_t removed_bonds = 0;
};

/// Keeps bond k iff keep_bond[k] and both its nodes are kept; keeps node n iff keep_node[n]
/// and (unless keep_isolated) it still has a bond afterwards. Order is preserved. Boundary
/// sets lose the removed nodes; "corner" is recomputed as the remaining bottom node nearest
/// the (x min, y min) edge (corner_node, lattice_builder.h). An empty keep_bond keeps every bond.
template <int dim>
CompactionCounts compact_lattice(LatticeGeometry<dim>& lattice, const std::vector<bool>& keep_node,
                                 std::vector<bool> keep_bond = {}, bool keep_isolated = false);

}  // namespace forcechain::mesh
