#include "dem/neighbour_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "dem/md_interaction.h"

// Hand-written on purpose: none of the listed libraries has a Verlet list for a periodic,
// sheared cell (CGAL's spatial searching answers one query at a time from a kd-tree, with
// no images and no skin). The level scheme follows the RSA grid of core/packing_generation.cpp,
// which is incremental (insert one, query one) and lives in that file; this one is built in
// one pass by counting sort, which is what a list rebuilt every few dozen steps needs.

namespace forcechain::dem {

namespace {

long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

template <int dim>
struct Level {
  double size = 0;  // largest s = 2r + skin of its particles
  double max_radius = 0;
  Vec<dim> origin, width;          // cell k spans origin + [k, k+1)·width per axis
  std::array<long, dim> n{};       // cells per axis
  std::array<long, dim> stride{};  // row-major strides
  std::vector<int> cell_start;     // CSR over cells into the arrays below
  std::vector<int> particle;       // particle indices, sorted by cell, then index
  std::vector<Vec<dim>> position;  // wrapped positions, same order
  std::vector<double> radius;

  long cell_coordinate(double x, int d) const {
    const double k = std::floor((x - origin[d]) / width[d]);
    return static_cast<long>(std::clamp(k, 0.0, static_cast<double>(n[d] - 1)));
  }
};

template <int dim>
void check_inputs(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
                  const Box<dim>& box, double skin, double offset) {
  const std::string who = "neighbour search";
  require_input(std::isfinite(skin) && skin >= 0,
                who + ": skin " + std::to_string(skin) + ", expected a finite value ≥ 0");
  require_input(positions.size() == radii.size(), who + ": " + std::to_string(positions.size()) +
                                                      " positions for " +
                                                      std::to_string(radii.size()) + " radii");
  require_input(positions.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()),
                who + ": too many particles for int indices");
  require_input(std::isfinite(offset), who + ": non-finite Lees–Edwards offset");
  require_input(
      offset == 0 || (box.periodic[0] && box.periodic[1]),
      who + ": Lees–Edwards offset " + std::to_string(offset) + " needs periodic x and y axes");
  double r_max = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    require_input(positions[i].allFinite(),
                  who + ": particle " + std::to_string(i) + " has a non-finite position");
    require_input(std::isfinite(radii[i]) && radii[i] > 0,
                  who + ": particle " + std::to_string(i) + " has radius " +
                      std::to_string(radii[i]) + ", expected a positive number");
    r_max = std::max(r_max, radii[i]);
  }
  for (int d = 0; d < dim; ++d) {
    if (!box.periodic[d]) continue;
    const double length = box.extent()[d];
    // Two images of one particle are at least min periodic extent apart (also with the
    // Lees–Edwards slide, whose lattice vectors with n_y ≠ 0 are longer than L_y), so at
    // most one is within 2 r_max + skin.
    require_input(std::isfinite(length) && length >= 2 * (2 * r_max + skin),
                  who + ": periodic extent " + std::to_string(length) + " along axis " +
                      std::to_string(d) +
                      " is below 2·(2 r_max + skin) = " + std::to_string(2 * (2 * r_max + skin)));
  }
}

}  // namespace

template <int dim>
NeighbourList<dim>::NeighbourList(const Parameters& parameters) : parameters_(parameters) {
  require_input(std::isfinite(parameters.skin) && parameters.skin >= 0,
                "neighbour search: skin " + std::to_string(parameters.skin) +
                    ", expected a finite value ≥ 0");
}

template <int dim>
void NeighbourList<dim>::build(const std::vector<Vec<dim>>& positions,
                               const std::vector<double>& radii, const Box<dim>& box,
                               double offset) {
  const double skin = parameters_.skin;
  check_inputs(positions, radii, box, skin, offset);
  const int np = static_cast<int>(positions.size());
  const Vec<dim> length = box.extent();

  // Positions in the closed box on periodic axes: wrapped = c + image_shift(wrap). The y
  // wrap first, since it slides x by the Lees–Edwards offset.
  std::vector<Vec<dim>> wrapped(positions);
  std::vector<std::array<int, dim>> wrap(np);
  std::array<int, dim> max_wrap{};
  for (int i = 0; i < np; ++i) {
    Vec<dim>& x = wrapped[i];
    wrap[i].fill(0);
    for (int d = dim - 1; d >= 0; --d) {
      if (!box.periodic[d] || (x[d] >= box.min[d] && x[d] <= box.max[d])) continue;
      const double k = std::floor((x[d] - box.min[d]) / length[d]);
      x[d] -= k * length[d];
      if (d == 1) x[0] -= k * offset;
      wrap[i][d] = -static_cast<int>(k);
    }
    for (int d = 0; d < dim; ++d) max_wrap[d] = std::max(max_wrap[d], std::abs(wrap[i][d]));
  }

  // Levels by interaction size s = 2r + skin, one per factor 2 from s_min.
  double s_min = std::numeric_limits<double>::infinity(), s_max = 0;
  for (int i = 0; i < np; ++i) {
    s_min = std::min(s_min, 2 * radii[i] + skin);
    s_max = std::max(s_max, 2 * radii[i] + skin);
  }
  int levels = 1;
  if (np > 0)
    while (s_min * std::ldexp(1.0, levels - 1) < s_max * (1 - 1e-12)) ++levels;
  std::vector<Level<dim>> grid(levels);
  std::vector<int> level_of(np);
  for (int i = 0; i < np; ++i) {
    const double s = 2 * radii[i] + skin;
    int l = 0;
    while (l + 1 < levels && s > s_min * std::ldexp(1.0, l) * (1 + 1e-12)) ++l;
    level_of[i] = l;
    grid[l].size = std::max(grid[l].size, s);
    grid[l].max_radius = std::max(grid[l].max_radius, radii[i]);
  }
  std::vector<int> count(levels, 0);
  for (int i = 0; i < np; ++i) ++count[level_of[i]];

  for (int l = 0; l < levels; ++l) {
    Level<dim>& level = grid[l];
    if (count[l] == 0) continue;
    Vec<dim> lo = Vec<dim>::Constant(std::numeric_limits<double>::infinity());
    Vec<dim> hi = -lo;
    for (int i = 0; i < np; ++i)
      if (level_of[i] == l) lo = lo.cwiseMin(wrapped[i]), hi = hi.cwiseMax(wrapped[i]);
    // Cells at least level.size wide; coarser when that would make many more cells than
    // particles (a sparse level: a coarser cell only costs more candidates, fewer bytes).
    const double h = std::max(level.size, 1e-300);
    double width = h;
    while (true) {
      double cells = 1;
      for (int d = 0; d < dim; ++d) {
        if (box.periodic[d]) {
          level.origin[d] = box.min[d];
          level.n[d] = std::max<long>(1, static_cast<long>(std::floor(length[d] / width)));
          level.width[d] = length[d] / level.n[d];
        } else {
          level.origin[d] = lo[d];
          level.width[d] = width;
          const double k = std::floor((hi[d] - lo[d]) / width) + 1;
          level.n[d] = static_cast<long>(std::min(k, 1e15));
        }
        cells *= static_cast<double>(level.n[d]);
      }
      if (cells <= 4.0 * count[l] + 64) break;
      width *= 2;
    }
    long cells = 1;
    for (int d = 0; d < dim; ++d) level.stride[d] = cells, cells *= level.n[d];

    // Counting sort by cell, particles in index order within a cell (deterministic).
    std::vector<long> cell_of;
    cell_of.reserve(count[l]);
    level.cell_start.assign(cells + 1, 0);
    for (int i = 0; i < np; ++i) {
      if (level_of[i] != l) continue;
      long c = 0;
      for (int d = 0; d < dim; ++d) c += level.cell_coordinate(wrapped[i][d], d) * level.stride[d];
      cell_of.push_back(c);
      ++level.cell_start[c + 1];
    }
    for (long c = 0; c < cells; ++c) level.cell_start[c + 1] += level.cell_start[c];
    level.particle.resize(count[l]);
    level.position.resize(count[l]);
    level.radius.resize(count[l]);
    std::vector<int> fill(level.cell_start.begin(), level.cell_start.end() - 1);
    std::size_t k = 0;
    for (int i = 0; i < np; ++i) {
      if (level_of[i] != l) continue;
      const int slot = fill[cell_of[k++]]++;
      level.particle[slot] = i;
      level.position[slot] = wrapped[i];
      level.radius[slot] = radii[i];
    }
  }

  // Each particle looks into its own level (partners of higher index) and every coarser
  // one, over the cells within reach = r_i + skin + r_max(level). On periodic axes the
  // cells are indexed without wrapping (k < 0 or k ≥ n are images), and the Lees–Edwards
  // slide of the image rows across y shifts the x window of those rows.
  std::vector<NeighbourPair<dim>> found;
  found.reserve(static_cast<std::size_t>(np) * (dim == 2 ? 4 : 8));
  std::size_t checks = 0;
  for (int la = 0; la < levels; ++la) {
    const Level<dim>& own = grid[la];
    for (std::size_t a = 0; a < own.particle.size(); ++a) {
      const int i = own.particle[a];
      const Vec<dim>& xi = own.position[a];
      const double ri = own.radius[a];
      for (int lb = la; lb < levels; ++lb) {
        const Level<dim>& other = grid[lb];
        if (other.particle.empty()) continue;
        // Slack against rounding in the cell arithmetic: it only adds candidates.
        const double reach = (ri + skin + other.max_radius) * (1 + 1e-9);
        // Cell windows on axes 1..dim−1 (axis 0 depends on the y image).
        std::array<long, dim> lo{}, hi{};
        bool empty = false;
        for (int d = 1; d < dim; ++d) {
          lo[d] = static_cast<long>(std::floor((xi[d] - reach - other.origin[d]) / other.width[d]));
          hi[d] = static_cast<long>(std::floor((xi[d] + reach - other.origin[d]) / other.width[d]));
          if (!box.periodic[d]) {
            lo[d] = std::max<long>(lo[d], 0);
            hi[d] = std::min<long>(hi[d], other.n[d] - 1);
            if (lo[d] > hi[d]) empty = true;
          }
        }
        if (empty) continue;
        std::array<long, dim> k = lo;
        while (true) {
          std::array<int, dim> image{};
          long base = 0;
          for (int d = 1; d < dim; ++d) {
            long kd = k[d];
            if (box.periodic[d]) {
              image[d] = static_cast<int>(floor_div(kd, other.n[d]));
              kd -= image[d] * other.n[d];
            }
            base += kd * other.stride[d];
          }
          const double x0 = xi[0] - image[1] * offset;
          long lo0 = static_cast<long>(std::floor((x0 - reach - other.origin[0]) / other.width[0]));
          long hi0 = static_cast<long>(std::floor((x0 + reach - other.origin[0]) / other.width[0]));
          if (!box.periodic[0]) {
            lo0 = std::max<long>(lo0, 0);
            hi0 = std::min<long>(hi0, other.n[0] - 1);
          }
          for (long k0 = lo0; k0 <= hi0; ++k0) {
            long kd = k0;
            if (box.periodic[0]) {
              image[0] = static_cast<int>(floor_div(k0, other.n[0]));
              kd -= image[0] * other.n[0];
            }
            const long cell = base + kd;
            const Vec<dim> shift = image_shift<dim>(image, box, offset);
            for (int b = other.cell_start[cell]; b < other.cell_start[cell + 1]; ++b) {
              const int j = other.particle[b];
              if (lb == la && j <= i) continue;
              ++checks;
              const Vec<dim> branch = other.position[b] + shift - xi;
              const double contact = ri + other.radius[b] + skin;
              const double distance_squared = branch.squaredNorm();
              if (distance_squared >= contact * contact * (1 + 1e-12)) continue;
              if (std::sqrt(distance_squared) - ri - other.radius[b] >= skin) continue;
              // Images relative to the positions as given: c_j + S(n + w_j − w_i) − c_i.
              NeighbourPair<dim> pair{i, j, {}};
              for (int d = 0; d < dim; ++d) pair.image[d] = image[d] + wrap[j][d] - wrap[i][d];
              if (j < i) {
                std::swap(pair.i, pair.j);
                for (int& n : pair.image) n = -n;
              }
              found.push_back(pair);
            }
          }
          int d = 1;
          while (d < dim && ++k[d] > hi[d]) k[d] = lo[d], ++d;
          if (d == dim) break;
        }
      }
    }
  }

  // CSR by i (counting sort), then each short row by j: the list does not depend on the
  // order the grid visited the pairs in.
  row_begin_.assign(np + 1, 0);
  for (const auto& p : found) ++row_begin_[p.i + 1];
  for (int i = 0; i < np; ++i) row_begin_[i + 1] += row_begin_[i];
  pairs_.resize(found.size());
  {
    std::vector<std::size_t> fill(row_begin_.begin(), row_begin_.end() - 1);
    for (const auto& p : found) pairs_[fill[p.i]++] = p;
  }
  for (int i = 0; i < np; ++i)
    std::sort(pairs_.begin() + row_begin_[i], pairs_.begin() + row_begin_[i + 1],
              [](const NeighbourPair<dim>& a, const NeighbourPair<dim>& b) { return a.j < b.j; });

  reference_positions_ = positions;
  reference_box_ = box;
  reference_offset_ = offset;
  reference_wrap_ = max_wrap;
  built_ = true;
  candidate_checks_ = checks;
  levels_ = levels;
  ++builds_;
}

template <int dim>
bool NeighbourList<dim>::needs_rebuild(const std::vector<Vec<dim>>& positions, const Box<dim>& box,
                                       double offset) const {
  if (!built_ || positions.size() != reference_positions_.size()) return true;
  if (box.periodic != reference_box_.periodic) return true;
  // Cell drift: a listed image count is at most 1 + 2·(max wrap) per axis, so an image
  // moved by at most Σ_d |n_d ΔL_d| + |n_y Δoffset| since the build.
  double drift_squared = 0;
  for (int d = 0; d < dim; ++d) {
    if (!box.periodic[d]) continue;
    const double n = 1 + 2.0 * reference_wrap_[d];
    const double dl = n * (box.extent()[d] - reference_box_.extent()[d]);
    drift_squared += dl * dl;
  }
  double drift = std::sqrt(drift_squared);
  if (box.periodic[0] && box.periodic[1])
    drift += (1 + 2.0 * reference_wrap_[1]) * std::abs(offset - reference_offset_);
  const double skin = parameters_.skin;
  if (!(drift <= skin)) return true;  // also NaN
  // 2·max displacement + drift > skin  ⇔  some |Δc| > (skin − drift)/2.
  const double limit = 0.5 * (skin - drift);
  const double limit_squared = limit * limit;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!((positions[i] - reference_positions_[i]).squaredNorm() <= limit_squared)) return true;
  return false;
}

template <int dim>
bool NeighbourList<dim>::needs_rebuild(const std::vector<Vec<dim>>& positions) const {
  return needs_rebuild(positions, reference_box_, reference_offset_);
}

template <int dim>
bool NeighbourList<dim>::update(const std::vector<Vec<dim>>& positions,
                                const std::vector<double>& radii, const Box<dim>& box,
                                double offset) {
  if (!needs_rebuild(positions, box, offset)) return false;
  build(positions, radii, box, offset);
  return true;
}

template <int dim>
typename NeighbourList<dim>::State NeighbourList<dim>::state() const {
  State s;
  s.pairs = pairs_;
  s.row_begin = row_begin_;
  s.reference_positions = reference_positions_;
  s.reference_box = reference_box_;
  s.reference_offset = reference_offset_;
  s.reference_wrap = reference_wrap_;
  s.built = built_;
  s.candidate_checks = candidate_checks_;
  s.builds = builds_;
  s.levels = levels_;
  return s;
}

template <int dim>
void NeighbourList<dim>::set_state(const State& s) {
  const std::size_t n = s.reference_positions.size();
  require_input(!s.built || (s.row_begin.size() == n + 1 && s.row_begin.back() == s.pairs.size()),
                "neighbour list: restored state has " + std::to_string(s.pairs.size()) +
                    " pairs and " + std::to_string(s.row_begin.size()) + " row starts for " +
                    std::to_string(n) + " particles");
  for (const auto& p : s.pairs)
    require_input(p.i >= 0 && p.j >= 0 && static_cast<std::size_t>(p.i) < n &&
                      static_cast<std::size_t>(p.j) < n,
                  "neighbour list: restored pair (" + std::to_string(p.i) + ", " +
                      std::to_string(p.j) + ") outside " + std::to_string(n) + " particles");
  pairs_ = s.pairs;
  row_begin_ = s.row_begin;
  reference_positions_ = s.reference_positions;
  reference_box_ = s.reference_box;
  reference_offset_ = s.reference_offset;
  reference_wrap_ = s.reference_wrap;
  built_ = s.built;
  candidate_checks_ = s.candidate_checks;
  builds_ = s.builds;
  levels_ = s.levels;
}

template <int dim>
Vec<dim> nearest_image_branch(const Vec<dim>& center_i, const Vec<dim>& center_j,
                              const Box<dim>& box, double offset) {
  Vec<dim> b = center_j - center_i;
  const Vec<dim> length = box.extent();
  // y first: crossing the y faces slides x by the Lees–Edwards offset.
  if (dim > 1 && box.periodic[1]) {
    const double n = std::round(b[1] / length[1]);
    b[1] -= n * length[1];
    b[0] -= n * offset;
  }
  for (int d = 0; d < dim; ++d)
    if (d != 1 && box.periodic[d]) b[d] -= std::round(b[d] / length[d]) * length[d];
  return b;
}

template Vec<2> nearest_image_branch<2>(const Vec<2>&, const Vec<2>&, const Box<2>&, double);
template Vec<3> nearest_image_branch<3>(const Vec<3>&, const Vec<3>&, const Box<3>&, double);
template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace forcechain::dem
