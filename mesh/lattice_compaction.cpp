#include "mesh/lattice_compaction.h"

#include <algorithm>

#include "core/errors.h"
#include "mesh/lattice_builder.h"

namespace forcechain::mesh {

namespace {

template <class T>
void keep_where(std::vector<T>& values, const std::vector<bool>& keep) {
  if (values.size() != keep.size()) return;  // optional arrays that are not filled stay empty
  std::size_t out = 0;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (keep[k]) {
      // Not onto itself: a vector moved onto itself is left empty (a cell's polygon or
      // polyhedron before the first removed node would be lost).
      if (out != k) values[out] = std::move(values[k]);
      ++out;
    }
  values.resize(out);
}

}  // namespace

template <int dim>
CompactionCounts compact_lattice(LatticeGeometry<dim>& lattice,
                                 const std::vector<bool>& keep_node_in, std::vector<bool> keep_bond,
                                 bool keep_isolated) {
  const std::size_t n_nodes = lattice.nodes(), n_bonds = lattice.bonds();
  if (keep_node_in.size() != n_nodes)
    throw std::logic_error("compact_lattice: keep_node has the wrong size");
  if (keep_bond.empty()) keep_bond.assign(n_bonds, true);
  if (keep_bond.size() != n_bonds)
    throw std::logic_error("compact_lattice: keep_bond has the wrong size");

  std::vector<bool> keep_node = keep_node_in;
  std::vector<bool> has_bond(n_nodes, false);
  for (std::size_t k = 0; k < n_bonds; ++k) {
    const auto& [a, b] = lattice.bond_nodes[k];
    keep_bond[k] = keep_bond[k] && keep_node[std::size_t(a)] && keep_node[std::size_t(b)];
    if (keep_bond[k]) has_bond[std::size_t(a)] = has_bond[std::size_t(b)] = true;
  }
  if (!keep_isolated)
    for (std::size_t n = 0; n < n_nodes; ++n) keep_node[n] = keep_node[n] && has_bond[n];

  std::vector<int> new_index(n_nodes, -1);
  int next = 0;
  for (std::size_t n = 0; n < n_nodes; ++n)
    if (keep_node[n]) new_index[n] = next++;

  CompactionCounts counts;
  counts.removed_nodes = n_nodes - std::size_t(next);
  counts.removed_bonds = std::size_t(std::count(keep_bond.begin(), keep_bond.end(), false));

  keep_where(lattice.node_position, keep_node);
  keep_where(lattice.node_phase, keep_node);
  keep_where(lattice.node_particle, keep_node);
  keep_where(lattice.node_volume, keep_node);
  keep_where(lattice.node_cell, keep_node);
  keep_where(lattice.node_cell_faces, keep_node);  // cell_vertices stay: faces index into them
  keep_where(lattice.node_bridge, keep_node);

  keep_where(lattice.bond_nodes, keep_bond);
  for (auto& [a, b] : lattice.bond_nodes) {
    a = new_index[std::size_t(a)];
    b = new_index[std::size_t(b)];
  }
  keep_where(lattice.bond_kind, keep_bond);
  {
    std::vector<bool>& flags = lattice.bond_is_contact;  // vector<bool>: no move of references
    if (flags.size() == keep_bond.size()) {
      std::vector<bool> kept;
      kept.reserve(flags.size());
      for (std::size_t k = 0; k < flags.size(); ++k)
        if (keep_bond[k]) kept.push_back(flags[k]);
      flags.swap(kept);
    }
  }
  keep_where(lattice.bond_length, keep_bond);
  keep_where(lattice.bond_area, keep_bond);
  keep_where(lattice.bond_facet_center, keep_bond);
  keep_where(lattice.bond_facet_inertia, keep_bond);
  keep_where(lattice.bond_facet_second_moment, keep_bond);
  keep_where(lattice.bond_particle_length, keep_bond);

  for (auto& [name, set] : lattice.boundary_nodes) {
    std::vector<int> kept;
    kept.reserve(set.size());
    for (int n : set)
      if (new_index[std::size_t(n)] >= 0) kept.push_back(new_index[std::size_t(n)]);
    set.swap(kept);
  }
  auto corner = lattice.boundary_nodes.find("corner");
  auto bottom = lattice.boundary_nodes.find("bottom");
  if (corner != lattice.boundary_nodes.end() && bottom != lattice.boundary_nodes.end()) {
    corner->second.clear();
    if (!bottom->second.empty()) corner->second.push_back(corner_node(lattice, bottom->second));
  }
  return counts;
}

template CompactionCounts compact_lattice<2>(LatticeGeometry<2>&, const std::vector<bool>&,
                                             std::vector<bool>, bool);
template CompactionCounts compact_lattice<3>(LatticeGeometry<3>&, const std::vector<bool>&,
                                             std::vector<bool>, bool);

}  // namespace forcechain::mesh
