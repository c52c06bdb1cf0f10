#include "mesh/random_sequential_addition.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace forcechain::mesh {

namespace {

// Candidate positions per cell and axis: offsets 0 … kSteps − 1, so that the upper half of a
// word is below 0xFFFE for a point and the states below can use 0xFFFE and 0xFFFF.
constexpr std::uint32_t kSteps = 65534;
constexpr std::uint32_t kEmptyLive = 0xFFFF0000u;
constexpr std::uint32_t kEmptyDead = 0xFFFF0001u;
constexpr std::uint32_t kForced = 0xFFFE0000u;  // the point is in forced_, exactly
constexpr int kBatch = 32;  // candidates whose grid reads are in flight together

bool holds_drawn_point(std::uint32_t word) { return (word >> 16) < 0xFFFEu; }

// Uniform on 0 … range − 1, exactly (Lemire's multiply-and-reject: no division per draw).
std::uint64_t uniform_below(std::mt19937_64& engine, std::uint64_t range) {
  unsigned __int128 m = static_cast<unsigned __int128>(engine()) * range;
  if (std::uint64_t(m) < range) {
    const std::uint64_t threshold = (0 - range) % range;
    while (std::uint64_t(m) < threshold) m = static_cast<unsigned __int128>(engine()) * range;
  }
  return std::uint64_t(m >> 64);
}

}  // namespace

struct RandomSequentialAddition::Candidate {
  long long dead_draws = 0;  // plain-RSA draws in dead cells before this one (list sampling)
  long ix = 0, iy = 0;
  std::size_t cell = 0;
  std::uint32_t word = 0;
  Vec<2> x;
};

RandomSequentialAddition::RandomSequentialAddition(const Box<2>& box, double spacing,
                                                   const std::array<long, 2>& edge_segments,
                                                   double closest_forced)
    : box_(box), s2_(spacing * spacing) {
  const Vec<2> extent = box.extent();
  const double cell =
      (closest_forced < spacing ? 0.999 * closest_forced : spacing) / std::sqrt(2.0);
  for (int d = 0; d < 2; ++d) {
    n_[d] = std::max(static_cast<long>(std::ceil(extent[d] / cell)), edge_segments[d] + 1);
    h_[d] = extent[d] / double(n_[d]);
    reach_[d] = static_cast<long>(std::ceil(spacing / h_[d]));
  }
  // Storage in 8 × 8 tiles of cells (256 bytes): a candidate's neighbourhood lies on a few
  // cache lines of one to four tiles. Padding cells are dead.
  tiles_x_ = (n_[0] + 7) / 8;
  cell_.assign(std::size_t(tiles_x_ * ((n_[1] + 7) / 8) * 64), kEmptyDead);
  for (long iy = 0; iy < n_[1]; ++iy)
    for (long ix = 0; ix < n_[0]; ++ix) cell_[tiled(ix, iy)] = kEmptyLive;
  cells_ = live_count_ = std::size_t(n_[0] * n_[1]);
}

bool RandomSequentialAddition::live(std::size_t cell) const { return cell_[cell] == kEmptyLive; }

std::size_t RandomSequentialAddition::tiled(long ix, long iy) const {
  return std::size_t((((iy >> 3) * tiles_x_ + (ix >> 3)) << 6) + ((iy & 7) << 3) + (ix & 7));
}

Vec<2> RandomSequentialAddition::position(long ix, long iy, std::uint32_t word) const {
  // The middle of the offset's step: never on a cell edge, so a point's cell is its own.
  return Vec<2>(
      box_.min[0] + (double(ix) + (double(word & 0xFFFFu) + 0.5) / double(kSteps)) * h_[0],
      box_.min[1] + (double(iy) + (double(word >> 16) + 0.5) / double(kSteps)) * h_[1]);
}

void RandomSequentialAddition::force_insert(const Vec<2>& x) {
  std::array<long, 2> c;
  for (int d = 0; d < 2; ++d)
    c[d] =
        std::clamp<long>(static_cast<long>(std::floor((x[d] - box_.min[d]) / h_[d])), 0, n_[d] - 1);
  const std::size_t cell = tiled(c[0], c[1]);
  if (cell_[cell] != kEmptyLive && cell_[cell] != kEmptyDead)
    throw std::logic_error("lattice: two points in one sampling cell");
  forced_.emplace(cell, x);
  insert(c[0], c[1], kForced, x);
}

void RandomSequentialAddition::insert(long ix, long iy, std::uint32_t word, const Vec<2>& x) {
  const std::size_t cell = tiled(ix, iy);
  if (live(cell)) --live_count_;
  cell_[cell] = word;
  points_.push_back(x);
  // Kill the cells that this point's disk covers entirely: every point of a cell whose corners
  // are all closer than s is closer than s.
  for (long jy = std::max(0L, iy - reach_[1]); jy <= std::min(n_[1] - 1, iy + reach_[1]); ++jy)
    for (long jx = std::max(0L, ix - reach_[0]); jx <= std::min(n_[0] - 1, ix + reach_[0]); ++jx) {
      const std::size_t other = tiled(jx, jy);
      if (!live(other)) continue;
      const double x0 = box_.min[0] + double(jx) * h_[0] - x[0], x1 = x0 + h_[0];
      const double y0 = box_.min[1] + double(jy) * h_[1] - x[1], y1 = y0 + h_[1];
      if (std::max(x0 * x0, x1 * x1) + std::max(y0 * y0, y1 * y1) < s2_) {
        cell_[other] = kEmptyDead;
        --live_count_;
      }
    }
}

void RandomSequentialAddition::prefetch_neighbourhood(long ix, long iy) const {
  const long x0 = std::max(0L, ix - reach_[0]), x1 = std::min(n_[0] - 1, ix + reach_[0]);
  for (long jy = std::max(0L, iy - reach_[1]); jy <= std::min(n_[1] - 1, iy + reach_[1]); ++jy) {
    __builtin_prefetch(&cell_[tiled(x0, jy)]);
    __builtin_prefetch(&cell_[tiled(x1, jy)]);
  }
}

bool RandomSequentialAddition::is_free(const Candidate& candidate) const {
  const long ix = candidate.ix, iy = candidate.iy;
  const long x0 = std::max(0L, ix - reach_[0]), x1 = std::min(n_[0] - 1, ix + reach_[0]);
  const long y0 = std::max(0L, iy - reach_[1]), y1 = std::min(n_[1] - 1, iy + reach_[1]);
  // Nearest rows first: most candidates are rejected by a close point.
  for (long offset = 0; offset <= reach_[1]; ++offset)
    for (long jy : {iy - offset, iy + offset}) {
      if (jy < y0 || jy > y1 || (offset == 0 && jy != iy)) continue;
      for (long jx = x0; jx <= x1; ++jx) {
        const std::size_t cell = tiled(jx, jy);
        const std::uint32_t word = cell_[cell];
        if (holds_drawn_point(word)) {
          if ((position(jx, jy, word) - candidate.x).squaredNorm() < s2_) return false;
        } else if (word == kForced && (forced_.at(cell) - candidate.x).squaredNorm() < s2_) {
          return false;
        }
      }
      if (offset == 0) break;
    }
  return true;
}

void RandomSequentialAddition::fill(std::size_t max_consecutive_failures, RandomStream& random) {
  std::size_t failures = 0;
  fill_from_box(max_consecutive_failures, failures, random);
  if (failures < max_consecutive_failures)
    fill_from_live_cells(max_consecutive_failures, failures, random);
}

// The candidate's draws in dead cells, then the candidate itself (one in a dead cell is a
// certain rejection); false once the rejections in a row reach `max_consecutive_failures`.
bool RandomSequentialAddition::add_or_reject(const Candidate& c, std::size_t& failures,
                                             std::size_t max_consecutive_failures) {
  failures += std::size_t(c.dead_draws);
  if (failures >= max_consecutive_failures) return false;
  if (live(c.cell) && is_free(c)) {
    insert(c.ix, c.iy, c.word, c.x);
    failures = 0;
    return true;
  }
  return ++failures < max_consecutive_failures;
}

// Plain RSA: every candidate uniform in the box. Drawing a batch ahead changes nothing (the
// draws do not depend on the points), and lets its grid reads overlap.
void RandomSequentialAddition::fill_from_box(std::size_t max_consecutive_failures,
                                             std::size_t& failures, RandomStream& random) {
  auto& engine = random.engine();
  const std::uint64_t positions_x = std::uint64_t(n_[0]) * kSteps;
  const std::uint64_t positions_y = std::uint64_t(n_[1]) * kSteps;
  std::array<Candidate, kBatch> batch;
  while (failures < max_consecutive_failures &&
         double(live_count_) >= double(cells_) * list_below_) {
    // Two stages: the cells of the whole batch, then the neighbourhoods of the live ones.
    for (Candidate& c : batch) {
      const std::uint64_t gx = uniform_below(engine, positions_x);
      const std::uint64_t gy = uniform_below(engine, positions_y);
      c.ix = long(gx / kSteps);
      c.iy = long(gy / kSteps);
      c.word = std::uint32_t(gx % kSteps) | (std::uint32_t(gy % kSteps) << 16);
      c.cell = tiled(c.ix, c.iy);
      __builtin_prefetch(&cell_[c.cell]);
    }
    for (Candidate& c : batch)
      if (live(c.cell)) {
        c.x = position(c.ix, c.iy, c.word);
        prefetch_neighbourhood(c.ix, c.iy);
      }
    for (const Candidate& c : batch)
      if (!add_or_reject(c, failures, max_consecutive_failures)) return;
  }
}

// Near saturation: candidates uniform over the live cells, from a list of them in grid order
// (dead ones are dropped from it lazily, so that a kill touches only the grid near its point).
void RandomSequentialAddition::fill_from_live_cells(std::size_t max_consecutive_failures,
                                                    std::size_t& failures, RandomStream& random) {
  std::vector<std::size_t> listed;
  listed.reserve(live_count_);
  for (std::size_t cell = 0; cell < cell_.size(); ++cell)
    if (live(cell)) listed.push_back(cell);
  auto& engine = random.engine();
  std::uniform_int_distribution<std::uint32_t> offset(0, kSteps - 1);
  std::array<Candidate, kBatch> batch;
  std::array<std::size_t, kBatch> slot;
  while (live_count_ > 0 && failures < max_consecutive_failures) {
    const double p_live = double(live_count_) / double(cells_);
    std::geometric_distribution<long long> dead_draws(p_live);
    // Drop the dead cells once they make up half of the list (one sequential pass).
    if (listed.size() > 2 * live_count_ + kBatch)
      listed.erase(std::remove_if(listed.begin(), listed.end(),
                                  [&](std::size_t cell) { return !live(cell); }),
                   listed.end());
    // Two stages, so that the list and grid reads of the whole batch are in flight together.
    for (std::size_t& k : slot) {
      k = std::uniform_int_distribution<std::size_t>(0, listed.size() - 1)(engine);
      __builtin_prefetch(&listed[k]);
    }
    for (std::size_t k : slot) __builtin_prefetch(&cell_[listed[k]]);
    for (int b = 0; b < kBatch; ++b) {
      std::size_t k = slot[std::size_t(b)];
      for (;;) {
        if (k >= listed.size())
          k = std::uniform_int_distribution<std::size_t>(0, listed.size() - 1)(engine);
        if (live(listed[k])) break;
        listed[k] = listed.back();
        listed.pop_back();
        k = std::uniform_int_distribution<std::size_t>(0, listed.size() - 1)(engine);
      }
      Candidate& c = batch[std::size_t(b)];
      c.dead_draws = dead_draws(engine);
      c.cell = listed[k];
      const std::size_t tile = c.cell >> 6, within = c.cell & 63;
      c.ix = long(tile % std::size_t(tiles_x_)) * 8 + long(within & 7);
      c.iy = long(tile / std::size_t(tiles_x_)) * 8 + long(within >> 3);
      const std::uint32_t ux = offset(engine), uy = offset(engine);
      c.word = ux | (uy << 16);
      c.x = position(c.ix, c.iy, c.word);
      prefetch_neighbourhood(c.ix, c.iy);
    }
    // A cell killed since the batch was drawn is a certain rejection, as in plain RSA.
    for (const Candidate& c : batch)
      if (!add_or_reject(c, failures, max_consecutive_failures)) return;
  }
}

}  // namespace forcechain::mesh
