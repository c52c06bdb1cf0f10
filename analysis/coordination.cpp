#include "analysis/coordination.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace forcechain::analysis {

template <int dim>
std::vector<bool> active_contacts(const ContactNetwork<dim>& network,
                                  const ActiveContactOptions& options) {
  require_input(options.active_threshold >= 0,
                "analysis: active contact threshold = " + std::to_string(options.active_threshold) +
                    ", expected >= 0 (relative to the mean |f_n|)");
  const std::size_t nc = network.size();
  require_input(network.normal_force.size() == nc,
                "analysis: contact network has " + std::to_string(network.normal_force.size()) +
                    " normal forces for " + std::to_string(nc) + " contacts");
  double mean = 0;
  for (double f : network.normal_force) mean += std::abs(f);
  if (nc > 0) mean /= double(nc);
  const double threshold = options.active_threshold * mean;
  std::vector<bool> active(nc, false);
  if (mean <= 0) return active;
  for (std::size_t c = 0; c < nc; ++c) active[c] = std::abs(network.normal_force[c]) > threshold;
  return active;
}

template <int dim>
Coordination coordination(const ContactNetwork<dim>& network, std::size_t particle_count,
                          const ActiveContactOptions& options) {
  const std::vector<bool> active = active_contacts(network, options);
  const std::size_t np = particle_count;
  for (std::size_t c = 0; c < network.size(); ++c) {
    const auto [i, j] = network.pairs[c];
    require_input(i >= 0 && j >= 0 && std::size_t(i) < np && std::size_t(j) < np && i != j,
                  "analysis: contact " + std::to_string(c) + " joins particles " +
                      std::to_string(i) + " and " + std::to_string(j) +
                      ", expected two different particles in [0, " + std::to_string(np) + ")");
  }

  Coordination z;
  z.particles = np;
  z.active_degree.assign(np, 0);
  // Active adjacency, as contact indices per particle (CSR), for the peeling below.
  std::vector<std::size_t> start(np + 1, 0);
  for (std::size_t c = 0; c < network.size(); ++c) {
    if (!active[c]) continue;
    ++z.active_contacts;
    (network.normal_force[c] > 0 ? z.compressive_contacts : z.tensile_contacts)++;
    for (int p : network.pairs[c]) ++z.active_degree[p];
  }
  for (std::size_t p = 0; p < np; ++p) start[p + 1] = start[p] + z.active_degree[p];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1), incident(start[np]);
  for (std::size_t c = 0; c < network.size(); ++c)
    if (active[c])
      for (int p : network.pairs[c]) incident[fill[p]++] = c;

  // Peeling in rounds: all particles below dim+1 contacts are removed together, then their
  // neighbours that fell below are the next round. O(N + C).
  const int needed = dim + 1;
  std::vector<int> degree = z.active_degree;
  z.rattler.assign(np, false);
  std::vector<int> round;
  for (std::size_t p = 0; p < np; ++p)
    if (degree[p] < needed) {
      z.rattler[p] = true;
      round.push_back(int(p));
    }
  while (!round.empty()) {
    ++z.removal_rounds;
    std::vector<int> next;
    for (int p : round)
      for (std::size_t k = start[p]; k < start[p + 1]; ++k) {
        const auto [i, j] = network.pairs[incident[k]];
        const int other = i == p ? j : i;
        if (z.rattler[other]) continue;
        if (--degree[other] < needed) {
          z.rattler[other] = true;
          next.push_back(other);
        }
      }
    round.swap(next);
  }

  for (std::size_t p = 0; p < np; ++p) z.rattlers += z.rattler[p];
  z.backbone_particles = np - z.rattlers;
  for (std::size_t c = 0; c < network.size(); ++c) {
    const auto [i, j] = network.pairs[c];
    if (!active[c] || z.rattler[i] || z.rattler[j]) continue;
    ++z.backbone_contacts;
    (network.normal_force[c] > 0 ? z.backbone_compressive_contacts : z.backbone_tensile_contacts)++;
  }
  auto per = [](std::size_t contacts, std::size_t particles) {
    return particles > 0 ? 2.0 * double(contacts) / double(particles) : 0.0;
  };
  z.z_all = per(z.active_contacts, np);
  z.z_compressive = per(z.compressive_contacts, np);
  z.z_tensile = per(z.tensile_contacts, np);
  z.z_backbone = per(z.backbone_contacts, z.backbone_particles);
  z.z_backbone_compressive = per(z.backbone_compressive_contacts, z.backbone_particles);
  z.z_backbone_tensile = per(z.backbone_tensile_contacts, z.backbone_particles);
  z.rattler_fraction = np > 0 ? double(z.rattlers) / double(np) : 0.0;
  return z;
}

template std::vector<bool> active_contacts<2>(const ContactNetwork<2>&,
                                              const ActiveContactOptions&);
template std::vector<bool> active_contacts<3>(const ContactNetwork<3>&,
                                              const ActiveContactOptions&);
template Coordination coordination<2>(const ContactNetwork<2>&, std::size_t,
                                      const ActiveContactOptions&);
template Coordination coordination<3>(const ContactNetwork<3>&, std::size_t,
                                      const ActiveContactOptions&);

}  // namespace forcechain::analysis
