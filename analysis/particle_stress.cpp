#include "analysis/particle_stress.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"

namespace forcechain::analysis {

namespace {

constexpr double pi = 3.14159265358979323846;

template <int dim>
double box_volume(const Packing<dim>& packing, double thickness) {
  return packing.box.volume() * (dim == 2 ? thickness : 1.0);
}

}  // namespace

template <int dim>
ParticleStresses<dim> particle_stresses(const Packing<dim>& packing,
                                        const ContactNetwork<dim>& network,
                                        const ParticleStressOptions& options) {
  const std::size_t np = packing.size();
  const std::size_t nc = network.size();
  require_input(network.point.size() == nc && network.branch.size() == nc &&
                    network.normal.size() == nc && network.normal_force.size() == nc &&
                    network.tangential_force.size() == nc,
                "particle stress: contact network arrays differ in length from its " +
                    std::to_string(nc) + " pairs");
  require_input(packing.radius.size() == np, "particle stress: packing has " +
                                                 std::to_string(packing.radius.size()) +
                                                 " radii for " + std::to_string(np) + " centres");
  ParticleStresses<dim> out;
  out.thickness = dim == 2 ? options.thickness : 1.0;
  require_input(
      out.thickness > 0 && std::isfinite(out.thickness),
      "particle stress: thickness = " + std::to_string(options.thickness) + ", expected > 0");
  out.solid_fraction = options.solid_fraction ? *options.solid_fraction : packing.solid_fraction();
  require_input(out.solid_fraction > 0 && out.solid_fraction <= 1,
                "particle stress: solid fraction = " + std::to_string(out.solid_fraction) +
                    ", expected in (0, 1]");

  out.stress.assign(np, Mat<dim>::Zero());
  out.contacts.assign(np, 0);
  const Vec<dim> length = packing.box.extent();
  for (std::size_t c = 0; c < nc; ++c) {
    const auto [i, j] = network.pairs[c];
    require_input(i >= 0 && j >= 0 && std::size_t(i) < np && std::size_t(j) < np && i != j,
                  "particle stress: contact " + std::to_string(c) + " joins particles " +
                      std::to_string(i) + " and " + std::to_string(j) +
                      ", expected two different particles in [0, " + std::to_string(np) + ")");
    const Vec<dim>& n = network.normal[c];
    const Vec<dim> force_on_i = -network.normal_force[c] * n + network.tangential_force[c];
    Vec<dim> r_i = network.point[c] - packing.center[i];
    for (int d = 0; d < dim; ++d)
      if (packing.box.periodic[d]) r_i[d] -= length[d] * std::round(r_i[d] / length[d]);
    const Vec<dim> r_j = r_i - network.branch[c];
    out.stress[i] += force_on_i * r_i.transpose();
    out.stress[j] -= force_on_i * r_j.transpose();
    ++out.contacts[i];
    ++out.contacts[j];
  }

  out.free_volume.resize(np);
  out.pressure.resize(np);
  out.mean_stress.resize(np);
  for (std::size_t p = 0; p < np; ++p) {
    const double d = 2 * packing.radius[p];
    // Free volume (physics.md §6): the particle's share of the whole volume.
    out.free_volume[p] = dim == 2 ? pi * d * d * out.thickness / (4 * out.solid_fraction)
                                  : pi * d * d * d / (6 * out.solid_fraction);
    out.stress[p] /= out.free_volume[p];
    out.mean_stress[p] = out.stress[p].trace() / dim;
    out.pressure[p] = -out.mean_stress[p];
  }
  return out;
}

template <int dim>
Mat<dim> volume_weighted_stress(const Packing<dim>& packing, const ParticleStresses<dim>& stresses,
                                const std::vector<bool>& include, std::optional<double> volume) {
  const std::size_t np = stresses.stress.size();
  require_input(include.empty() || include.size() == np,
                "particle stress: include mask has " + std::to_string(include.size()) +
                    " entries for " + std::to_string(np) + " particles");
  const double v = volume ? *volume : box_volume(packing, stresses.thickness);
  require_input(v > 0 && std::isfinite(v),
                "particle stress: volume = " + std::to_string(v) + ", expected > 0");
  Mat<dim> sum = Mat<dim>::Zero();
  for (std::size_t p = 0; p < np; ++p)
    if (include.empty() || include[p]) sum += stresses.free_volume[p] * stresses.stress[p];
  return sum / v;
}

template <int dim>
StressComparison<dim> compare_with_macroscopic_stress(const Packing<dim>& packing,
                                                      const ParticleStresses<dim>& stresses,
                                                      const Mat<dim>& macroscopic,
                                                      const std::vector<bool>& include,
                                                      std::optional<double> volume) {
  StressComparison<dim> out;
  out.volume = volume ? *volume : box_volume(packing, stresses.thickness);
  out.volume_weighted = volume_weighted_stress(packing, stresses, include, out.volume);
  out.macroscopic = macroscopic;
  const double diff = (out.volume_weighted - macroscopic).norm();
  const double ref = macroscopic.norm();
  out.relative_difference =
      ref > 0 ? diff / ref : (diff > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  return out;
}

#define FORCECHAIN_INSTANTIATE(D)                                                                \
  template struct ParticleStresses<D>;                                                           \
  template struct StressComparison<D>;                                                           \
  template ParticleStresses<D> particle_stresses<D>(const Packing<D>&, const ContactNetwork<D>&, \
                                                    const ParticleStressOptions&);               \
  template Mat<D> volume_weighted_stress<D>(const Packing<D>&, const ParticleStresses<D>&,       \
                                            const std::vector<bool>&, std::optional<double>);    \
  template StressComparison<D> compare_with_macroscopic_stress<D>(                               \
      const Packing<D>&, const ParticleStresses<D>&, const Mat<D>&, const std::vector<bool>&,    \
      std::optional<double>);
FORCECHAIN_INSTANTIATE(2)
FORCECHAIN_INSTANTIATE(3)
#undef FORCECHAIN_INSTANTIATE

}  // namespace forcechain::analysis
