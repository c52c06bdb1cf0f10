#include "coupling/lattice_comparison.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace forcechain::coupling {

template <int dim>
LatticeContinuumComparison<dim> compare_lattice_with_continuum(
    const LatticeGeometry<dim>& lattice, const LatticeSolution<dim>& lem,
    const FemElasticity<dim>& fem, double fem_cell_size,
    const std::vector<Vec<dim>>* evaluation_points) {
  constexpr int vertical = dim - 1;  // the bottom and top faces (lattice and FEM alike)
  std::vector<Vec<dim>> points = evaluation_points ? *evaluation_points : lattice.node_position;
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
  // σ_yy by phase: (value, weight) samples of both methods.
  std::map<std::string, std::array<std::vector<std::pair<double, double>>, 2>> samples;
  for (std::size_t a = 0; a < points.size(); ++a) {
    const double v = lattice.node_volume[a];
    const std::pair<double, double> l{lem.node_stress[a](vertical, vertical), v};
    const std::pair<double, double> f{c.fem_stress[a](vertical, vertical), v};
    const char* own = lattice.node_phase[a] == NodePhase::particle ? "particle" : "matrix";
    for (const char* phase : {"all", own}) {
      samples[phase][0].push_back(l);
      samples[phase][1].push_back(f);
    }
  }
  for (auto& [phase, pair] : samples) {
    PhaseStressComparison s;
    s.nodes = pair[0].size();
    const auto moments = [](const std::vector<std::pair<double, double>>& x, double& mean,
                            double& spread) {
      double w = 0, m = 0, q = 0;
      for (const auto& [value, weight] : x) {
        w += weight;
        m += weight * value;
      }
      mean = m / std::max(w, 1e-300);
      for (const auto& [value, weight] : x) q += weight * (value - mean) * (value - mean);
      spread = std::sqrt(q / std::max(w, 1e-300)) / std::max(std::abs(mean), 1e-300);
    };
    moments(pair[0], s.mean_lem, s.spread_lem);
    moments(pair[1], s.mean_fem, s.spread_fem);
    s.ks_distance = weighted_ks_distance(pair[0], pair[1]);
    c.stress_yy_distribution[phase] = s;
  }
  const auto ratio = [](double d, double n) { return std::sqrt(d / std::max(n, 1e-300)); };
  c.displacement = ratio(du, uu);
  {
    // ‖Δu − ⟨Δu⟩‖: a support at one node sets the rigid translation of each method by the
    // displacement of that node alone, which a random lattice's local fluctuation moves.
    Vec<dim> mean = Vec<dim>::Zero();
    double volume = 0;
    for (std::size_t a = 0; a < points.size(); ++a) {
      mean += lattice.node_volume[a] * (c.fem_displacement[a] - lem.displacement[a]);
      volume += lattice.node_volume[a];
    }
    mean /= std::max(volume, 1e-300);
    double d_free = 0;
    for (std::size_t a = 0; a < points.size(); ++a)
      d_free += lattice.node_volume[a] *
                (c.fem_displacement[a] - lem.displacement[a] - mean).squaredNorm();
    c.displacement_modulo_translation = ratio(d_free, uu);
  }
  c.stress = ratio(dt, tt);
  c.stress_yy = ratio(ds, ss);
  const Mat<dim> mean_fem = fem.mean_stress();
  c.mean_stress = (lem.mean_stress - mean_fem).norm() / std::max(mean_fem.norm(), 1e-300);
  c.mean_stress_yy_fem = mean_fem(vertical, vertical);
  c.mean_stress_yy = (lem.mean_stress(vertical, vertical) - mean_fem(vertical, vertical)) /
                     std::max(std::abs(mean_fem(vertical, vertical)), 1e-300);
  return c;
}

double weighted_ks_distance(std::vector<std::pair<double, double>> a,
                            std::vector<std::pair<double, double>> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double wa = 0, wb = 0;
  for (const auto& x : a) wa += x.second;
  for (const auto& x : b) wb += x.second;
  if (!(wa > 0) || !(wb > 0)) return 0;
  // Walk the merged values; at each distinct value both distribution functions have taken
  // every sample at or below it.
  double fa = 0, fb = 0, distance = 0;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const double x =
        j == b.size() || (i < a.size() && a[i].first <= b[j].first) ? a[i].first : b[j].first;
    while (i < a.size() && a[i].first == x) fa += a[i++].second / wa;
    while (j < b.size() && b[j].first == x) fb += b[j++].second / wb;
    distance = std::max(distance, std::abs(fa - fb));
  }
  return distance;
}

template LatticeContinuumComparison<2> compare_lattice_with_continuum<2>(
    const LatticeGeometry<2>&, const LatticeSolution<2>&, const FemElasticity<2>&, double,
    const std::vector<Vec<2>>*);
template LatticeContinuumComparison<3> compare_lattice_with_continuum<3>(
    const LatticeGeometry<3>&, const LatticeSolution<3>&, const FemElasticity<3>&, double,
    const std::vector<Vec<3>>*);

}  // namespace forcechain::coupling
