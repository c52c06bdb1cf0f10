#pragma once
// The random lattice of a box as the lattice tests build it (2D and 3D).
#include <cstddef>
#include <cstdint>

#include "mesh/lattice_builder.h"

namespace forcechain::mesh::testing {

/// The box [lo, hi] (not periodic).
template <int dim>
Box<dim> make_box(const Vec<dim>& lo, const Vec<dim>& hi) {
  Box<dim> box;
  box.min = lo;
  box.max = hi;
  return box;
}

template <int dim>
LatticeGeometry<dim> random_lattice(const Box<dim>& box, double spacing, std::uint64_t seed = 1,
                                    std::size_t failures = 2000) {
  LatticeParameters p;
  p.type = LatticeType::random;
  p.spacing = spacing;
  p.max_consecutive_failures = failures;
  RandomStream random(seed, "lattice");
  return build_lattice(box, p, random);
}

}  // namespace forcechain::mesh::testing
