#include "core/packing_generation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "core/sphere_deposition.h"

// Hand-written on purpose: the listed libraries (CGAL, Eigen) have no sequential-addition
// or deposition generator; the cell grids below are the few lines those need.

namespace forcechain {

namespace {

void check_sizes(const SizeDistribution& sizes, const std::string& who) {
  require_input(std::isfinite(sizes.d_min) && std::isfinite(sizes.d_max) && sizes.d_min > 0 &&
                    sizes.d_max >= sizes.d_min,
                who + ": size distribution d_min = " + std::to_string(sizes.d_min) +
                    ", d_max = " + std::to_string(sizes.d_max) + ", expected 0 < d_min ≤ d_max");
}

// ---------------------------------------------------------------------------------------
// Random sequential addition
// ---------------------------------------------------------------------------------------

// Hierarchical cell grid: level L holds the particles of diameter in (h_{L-1}, h_L], with
// cells at least h_L wide. A query for a ball of radius r visits, on each non-empty level,
// the cells within r + h_L/2: O(1) cells on coarser levels; finer levels are mostly empty
// while large particles are placed (largest first), so each try costs O(1) for any ratio.
template <int dim>
class LevelGrid {
 public:
  LevelGrid(const Box<dim>& box, double d_min, double d_max, std::size_t capacity) : box_(box) {
    int levels = 1;
    while (d_min * std::pow(2.0, levels - 1) < d_max * (1 - 1e-12)) ++levels;
    levels_.resize(levels);
    for (int l = 0; l < levels; ++l) {
      Level& level = levels_[l];
      level.h = (l == levels - 1) ? d_max : d_min * std::pow(2.0, l);
      std::size_t cells = 1;
      for (int d = 0; d < dim; ++d) {
        // Cap the finest levels' cell count: a coarser cell only costs more candidates.
        level.n[d] = std::max<long>(1, static_cast<long>(std::floor(box.extent()[d] / level.h)));
        level.width[d] = box.extent()[d] / level.n[d];
        cells *= static_cast<std::size_t>(level.n[d]);
      }
      while (cells > 8 * capacity + 64) {
        cells = 1;
        for (int d = 0; d < dim; ++d) {
          level.n[d] = std::max<long>(1, level.n[d] / 2);
          level.width[d] = box.extent()[d] / level.n[d];
          cells *= static_cast<std::size_t>(level.n[d]);
        }
      }
      level.head.assign(cells, -1);
    }
    next_.reserve(capacity);
  }

  bool overlaps(const Vec<dim>& x, double r) const {
    for (const Level& level : levels_) {
      if (level.count == 0) continue;
      const double reach = r + level.max_radius;
      std::array<long, dim> lo, hi;
      for (int d = 0; d < dim; ++d) {
        lo[d] = static_cast<long>(std::floor((x[d] - reach - box_.min[d]) / level.width[d]));
        hi[d] = static_cast<long>(std::floor((x[d] + reach - box_.min[d]) / level.width[d]));
        if (box_.periodic[d]) {
          if (hi[d] - lo[d] + 1 >= level.n[d]) lo[d] = 0, hi[d] = level.n[d] - 1;
        } else {
          lo[d] = std::max<long>(lo[d], 0);
          hi[d] = std::min<long>(hi[d], level.n[d] - 1);
          if (lo[d] > hi[d]) goto next_level;
        }
      }
      {
        std::array<long, dim> c = lo;
        while (true) {
          long cell = 0;
          for (int d = dim - 1; d >= 0; --d) {
            long k = c[d];
            if (box_.periodic[d]) k = ((k % level.n[d]) + level.n[d]) % level.n[d];
            cell = cell * level.n[d] + k;
          }
          for (int j = level.head[cell]; j >= 0; j = next_[j]) {
            const double contact = r + radius_[j];
            if (distance_squared(x, center_[j]) < contact * contact) return true;
          }
          int d = 0;
          while (d < dim && ++c[d] > hi[d]) c[d] = lo[d], ++d;
          if (d == dim) break;
        }
      }
    next_level:;
    }
    return false;
  }

  void insert(const Vec<dim>& x, double r) {
    const int index = static_cast<int>(center_.size());
    center_.push_back(x);
    radius_.push_back(r);
    std::size_t l = 0;
    while (l + 1 < levels_.size() && 2 * r > levels_[l].h * (1 + 1e-12)) ++l;
    Level& level = levels_[l];
    long cell = 0;
    for (int d = dim - 1; d >= 0; --d) {
      long k = static_cast<long>(std::floor((x[d] - box_.min[d]) / level.width[d]));
      k = std::clamp<long>(k, 0, level.n[d] - 1);
      cell = cell * level.n[d] + k;
    }
    next_.push_back(level.head[cell]);
    level.head[cell] = index;
    ++level.count;
    level.max_radius = std::max(level.max_radius, r);
  }

 private:
  struct Level {
    double h = 0;
    std::array<long, dim> n{};
    Vec<dim> width;
    std::vector<int> head;
    std::size_t count = 0;
    double max_radius = 0;
  };

  // Nearest image on periodic axes (the extent is at least 2·d_max there).
  double distance_squared(const Vec<dim>& a, const Vec<dim>& b) const {
    double s = 0;
    for (int d = 0; d < dim; ++d) {
      double dx = a[d] - b[d];
      if (box_.periodic[d]) {
        const double length = box_.extent()[d];
        dx -= length * std::round(dx / length);
      }
      s += dx * dx;
    }
    return s;
  }

  Box<dim> box_;
  std::vector<Level> levels_;
  std::vector<Vec<dim>> center_;
  std::vector<double> radius_;
  std::vector<int> next_;
};

}  // namespace

template <int dim>
Packing<dim> random_sequential_addition(const Box<dim>& box,
                                        const RandomSequentialAdditionParameters& p,
                                        RandomStream& random, const Reporter& reporter) {
  const std::string who = "random sequential addition";
  check_sizes(p.sizes, who);
  require_input(p.target_solid_fraction >= 0 && p.target_solid_fraction < 1,
                who + ": target solid fraction " + std::to_string(p.target_solid_fraction) +
                    ", expected a value in [0, 1)");
  require_input(p.target_solid_fraction > 0 || p.max_particles > 0,
                who + ": neither a target solid fraction nor a particle count is given");
  require_input(p.max_consecutive_failures > 0,
                who + ": max consecutive failures must be positive");
  for (int d = 0; d < dim; ++d) {
    const double extent = box.extent()[d];
    require_input(std::isfinite(extent) && extent > 0,
                  who + ": box extent " + std::to_string(extent) + " along axis " +
                      std::to_string(d) + ", expected a positive number");
    if (box.periodic[d])
      require_input(extent >= 2 * p.sizes.d_max,
                    who + ": periodic extent " + std::to_string(extent) + " along axis " +
                        std::to_string(d) +
                        " is below 2·d_max = " + std::to_string(2 * p.sizes.d_max));
    else
      require_input(extent >= p.sizes.d_max,
                    who + ": box extent " + std::to_string(extent) + " along axis " +
                        std::to_string(d) + " is below d_max = " + std::to_string(p.sizes.d_max));
  }

  // Draw the sizes first, then place them largest first.
  const double target_volume = p.target_solid_fraction * box.volume();
  std::vector<double> radii;
  double drawn_volume = 0;
  while ((p.target_solid_fraction <= 0 || drawn_volume < target_volume) &&
         (p.max_particles == 0 || radii.size() < p.max_particles)) {
    const double r = 0.5 * p.sizes.sample_diameter(dim, random);
    radii.push_back(r);
    drawn_volume += ball_volume<dim>(r);
  }
  std::sort(radii.begin(), radii.end(), std::greater<double>());

  Packing<dim> packing;
  packing.box = box;
  packing.center.reserve(radii.size());
  packing.radius.reserve(radii.size());
  LevelGrid<dim> grid(box, 2 * radii.back(), 2 * radii.front(), radii.size());
  Progress progress(reporter, "packing: random sequential addition", radii.size());
  std::size_t failures = 0;
  for (double r : radii) {
    Vec<dim> x;
    failures = 0;
    while (failures < p.max_consecutive_failures) {
      for (int d = 0; d < dim; ++d)
        x[d] = box.periodic[d] ? random.uniform(box.min[d], box.max[d])
                               : random.uniform(box.min[d] + r, box.max[d] - r);
      if (!grid.overlaps(x, r)) break;
      ++failures;
    }
    if (failures == p.max_consecutive_failures) break;
    grid.insert(x, r);
    packing.add(x, r);
    progress.update(packing.size());
  }
  progress.finish();
  std::ostringstream text;
  text << "random sequential addition: " << packing.size() << " particles, solid fraction "
       << packing.solid_fraction();
  if (packing.size() < radii.size())
    text << " (stopped after " << p.max_consecutive_failures << " consecutive failures; "
         << radii.size() << " drawn, target " << p.target_solid_fraction << ")";
  reporter.message("packing", text.str());
  return packing;
}

// ---------------------------------------------------------------------------------------
// Sequential deposition (2D here; spheres in core/sphere_deposition.cpp)
// ---------------------------------------------------------------------------------------

namespace {

using V2 = Vec<2>;

enum class SupportKind { none, disk, floor, left_wall, right_wall };

struct Support {
  SupportKind kind = SupportKind::none;
  int disk = -1;
  bool operator==(const Support& o) const { return kind == o.kind && disk == o.disk; }
};

double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The placed disks in a grid of square cells of side h ≥ d_max: columns in x over [0, W],
// rows in y grown as the heap rises. Each query visits O(1) cells.
class Heap {
 public:
  Heap(double width, double d_max, std::size_t capacity)
      : width_(width), h_(d_max), r_max_(0.5 * d_max) {
    ncols_ = std::max<long>(1, static_cast<long>(std::floor(width / h_)));
    h_ = width / ncols_;  // columns exactly tile [0, W], each at least d_max wide
    col_top_.assign(ncols_, -1);
    center.reserve(capacity);
    radius.reserve(capacity);
  }

  std::vector<V2> center;
  std::vector<double> radius;

  double width() const { return width_; }

  void add(const V2& c, double r) {
    const int index = static_cast<int>(center.size());
    center.push_back(c);
    radius.push_back(r);
    const long row = row_of(c.y()), col = col_of(c.x());
    if (row >= rows_) {
      cells_.resize(static_cast<std::size_t>((row + 1) * ncols_));
      rows_ = row + 1;
    }
    cells_[row * ncols_ + col].push_back(index);
    col_top_[col] = std::max(col_top_[col], row);
  }

  // Normal at the disk's centre p from support s (pointing from the support to the disk).
  V2 normal(const V2& p, const Support& s) const {
    switch (s.kind) {
      case SupportKind::disk:
        return (p - center[s.disk]).normalized();
      case SupportKind::floor:
        return V2(0, 1);
      case SupportKind::left_wall:
        return V2(1, 0);
      case SupportKind::right_wall:
        return V2(-1, 0);
      default:
        return V2::Zero();
    }
  }

  struct Landing {
    double y;
    Support support;
  };

  // Free fall of a disk of radius r along −y at abscissa x from height y_from: the highest
  // contact height ≤ y_from among the floor and the placed disks not in `exclude`.
  Landing fall(double x, double r, double y_from, const std::vector<Support>& exclude) const {
    Landing best{r, {SupportKind::floor, -1}};
    const double reach = r + r_max_;
    const long c0 = col_of(x - reach), c1 = col_of(x + reach);
    long top = -1;
    for (long c = c0; c <= c1; ++c) top = std::max(top, col_top_[c]);
    long row = std::isfinite(y_from) ? std::min(top, row_of(y_from)) : top;
    for (; row >= 0; --row) {
      // Disks of this row have y < (row + 1)·h, so contact heights below (row + 1)·h + reach.
      if ((row + 1) * h_ + reach <= best.y) break;
      for (long c = c0; c <= c1; ++c) {
        for (int k : cells_[row * ncols_ + c]) {
          const double dx = x - center[k].x(), contact = r + radius[k];
          if (std::abs(dx) >= contact) continue;
          const double y = center[k].y() + std::sqrt(contact * contact - dx * dx);
          if (y > y_from + 1e-12 * contact || y <= best.y) continue;
          if (std::find(exclude.begin(), exclude.end(), Support{SupportKind::disk, k}) !=
              exclude.end())
            continue;
          best = {y, {SupportKind::disk, k}};
        }
      }
    }
    return best;
  }

  struct RollEvent {
    bool hit;
    V2 position;
    Support support;
  };

  // Rolls a disk of radius r at p over disk a, on the side s = ±1 (downhill: the angle α
  // from the vertical through a's centre grows), up to the first contact or to α = π/2
  // (the disk then leaves a horizontally and falls). `leaving` is a contact the disk moves
  // away from at the start.
  RollEvent roll(int a, int s, const V2& p, double r, const Support& leaving) const {
    const V2 c = center[a];
    const double R = r + radius[a];
    auto angle_of = [&](const V2& q) { return std::atan2(s * (q.x() - c.x()), q.y() - c.y()); };
    auto position_at = [&](double alpha) {
      return V2(c.x() + s * R * std::sin(alpha), c.y() + R * std::cos(alpha));
    };
    const double alpha0 = angle_of(p);
    const V2 tangent(s * std::cos(alpha0), -std::sin(alpha0));  // direction of motion at p
    constexpr double at_start = 1e-12;                          // [rad]

    double best = 0.5 * M_PI;
    RollEvent event{false, position_at(best), {}};
    // Floor: c.y + R cos α = r.
    const double cos_floor = (r - c.y()) / R;
    if (cos_floor >= 0 && cos_floor < 1) {
      const double alpha = std::acos(cos_floor);
      if (alpha > alpha0 && alpha < best) {
        best = alpha;
        event = {true, V2(c.x() + s * R * std::sin(alpha), r), {SupportKind::floor, -1}};
      }
    }
    // The wall on the side of the motion: c.x + s R sin α = W − r (s > 0) or r (s < 0).
    const double sin_wall = s > 0 ? (width_ - r - c.x()) / R : (c.x() - r) / R;
    if (sin_wall <= 1) {
      const double alpha = std::asin(std::max(-1.0, sin_wall));
      if (alpha > alpha0 - at_start && alpha <= best) {
        best = std::max(alpha, alpha0);
        event = {true,
                 V2(s > 0 ? width_ - r : r, c.y() + R * std::cos(best)),
                 {s > 0 ? SupportKind::right_wall : SupportKind::left_wall, -1}};
      }
    }
    // Disks: the arc (centre c, radius R) meets the circle (c_k, r + r_k).
    const double reach = R + r + r_max_;
    const long c0 = col_of(c.x() - reach), c1 = col_of(c.x() + reach);
    const long r0 = std::max<long>(0, row_of(c.y() - reach)),
               r1 = std::min<long>(rows_ - 1, row_of(c.y() + reach));
    for (long row = r0; row <= r1; ++row) {
      for (long col = c0; col <= c1; ++col) {
        for (int k : cells_[row * ncols_ + col]) {
          if (k == a) continue;
          const V2 e = center[k] - c;
          const double D = e.norm(), B = r + radius[k];
          if (D >= R + B || D <= std::abs(R - B) || D == 0) continue;
          const double along = (R * R - B * B + D * D) / (2 * D);
          const double h2 = R * R - along * along;
          if (h2 < 0) continue;
          const V2 u = e / D, w(-u.y(), u.x());
          for (double sign : {-1.0, 1.0}) {
            const V2 q = c + along * u + sign * std::sqrt(h2) * w;
            double alpha = angle_of(q);
            if (alpha > best) continue;
            if (alpha <= alpha0 + at_start) {
              // A contact at the start: an event only if the motion goes into disk k.
              if (alpha < alpha0 - at_start) continue;
              if (leaving == Support{SupportKind::disk, k}) continue;
              if (tangent.dot(p - center[k]) >= 0) continue;
              alpha = alpha0;
            }
            best = alpha;
            event = {true, alpha == alpha0 ? p : q, {SupportKind::disk, k}};
          }
        }
      }
    }
    return event;
  }

 private:
  long col_of(double x) const {
    return std::clamp<long>(static_cast<long>(std::floor(x / h_)), 0, ncols_ - 1);
  }
  long row_of(double y) const {
    return std::max<long>(0, static_cast<long>(std::floor(std::min(y, 1e15 * h_) / h_)));
  }

  double width_, h_, r_max_;
  long ncols_ = 1, rows_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<long> col_top_;
};

// True when gravity can be balanced by non-negative normal forces along n_a and n_b:
// up = α n_a + β n_b with α, β ≥ 0.
bool holds(const V2& n_a, const V2& n_b) {
  constexpr double tolerance = 1e-12;
  const double det = cross(n_a, n_b);
  if (std::abs(det) < tolerance) return (n_a.y() > 1 - tolerance) || (n_b.y() > 1 - tolerance);
  const double alpha = -n_b.x() / det, beta = n_a.x() / det;
  return alpha >= -tolerance && beta >= -tolerance;
}

// Lowest point of a heap's surface: the minimum over columns `column` wide (in x, and in z
// for spheres) of the highest particle top (y + r) whose centre lies in the column; empty
// columns are skipped.
template <int dim>
double heap_surface_minimum(const std::vector<Vec<dim>>& center, const std::vector<double>& radius,
                            const Vec<dim>& extent, double column) {
  const std::size_t nx = std::max<std::size_t>(1, std::size_t(extent[0] / column));
  const std::size_t nz =
      dim == 3 ? std::max<std::size_t>(1, std::size_t(extent[dim - 1] / column)) : 1;
  auto index = [&](double x, double length, std::size_t columns) {
    return std::min(columns - 1, std::size_t(std::max(0.0, x) / length * columns));
  };
  std::vector<double> top(nx * nz, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < center.size(); ++i) {
    std::size_t k = index(center[i][0], extent[0], nx);
    if (dim == 3) k += nx * index(center[i][dim - 1], extent[dim - 1], nz);
    top[k] = std::max(top[k], center[i][1] + radius[i]);
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (double t : top)
    if (std::isfinite(t)) lowest = std::min(lowest, t);
  return lowest;
}

// The packing of a deposited heap: box [0, W] × [0, top] (× [0, D]), or the top trimmed
// below the LOWEST point of the heap's surface (the minimum over columns d_max wide of the
// highest particle top), so the top face lies in the packing everywhere: a deposited heap is
// mounded, several d_max higher in the middle than at the walls.
template <int dim>
Packing<dim> heap_packing(const std::vector<Vec<dim>>& center, const std::vector<double>& radius,
                          Vec<dim> extent, double top, const SequentialDepositionParameters& p,
                          const std::string& who) {
  const double d_max = p.sizes.d_max;
  double box_top = top;
  if (p.trim_top > 0)
    box_top = heap_surface_minimum<dim>(center, radius, extent, d_max) - p.trim_top * d_max;
  require_input(box_top > 0, who + ": trim top " + std::to_string(p.trim_top) +
                                 "·d_max exceeds the heap height " + std::to_string(top));
  Packing<dim> packing;
  extent[1] = box_top;
  packing.box.min.setZero();
  packing.box.max = extent;
  packing.center.reserve(center.size());
  packing.radius.reserve(center.size());
  for (std::size_t i = 0; i < center.size(); ++i)
    if (center[i][1] <= box_top) packing.add(center[i], radius[i]);
  return packing;
}

// The 2D deposition of physics.md §1 (core/packing_generation.h): the disks in placement
// order and the heap's top.
struct DiskHeapResult {
  std::vector<V2> center;
  std::vector<double> radius;
  double top = 0;
};

DiskHeapResult deposit_disks(const SequentialDepositionParameters& p, double width,
                             RandomStream& random, const Reporter& reporter,
                             const std::string& who) {
  const double d_max = p.sizes.d_max;
  Heap heap(width, d_max, p.particles);
  Progress progress(reporter, "packing: sequential deposition", p.particles);
  constexpr int max_moves = 10000;
  const double wall_tolerance = 1e-12 * width;
  double top = 0;

  for (std::size_t n = 0; n < p.particles; ++n) {
    const double r = 0.5 * p.sizes.sample_diameter(2, random);
    V2 x(random.uniform(r, width - r), 0);
    std::vector<Support> contacts;
    auto add_walls = [&]() {
      if (x.x() - r <= wall_tolerance) contacts.push_back({SupportKind::left_wall, -1});
      if (width - r - x.x() <= wall_tolerance) contacts.push_back({SupportKind::right_wall, -1});
    };
    auto fall = [&](double y_from) {
      x.x() = std::clamp(x.x(), r, width - r);
      const auto landing = heap.fall(x.x(), r, y_from, contacts);
      x.y() = landing.y;
      contacts = {landing.support};
      add_walls();
    };
    auto roll = [&](const Support& on, const Support& leaving) {
      const V2 n_on = heap.normal(x, on);
      int side = n_on.x() > 0 ? 1 : n_on.x() < 0 ? -1 : 0;
      if (side == 0) {
        const V2 n_leaving = heap.normal(x, leaving);
        side = n_leaving.x() < 0 ? -1 : 1;
      }
      const auto event = heap.roll(on.disk, side, x, r, leaving);
      x = event.position;
      if (event.hit) {
        contacts = {on, event.support};
      } else {
        contacts = {on};
        fall(x.y());
      }
    };

    fall(std::numeric_limits<double>::infinity());
    int moves = 0;
    while (true) {
      if (++moves > max_moves) {
        std::ostringstream text;
        text << who << ": disk " << n << " (radius " << r << ") found no stable position after "
             << max_moves << " moves, at (" << x.x() << ", " << x.y() << ")";
        throw NumericalError(text.str());
      }
      if (std::any_of(contacts.begin(), contacts.end(),
                      [](const Support& s) { return s.kind == SupportKind::floor; }))
        break;
      if (contacts.size() == 1) {
        const Support a = contacts[0];
        if (a.kind == SupportKind::disk && heap.normal(x, a).y() > 0)
          roll(a, Support{});
        else
          fall(x.y());
        continue;
      }
      // Two contacts (a third, at the same instant, has measure zero: keep the last two).
      const Support a = contacts[contacts.size() - 2], b = contacts.back();
      const V2 n_a = heap.normal(x, a), n_b = heap.normal(x, b);
      if (holds(n_a, n_b)) break;
      // Downhill motions that keep one contact and leave the other (gravity g = −e_y
      // projected on the tangent of the kept contact): t = g − (g·n) n.
      auto can_roll = [&](const Support& on, const V2& n_on, const V2& n_other) {
        if (on.kind != SupportKind::disk || n_on.y() <= 0) return false;
        const V2 t = V2(0, -1) + n_on.y() * n_on;
        return t.dot(n_other) > 0;
      };
      const bool roll_a = can_roll(a, n_a, n_b), roll_b = can_roll(b, n_b, n_a);
      if (roll_a && (!roll_b || n_a.y() >= n_b.y()))
        roll(a, b);  // the lower support when both allow it (larger n_y: lower contact point)
      else if (roll_b)
        roll(b, a);
      else if (n_a.y() <= 0 && n_b.y() <= 0)
        fall(x.y());
      else
        break;  // no downhill motion: held (within the tolerance of `holds`)
    }
    heap.add(x, r);
    top = std::max(top, x.y() + r);
    progress.update(n + 1);
  }
  progress.finish();
  return {std::move(heap.center), std::move(heap.radius), top};
}

}  // namespace

template <int dim>
Packing<dim> sequential_deposition(const SequentialDepositionParameters& p, RandomStream& random,
                                   const Reporter& reporter) {
  const std::string who = "sequential deposition";
  check_sizes(p.sizes, who);
  require_input(p.particles > 0, who + ": the number of particles must be positive");
  require_input(std::isfinite(p.trim_top) && p.trim_top >= 0,
                who + ": trim top " + std::to_string(p.trim_top) + ", expected a number ≥ 0");
  require_input(std::isfinite(p.depth) && p.depth >= 0 && (dim == 3 || p.depth == 0),
                who + ": depth " + std::to_string(p.depth) +
                    (dim == 3 ? ", expected a number ≥ 0" : ", expected 0 for disks (2D)"));
  const double d_max = p.sizes.d_max;
  double width = p.width, depth = p.depth;
  if constexpr (dim == 2) {
    if (width == 0) {
      // A square heap: W² ≈ N π⟨d²⟩/4 / 0.8 (sequential deposition gives ρ ≈ 0.8).
      const double area = p.particles * M_PI * p.sizes.mean_diameter_power(2, 2) / 4 / 0.8;
      width = std::max(std::sqrt(area), 2 * d_max);
    }
  } else {
    // An unset horizontal extent is the expected height of the heap, from N π⟨d³⟩/6 / 0.58
    // (deposited spheres give ρ ≈ 0.58, Visscher & Bolsterli 1972): both unset, a cube.
    const double volume = p.particles * M_PI * p.sizes.mean_diameter_power(3, 3) / 6 / 0.58;
    if (width == 0 && depth == 0)
      width = depth = std::max(std::cbrt(volume), 2 * d_max);
    else if (width == 0)
      width = std::max(std::sqrt(volume / depth), 2 * d_max);
    else if (depth == 0)
      depth = std::max(std::sqrt(volume / width), 2 * d_max);
    require_input(std::isfinite(depth) && depth >= d_max,
                  who + ": depth " + std::to_string(depth) +
                      ", expected at least d_max = " + std::to_string(d_max));
  }
  require_input(std::isfinite(width) && width >= d_max,
                who + ": width " + std::to_string(width) +
                    ", expected at least d_max = " + std::to_string(d_max));

  const auto start = std::chrono::steady_clock::now();
  Packing<dim> packing;
  if constexpr (dim == 2) {
    const auto heap = deposit_disks(p, width, random, reporter, who);
    packing = heap_packing<2>(heap.center, heap.radius, V2(width, 0), heap.top, p, who);
  } else {
    Progress progress(reporter, "packing: sequential deposition", p.particles);
    const auto heap =
        deposition::deposit_spheres(p.sizes, p.particles, width, depth, random, progress);
    progress.finish();
    packing = heap_packing<3>(heap.center, heap.radius, Vec<3>(width, 0, depth), heap.top, p, who);
    // The heap is built growing along y; forcechain's vertical in 3D is z (the last axis: the
    // lattice's bottom and top, MD's gravity and axial direction), so y and z trade places:
    // width along x, depth along y, height along z.
    for (auto& c : packing.center) std::swap(c[1], c[2]);
    std::swap(packing.box.min[1], packing.box.min[2]);
    std::swap(packing.box.max[1], packing.box.max[2]);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream text;
  text << who << ": " << packing.size() << (dim == 2 ? " disks in " : " spheres in ") << seconds
       << " s, box " << width << " × " << packing.box.max[1];
  if (dim == 3) text << " × " << packing.box.max[2];
  text << ", solid fraction " << packing.solid_fraction();
  reporter.message("packing", text.str());
  return packing;
}

template Packing<2> random_sequential_addition(const Box<2>&,
                                               const RandomSequentialAdditionParameters&,
                                               RandomStream&, const Reporter&);
template Packing<3> random_sequential_addition(const Box<3>&,
                                               const RandomSequentialAdditionParameters&,
                                               RandomStream&, const Reporter&);
template Packing<2> sequential_deposition(const SequentialDepositionParameters&, RandomStream&,
                                          const Reporter&);
template Packing<3> sequential_deposition(const SequentialDepositionParameters&, RandomStream&,
                                          const Reporter&);

}  // namespace forcechain
