#pragma once
// The one representation of interparticle forces, whatever method made them (design.md).
#include <array>
#include <string>
#include <vector>

#include "core/vec.h"

namespace forcechain {

enum class ContactKind : int {
  contact = 0,
  cohesive_bond = 1,
  capillary_bridge = 2,
  cementing_bridge = 3
};

template <int dim>
struct ContactNetwork {
  std::string method;                      // "lem", "md" or "cd"
  std::vector<std::array<int, 2>> pairs;   // particle indices i, j
  std::vector<Vec<dim>> point;             // contact point [m]
  std::vector<Vec<dim>> normal;            // unit normal from i to j
  std::vector<Vec<dim>> branch;            // c_j − c_i [m]
  std::vector<double> normal_force;        // [N] (per unit thickness in 2D), compressive > 0
  std::vector<Vec<dim>> tangential_force;  // [N], force of j on i, orthogonal to normal
  std::vector<ContactKind> kind;

  std::size_t size() const { return pairs.size(); }
  /// Adds a contact from the total force `force_on_i` that j exerts on i: the normal part
  /// is −force_on_i·n (compression positive), the rest tangential.
  void add(int i, int j, const Vec<dim>& contact_point, const Vec<dim>& unit_normal,
           const Vec<dim>& branch_vector, const Vec<dim>& force_on_i, ContactKind contact_kind);
};

}  // namespace forcechain
