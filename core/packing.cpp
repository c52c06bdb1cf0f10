#include "core/packing.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"

namespace forcechain {

template <int dim>
double Packing<dim>::solid_volume() const {
  double v = 0;
  for (double r : radius) v += ball_volume<dim>(r);
  return v;
}

template <int dim>
double Packing<dim>::solid_fraction() const {
  return solid_volume() / box.volume();
}

template <int dim>
double Packing<dim>::min_radius() const {
  return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
}

template <int dim>
double Packing<dim>::max_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

namespace {

// Uniform cell grid with cells at least as large as the largest interaction distance, so
// each pair is found in the 3^dim neighbourhood of a cell. Non-periodic axes span the
// centres' range; periodic axes tile the box and wrap, and the gap there is that of the
// nearest image (the pair's branch vector is the nearest-image c_j − c_i; with a periodic
// extent below 2·(2 r_max + max_gap) only the nearest image of a pair is reported).
template <int dim>
struct CellGrid {
  Vec<dim> origin;
  Vec<dim> width;
  std::array<long, dim> n;
  std::array<bool, dim> periodic{};
  std::unordered_map<long, std::vector<int>> cells;

  long key(const std::array<long, dim>& c) const {
    long k = 0;
    for (int d = dim - 1; d >= 0; --d) k = k * (n[d] + 2) + (c[d] + 1);
    return k;
  }
  std::array<long, dim> coords(const Vec<dim>& x) const {
    std::array<long, dim> c;
    for (int d = 0; d < dim; ++d) {
      const long k = static_cast<long>(std::floor((x[d] - origin[d]) / width[d]));
      c[d] = periodic[d] ? ((k % n[d]) + n[d]) % n[d] : std::clamp<long>(k, 0, n[d] - 1);
    }
    return c;
  }
  // The distinct neighbour coordinates of c along axis d (fewer than 3 when a periodic
  // axis has fewer than 3 cells).
  std::vector<long> neighbours(const std::array<long, dim>& c, int d) const {
    std::vector<long> out;
    for (long o = -1; o <= 1; ++o) {
      long k = c[d] + o;
      if (periodic[d]) k = ((k % n[d]) + n[d]) % n[d];
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    }
    return out;
  }
};

}  // namespace

template <int dim>
std::vector<ParticlePair> near_pairs(const Packing<dim>& packing, double max_gap) {
  std::vector<ParticlePair> pairs;
  const std::size_t np = packing.size();
  if (np < 2) return pairs;
  Vec<dim> lo = packing.center[0], hi = packing.center[0];
  for (const auto& c : packing.center) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  CellGrid<dim> grid;
  const double cell = std::max(2 * packing.max_radius() + std::max(max_gap, 0.0), 1e-300);
  const Vec<dim> length = packing.box.extent();
  for (int d = 0; d < dim; ++d) {
    grid.periodic[d] = packing.box.periodic[d];
    if (grid.periodic[d]) {
      grid.origin[d] = packing.box.min[d];
      grid.n[d] = std::max<long>(1, static_cast<long>(std::floor(length[d] / cell)));
      grid.width[d] = length[d] / grid.n[d];
    } else {
      grid.origin[d] = lo[d];
      grid.width[d] = cell;
      grid.n[d] = std::max<long>(1, static_cast<long>(std::ceil((hi[d] - lo[d]) / cell)) + 1);
    }
  }
  for (std::size_t i = 0; i < np; ++i)
    grid.cells[grid.key(grid.coords(packing.center[i]))].push_back(int(i));

  for (std::size_t i = 0; i < np; ++i) {
    const auto ci = grid.coords(packing.center[i]);
    std::array<std::vector<long>, dim> around;
    for (int d = 0; d < dim; ++d) around[d] = grid.neighbours(ci, d);
    std::array<std::size_t, dim> offset{};
    while (true) {
      std::array<long, dim> c;
      for (int d = 0; d < dim; ++d) c[d] = around[d][offset[d]];
      auto it = grid.cells.find(grid.key(c));
      if (it != grid.cells.end()) {
        for (int j : it->second) {
          if (j <= int(i)) continue;
          Vec<dim> dx = packing.center[j] - packing.center[i];
          for (int d = 0; d < dim; ++d)
            if (grid.periodic[d])
              dx[d] -= length[d] * std::round(dx[d] / length[d]);  // nearest image
          const double gap = dx.norm() - packing.radius[i] - packing.radius[j];
          if (gap <= max_gap) pairs.push_back({int(i), j, gap});
        }
      }
      int d = 0;
      while (d < dim && ++offset[d] >= around[d].size()) offset[d++] = 0;
      if (d == dim) break;
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const ParticlePair& a, const ParticlePair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return pairs;
}

template <int dim>
OverlapReport find_overlaps(const Packing<dim>& packing, double tolerance) {
  OverlapReport report;
  for (const auto& p : near_pairs(packing, 0.0)) {
    const double rel = -p.gap / std::min(packing.radius[p.i], packing.radius[p.j]);
    if (rel <= tolerance) continue;
    ++report.overlapping_pairs;
    if (rel > report.max_relative_overlap) {
      report.max_relative_overlap = rel;
      report.worst_i = p.i;
      report.worst_j = p.j;
    }
  }
  return report;
}

template <int dim>
void validate_packing(const Packing<dim>& packing, const std::string& source) {
  require_input(packing.size() > 0, source + ": the packing has no particles");
  require_input(packing.center.size() == packing.radius.size(),
                source + ": centre and radius counts differ");
  require_input(packing.id.empty() || packing.id.size() == packing.size(),
                source + ": " + std::to_string(packing.id.size()) + " ids for " +
                    std::to_string(packing.size()) + " particles");
  require_input(packing.label.empty() || packing.label.size() == packing.size(),
                source + ": " + std::to_string(packing.label.size()) + " labels for " +
                    std::to_string(packing.size()) + " particles");
  for (std::size_t i = 0; i < packing.size(); ++i) {
    std::ostringstream where;
    where << source << ": particle " << i;
    if (!packing.id.empty()) where << " (id " << packing.id[i] << ")";
    require_input(packing.center[i].allFinite(), where.str() + " has a non-finite centre");
    require_input(std::isfinite(packing.radius[i]) && packing.radius[i] > 0,
                  where.str() + " has radius " + std::to_string(packing.radius[i]) +
                      ", expected a positive number");
    require_input(packing.box.contains(packing.center[i], 1e-12 * packing.box.extent().maxCoeff()),
                  where.str() + " has its centre outside the box");
  }
}

template struct Packing<2>;
template struct Packing<3>;
template std::vector<ParticlePair> near_pairs(const Packing<2>&, double);
template std::vector<ParticlePair> near_pairs(const Packing<3>&, double);
template OverlapReport find_overlaps(const Packing<2>&, double);
template OverlapReport find_overlaps(const Packing<3>&, double);
template void validate_packing(const Packing<2>&, const std::string&);
template void validate_packing(const Packing<3>&, const std::string&);

}  // namespace forcechain
