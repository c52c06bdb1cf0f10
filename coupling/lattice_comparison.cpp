#include "coupling/lattice_comparison.h"

#include <algorithm>
#include <cmath>

namespace forcechain::coupling {

template <int dim>
LatticeContinuumComparison<dim> compare_lattice_with_continuum(const LatticeGeometry<dim>& lattice,
                                                               const LatticeSolution<dim>& lem,
                                                               const FemElasticity<dim>& fem,
                                                               double fem_cell_size) {
  constexpr int vertical = 1;  // the bottom and top faces (lattice and FEM alike)
  std::vector<Vec<dim>> points = lattice.node_position;
  const double radius = lattice.disk_radius > 0 ? lattice.disk_radius : lattice.hole_radius;
  if (radius > 0) {
    const Vec<dim> center = 0.5 * (lattice.box.min + lattice.box.max);
    const double inset = fem_cell_size * fem_cell_size / (4 * radius) + 1e-9 * radius;
    for (auto& x : points) {
      const Vec<dim> d = x - center;
      const double r = d.norm();
      if (lattice.disk_radius > 0 && r > radius - inset) x = center + (radius - inset) / r * d;
      if (lattice.hole_radius > 0 && r < radius + inset) x = center + (radius + inset) / r * d;
    }
  }
  LatticeContinuumComparison<dim> c;
  c.fem_displacement = fem.displacement_at(points);
  c.fem_stress = fem.stress_at(points);
  double du = 0, uu = 0, ds = 0, ss = 0, dt = 0, tt = 0;
  for (std::size_t a = 0; a < points.size(); ++a) {
    const double v = lattice.node_volume[a];
    const Vec<dim>& u = c.fem_displacement[a];
    const Mat<dim>& sigma = c.fem_stress[a];
    du += v * (u - lem.displacement[a]).squaredNorm();
    uu += v * u.squaredNorm();
    dt += v * (sigma - lem.node_stress[a]).squaredNorm();
    tt += v * sigma.squaredNorm();
    const double d_yy = sigma(vertical, vertical) - lem.node_stress[a](vertical, vertical);
    ds += v * d_yy * d_yy;
    ss += v * sigma(vertical, vertical) * sigma(vertical, vertical);
  }
  const auto ratio = [](double d, double n) { return std::sqrt(d / std::max(n, 1e-300)); };
  c.displacement = ratio(du, uu);
  c.stress = ratio(dt, tt);
  c.stress_yy = ratio(ds, ss);
  const Mat<dim> mean_fem = fem.mean_stress();
  c.mean_stress = (lem.mean_stress - mean_fem).norm() / std::max(mean_fem.norm(), 1e-300);
  c.mean_stress_yy = (lem.mean_stress(vertical, vertical) - mean_fem(vertical, vertical)) /
                     std::max(std::abs(mean_fem(vertical, vertical)), 1e-300);
  return c;
}

template LatticeContinuumComparison<2> compare_lattice_with_continuum<2>(const LatticeGeometry<2>&,
                                                                         const LatticeSolution<2>&,
                                                                         const FemElasticity<2>&,
                                                                         double);
template LatticeContinuumComparison<3> compare_lattice_with_continuum<3>(const LatticeGeometry<3>&,
                                                                         const LatticeSolution<3>&,
                                                                         const FemElasticity<3>&,
                                                                         double);

}  // namespace forcechain::coupling
