#include "lattice/postprocess.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forcechain::lattice {

namespace {

template <int dim>
constexpr int rotations = LatticeSolution<dim>::rotations;

template <int dim>
void check_sizes(const LatticeGeometry<dim>& lattice, const LatticeSolution<dim>& solution) {
  if (solution.displacement.size() != lattice.nodes() ||
      solution.rotation.size() != lattice.nodes())
    throw std::invalid_argument(
        "postprocess: the solution has " + std::to_string(solution.displacement.size()) +
        " displacements and " + std::to_string(solution.rotation.size()) +
        " rotations for a lattice of " + std::to_string(lattice.nodes()) + " nodes");
}

}  // namespace

template <int dim>
BondVector<dim> bond_displacements(const LatticeGeometry<dim>& lattice,
                                   const LatticeSolution<dim>& solution, std::size_t bond) {
  constexpr int dpn = dofs_per_node<dim>;
  BondVector<dim> u;
  for (int end = 0; end < 2; ++end) {
    const int node = lattice.bond_nodes[bond][end];
    u.template segment<dim>(end * dpn) = solution.displacement[node];
    u.template segment<rotations<dim>>(end * dpn + dim) = solution.rotation[node];
  }
  return u;
}

template <int dim>
BondVector<dim> bond_end_forces(const LatticeGeometry<dim>& lattice, const LemModel& model,
                                const LatticeSolution<dim>& solution, std::size_t bond) {
  return -(bond_stiffness(lattice, bond, model) * bond_displacements(lattice, solution, bond));
}

template <int dim>
Vec<dim> bond_force_point(const LatticeGeometry<dim>& lattice, const LemModel& model,
                          std::size_t bond) {
  if (model.element == BondElement::facet_spring) return lattice.bond_facet_center.at(bond);
  const auto [a, b] = lattice.bond_nodes[bond];
  return 0.5 * (lattice.node_position[a] + lattice.node_position[b]);
}

template <int dim>
void postprocess(const LatticeGeometry<dim>& lattice, const LemModel& model,
                 LatticeSolution<dim>& s) {
  check_sizes(lattice, s);
  constexpr int dpn = dofs_per_node<dim>;
  const std::size_t nodes = lattice.nodes(), bonds = lattice.bonds();
  s.bond_force.assign(bonds, Vec<dim>::Zero());
  s.bond_moment.assign(bonds, LatticeSolution<dim>::Rot::Zero());
  s.node_stress.assign(nodes, Mat<dim>::Zero());
  std::vector<Vec<dim>> node_force(nodes, Vec<dim>::Zero());  // Σ_b f^ab
  s.elastic_energy = 0;

  for (std::size_t bond = 0; bond < bonds; ++bond) {
    const BondVector<dim> u = bond_displacements(lattice, s, bond);
    const BondVector<dim> f = bond_end_forces(lattice, model, s, bond);  // on a, then on b
    s.bond_force[bond] = f.template head<dim>();
    s.bond_moment[bond] = f.template segment<rotations<dim>>(dim);
    s.elastic_energy -= 0.5 * u.dot(f);
    const Vec<dim> point = bond_force_point(lattice, model, bond);
    for (int end = 0; end < 2; ++end) {
      const int node = lattice.bond_nodes[bond][end];
      const Vec<dim> force = f.template segment<dim>(end * dpn);
      s.node_stress[node] += (point - lattice.node_position[node]) * force.transpose();
      node_force[node] += force;
    }
  }

  const double t = dim == 2 ? lattice.thickness : 1.0;
  Mat<dim> weighted = Mat<dim>::Zero();
  double volume = 0;
  for (std::size_t a = 0; a < nodes; ++a) {
    const double V = lattice.node_volume.at(a);
    s.node_stress[a] = V > 0 ? Mat<dim>(s.node_stress[a] / (V * t)) : Mat<dim>::Zero();
    weighted += V * s.node_stress[a];
    volume += V;
  }
  // The macroscopic (Cauchy) stress of the domain: void carries no stress, so the average is over
  // the box, not over the nodes' volume; then it equals the boundary term exactly.
  const double domain = lattice.volume() > 0 ? lattice.volume() : volume;
  s.mean_stress = domain > 0 ? Mat<dim>(weighted / domain) : Mat<dim>::Zero();

  s.reaction_force.clear();
  for (const auto& [name, set] : lattice.boundary_nodes) {
    Vec<dim> reaction = Vec<dim>::Zero();
    for (int node : set) reaction -= node_force.at(node);
    s.reaction_force[name] = reaction;
  }
}

template <int dim>
double bond_normal_force(const LatticeGeometry<dim>& lattice, const LatticeSolution<dim>& solution,
                         std::size_t bond) {
  const auto [a, b] = lattice.bond_nodes[bond];
  const Vec<dim> n = (lattice.node_position[b] - lattice.node_position[a]).normalized();
  return -solution.bond_force.at(bond).dot(n);
}

template <int dim>
std::vector<std::size_t> overstressed_bonds(const LatticeGeometry<dim>& lattice,
                                            const LemModel& model,
                                            const LatticeSolution<dim>& solution) {
  std::vector<std::size_t> result;
  for (std::size_t bond = 0; bond < lattice.bonds(); ++bond) {
    const double strength = bond_phase(lattice, bond, model).strength;
    if (strength > 0 && std::abs(bond_normal_force(lattice, solution, bond)) > strength)
      result.push_back(bond);
  }
  return result;
}

#define FORCECHAIN_INSTANTIATE(dim)                                                                \
  template BondVector<dim> bond_displacements<dim>(const LatticeGeometry<dim>&,                    \
                                                   const LatticeSolution<dim>&, std::size_t);      \
  template BondVector<dim> bond_end_forces<dim>(const LatticeGeometry<dim>&, const LemModel&,      \
                                                const LatticeSolution<dim>&, std::size_t);         \
  template Vec<dim> bond_force_point<dim>(const LatticeGeometry<dim>&, const LemModel&,            \
                                          std::size_t);                                            \
  template void postprocess<dim>(const LatticeGeometry<dim>&, const LemModel&,                     \
                                 LatticeSolution<dim>&);                                           \
  template double bond_normal_force<dim>(const LatticeGeometry<dim>&, const LatticeSolution<dim>&, \
                                         std::size_t);                                             \
  template std::vector<std::size_t> overstressed_bonds<dim>(                                       \
      const LatticeGeometry<dim>&, const LemModel&, const LatticeSolution<dim>&);
FORCECHAIN_INSTANTIATE(2)
FORCECHAIN_INSTANTIATE(3)
#undef FORCECHAIN_INSTANTIATE

}  // namespace forcechain::lattice
