#include "lattice/contact_forces.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

namespace forcechain::lattice {

namespace {

struct PairToCollect {
  int i, j;
  int bridge;  // index into lattice.bridge_pairs, or −1 (direct contact)
};

/// Bridges first, then the direct contacts of pairs without a bridge, each pair once (i < j).
template <int dim>
std::vector<PairToCollect> pairs_to_collect(const LatticeGeometry<dim>& lattice) {
  std::map<std::pair<int, int>, int> pairs;  // (i, j) → bridge or −1
  for (std::size_t k = 0; k < lattice.bridge_pairs.size(); ++k) {
    const auto [i, j] = lattice.bridge_pairs[k];
    pairs[{std::min(i, j), std::max(i, j)}] = static_cast<int>(k);
  }
  for (std::size_t bond = 0; bond < lattice.bonds(); ++bond) {
    if (bond >= lattice.bond_is_contact.size() || !lattice.bond_is_contact[bond]) continue;
    const int pi = lattice.node_particle[lattice.bond_nodes[bond][0]];
    const int pj = lattice.node_particle[lattice.bond_nodes[bond][1]];
    if (pi < 0 || pj < 0 || pi == pj) continue;
    pairs.emplace(std::make_pair(std::min(pi, pj), std::max(pi, pj)), -1);  // keeps a bridge
  }
  std::vector<PairToCollect> result;
  for (const auto& [ij, bridge] : pairs) result.push_back({ij.first, ij.second, bridge});
  return result;
}

}  // namespace

template <int dim>
ContactNetwork<dim> lattice_contact_forces(const Packing<dim>& packing,
                                           const LatticeGeometry<dim>& lattice,
                                           const LatticeSolution<dim>& solution) {
  if (solution.bond_force.size() != lattice.bonds())
    throw std::invalid_argument(
        "lattice_contact_forces: " + std::to_string(solution.bond_force.size()) +
        " bond forces for " + std::to_string(lattice.bonds()) + " bonds (postprocess first)");
  const std::size_t nodes = lattice.nodes();

  // Node lists of each particle and each bridge, and the bonds of each node.
  std::vector<std::vector<int>> particle_nodes(packing.size()),
      bridge_nodes(lattice.bridge_pairs.size());
  std::vector<std::vector<std::size_t>> node_bonds(nodes);
  for (std::size_t a = 0; a < nodes; ++a) {
    const int p = lattice.node_particle[a];
    if (p >= 0 && static_cast<std::size_t>(p) < packing.size())
      particle_nodes[p].push_back(static_cast<int>(a));
    const int k = a < lattice.node_bridge.size() ? lattice.node_bridge[a] : -1;
    if (k >= 0 && lattice.node_phase[a] == NodePhase::matrix)
      bridge_nodes.at(k).push_back(static_cast<int>(a));
  }
  for (std::size_t bond = 0; bond < lattice.bonds(); ++bond)
    for (int node : lattice.bond_nodes[bond]) node_bonds[node].push_back(bond);

  ContactNetwork<dim> network;
  network.method = "lem";
  for (const PairToCollect& pair : pairs_to_collect(lattice)) {
    const Vec<dim> branch = packing.center.at(pair.j) - packing.center.at(pair.i);
    const double distance = branch.norm();
    const Vec<dim> n = branch / distance;
    const Vec<dim> point = packing.center[pair.i] +
                           0.5 * (packing.radius[pair.i] + distance - packing.radius[pair.j]) * n;

    auto in_pair = [&](int node) {
      const int p = lattice.node_particle[node];
      if (p == pair.i || p == pair.j) return true;
      return pair.bridge >= 0 && lattice.node_phase[node] == NodePhase::matrix &&
             static_cast<std::size_t>(node) < lattice.node_bridge.size() &&
             lattice.node_bridge[node] == pair.bridge;
    };
    auto on_i_side = [&](int node) { return (lattice.node_position[node] - point).dot(n) < 0; };

    // Each crossing bond is met once, from its i-side node.
    Vec<dim> force_on_i = Vec<dim>::Zero();
    std::vector<int> members = particle_nodes[pair.i];
    members.insert(members.end(), particle_nodes[pair.j].begin(), particle_nodes[pair.j].end());
    if (pair.bridge >= 0)
      members.insert(members.end(), bridge_nodes[pair.bridge].begin(),
                     bridge_nodes[pair.bridge].end());
    for (int node : members) {
      if (!on_i_side(node)) continue;
      for (std::size_t bond : node_bonds[node]) {
        const auto [a, b] = lattice.bond_nodes[bond];
        const int other = a == node ? b : a;
        if (!in_pair(other) || on_i_side(other)) continue;
        force_on_i += a == node ? solution.bond_force[bond] : Vec<dim>(-solution.bond_force[bond]);
      }
    }
    network.add(pair.i, pair.j, point, n, branch, force_on_i,
                pair.bridge >= 0 ? ContactKind::cementing_bridge : ContactKind::contact);
  }
  return network;
}

template ContactNetwork<2> lattice_contact_forces<2>(const Packing<2>&, const LatticeGeometry<2>&,
                                                     const LatticeSolution<2>&);
template ContactNetwork<3> lattice_contact_forces<3>(const Packing<3>&, const LatticeGeometry<3>&,
                                                     const LatticeSolution<3>&);

}  // namespace forcechain::lattice
