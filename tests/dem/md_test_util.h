#pragma once
// Small fixtures shared by the MD interaction tests (bonds, capillary bridges).
#include "core/vec.h"
#include "dem/materials.h"

namespace forcechain::dem::test_util {

/// One particle material with the linear law's k_n, restitution, friction and density.
inline MaterialTable one_material(double k, double e, double mu, double density) {
  Material material;
  material.normal_stiffness = k;
  material.restitution = e;
  material.friction = mu;
  material.density = density;
  MaterialTable table;
  table.add(material);
  return table;
}

/// A unit direction off the axes.
template <int dim>
Vec<dim> oblique() {
  if constexpr (dim == 2)
    return Vec<2>(0.6, 0.8);
  else
    return Vec<3>(0.48, 0.6, 0.64);
}

}  // namespace forcechain::dem::test_util
