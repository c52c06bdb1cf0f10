#include "analysis/pressure_phases.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "analysis/coordination.h"
#include "core/errors.h"

namespace forcechain::analysis {

namespace {

using Image = std::vector<long>;  // integer periodic image offset, one per axis

// Union–find (by size, path compression) that also carries each particle's periodic image
// relative to its root: particle x sits at c_x + offset[x]·L in the root's unwrapped frame.
// An edge that closes a cycle with inconsistent images has a non-zero winding: its cluster
// wraps along the axes where the images differ. Hand-written: Boost's disjoint_sets carries
// no offsets, and this is short.
template <int dim>
struct WindingUnionFind {
  std::vector<int> parent;
  std::vector<std::size_t> size;
  std::vector<std::array<long, dim>> offset;  // relative to parent (to root after find)
  std::vector<std::array<bool, dim>> wraps;   // valid at roots

  explicit WindingUnionFind(std::size_t n)
      : parent(n),
        size(n, 1),
        offset(n, std::array<long, dim>{}),
        wraps(n, std::array<bool, dim>{}) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    // Two passes, iterative: find the root, then point every node of the path at it.
    std::vector<int> path;
    while (parent[x] != x) {
      path.push_back(x);
      x = parent[x];
    }
    const int root = x;
    // From the node nearest the root outwards, offsets accumulate to be relative to the root.
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const int node = *it;
      const int up = parent[node];
      if (up != root)
        for (int d = 0; d < dim; ++d) offset[node][d] += offset[up][d];
      parent[node] = root;
    }
    return root;
  }
  // Edge: j's image reached from i is i's image + shift.
  void unite(int i, int j, const std::array<long, dim>& shift) {
    const int ri = find(i), rj = find(j);
    std::array<long, dim> want;  // image of j relative to ri's frame
    for (int d = 0; d < dim; ++d) want[d] = (i == ri ? 0 : offset[i][d]) + shift[d];
    if (ri == rj) {
      for (int d = 0; d < dim; ++d)
        if (want[d] != (j == rj ? 0 : offset[j][d])) wraps[ri][d] = true;
      return;
    }
    // Attach rj to ri so that j ends at `want`: offset[rj] = want − (j relative to rj).
    std::array<long, dim> rel;
    for (int d = 0; d < dim; ++d) rel[d] = want[d] - (j == rj ? 0 : offset[j][d]);
    int child = rj, root = ri;
    if (size[ri] < size[rj]) {  // attach ri under rj instead: the inverse offset
      child = ri;
      root = rj;
      for (int d = 0; d < dim; ++d) rel[d] = -rel[d];
    }
    parent[child] = root;
    offset[child] = rel;
    size[root] += size[child];
    for (int d = 0; d < dim; ++d) wraps[root][d] = wraps[root][d] || wraps[child][d];
  }
};

}  // namespace

template <int dim>
PressurePhases<dim> pressure_phases(const Packing<dim>& packing, const ContactNetwork<dim>& network,
                                    const std::vector<double>& pressure,
                                    const PressurePhaseOptions& options) {
  const std::size_t np = packing.size();
  require_input(pressure.size() == np, "pressure phases: " + std::to_string(pressure.size()) +
                                           " pressures for " + std::to_string(np) + " particles");
  require_input(options.pressure_threshold >= 0, "pressure phases: pressure threshold = " +
                                                     std::to_string(options.pressure_threshold) +
                                                     ", expected >= 0");
  const std::vector<bool> active = active_contacts(network, {options.active_threshold});
  for (std::size_t c = 0; c < network.size(); ++c) {
    const auto [i, j] = network.pairs[c];
    require_input(i >= 0 && j >= 0 && std::size_t(i) < np && std::size_t(j) < np && i != j,
                  "pressure phases: contact " + std::to_string(c) + " joins particles " +
                      std::to_string(i) + " and " + std::to_string(j) +
                      ", expected two different particles in [0, " + std::to_string(np) + ")");
  }

  // Phase of each particle: +1, −1 or 0.
  double mean_abs = 0;
  for (double p : pressure) mean_abs += std::abs(p);
  if (np > 0) mean_abs /= double(np);
  const double threshold = options.pressure_threshold * mean_abs;
  std::vector<int> phase(np, 0);
  PressurePhases<dim> out;
  for (std::size_t p = 0; p < np; ++p) {
    if (mean_abs > 0 && pressure[p] > threshold)
      phase[p] = 1;
    else if (mean_abs > 0 && pressure[p] < -threshold)
      phase[p] = -1;
    else
      ++out.neutral_particles;
  }

  const Vec<dim> length = packing.box.extent();
  WindingUnionFind<dim> uf(np);
  for (std::size_t c = 0; c < network.size(); ++c) {
    if (!active[c]) continue;
    ++out.contacts;
    const auto [i, j] = network.pairs[c];
    if (phase[i] * phase[j] < 0) ++out.interface_contacts;
    if (phase[i] == 0 || phase[i] != phase[j]) continue;
    // The image of j the contact reaches: c_i + branch = c_j + shift·L.
    std::array<long, dim> shift{};
    const Vec<dim> reach = packing.center[i] + network.branch[c] - packing.center[j];
    for (int d = 0; d < dim; ++d)
      if (packing.box.periodic[d] && length[d] > 0) shift[d] = std::lround(reach[d] / length[d]);
    uf.unite(i, j, shift);
  }
  out.interface_fraction =
      out.contacts > 0 ? double(out.interface_contacts) / double(out.contacts) : 0;

  double mean_radius = 0;
  for (double r : packing.radius) mean_radius += r;
  if (np > 0) mean_radius /= double(np);
  const double face = options.face_distance ? *options.face_distance : 0.5 * mean_radius;

  for (int sign : {1, -1}) {
    PhaseClusters<dim>& cl = sign > 0 ? out.positive : out.negative;
    cl.cluster.assign(np, -1);
    // Clusters in order of their lowest particle, then sorted by size (stable).
    std::vector<int> roots, root_index(np, -1);
    for (std::size_t p = 0; p < np; ++p) {
      if (phase[p] != sign) continue;
      ++cl.particles;
      const int r = uf.find(int(p));
      if (root_index[r] < 0) {
        root_index[r] = int(roots.size());
        roots.push_back(r);
      }
    }
    std::vector<std::array<bool, dim>> low(roots.size(), std::array<bool, dim>{}),
        high(roots.size(), std::array<bool, dim>{});
    for (std::size_t p = 0; p < np; ++p) {
      if (phase[p] != sign) continue;
      const int k = root_index[uf.find(int(p))];
      for (int d = 0; d < dim; ++d) {
        if (packing.center[p][d] - packing.radius[p] - packing.box.min[d] <= face) low[k][d] = true;
        if (packing.box.max[d] - packing.center[p][d] - packing.radius[p] <= face)
          high[k][d] = true;
      }
    }
    std::vector<std::size_t> order(roots.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return uf.size[roots[a]] > uf.size[roots[b]];
    });
    std::vector<int> rank(roots.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t c = order[k];
      rank[c] = int(k);
      cl.sizes.push_back(uf.size[roots[c]]);
      std::array<bool, dim> perc{};
      for (int d = 0; d < dim; ++d)
        perc[d] = packing.box.periodic[d] ? uf.wraps[roots[c]][d] : (low[c][d] && high[c][d]);
      cl.percolates.push_back(perc);
    }
    for (std::size_t p = 0; p < np; ++p)
      if (phase[p] == sign) cl.cluster[p] = rank[root_index[uf.find(int(p))]];
    if (!cl.sizes.empty()) {
      cl.largest_percolates = cl.percolates[0];
      cl.largest_fraction = double(cl.sizes[0]) / double(cl.particles);
    }
  }
  return out;
}

template struct PhaseClusters<2>;
template struct PhaseClusters<3>;
template struct PressurePhases<2>;
template struct PressurePhases<3>;
template PressurePhases<2> pressure_phases<2>(const Packing<2>&, const ContactNetwork<2>&,
                                              const std::vector<double>&,
                                              const PressurePhaseOptions&);
template PressurePhases<3> pressure_phases<3>(const Packing<3>&, const ContactNetwork<3>&,
                                              const std::vector<double>&,
                                              const PressurePhaseOptions&);

}  // namespace forcechain::analysis
