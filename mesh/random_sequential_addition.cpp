#include "mesh/random_sequential_addition.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace forcechain::mesh {

namespace {

// Candidate positions per cell and axis: offsets 0 … kSteps − 1, so that the last axis's field
// of a word is below 0xFFFE for a point and the states below can use 0xFFFE and 0xFFFF.
constexpr std::uint32_t kSteps = 65534;
constexpr int kBatch = 32;  // candidates whose grid reads are in flight together

template <int dim>
using Word = std::conditional_t<dim == 2, std::uint32_t, std::uint64_t>;
template <int dim>
constexpr int kStateShift = 16 * (dim - 1);  // the last axis's field holds the state
template <int dim>
constexpr Word<dim> kEmptyLive = Word<dim>(0xFFFFu) << kStateShift<dim>;
template <int dim>
constexpr Word<dim> kEmptyDead = kEmptyLive<dim> | 1u;
template <int dim>
constexpr Word<dim> kForced = Word<dim>(0xFFFEu) << kStateShift<dim>;  // the point is in forced_

template <int dim>
bool holds_drawn_point(Word<dim> word) {
  return (word >> kStateShift<dim>) < 0xFFFEu;
}

// Uniform on 0 … range − 1, exactly (Lemire's multiply-and-reject: no division per draw).
std::uint64_t uniform_below(std::mt19937_64& engine, std::uint64_t range) {
  unsigned __int128 m = static_cast<unsigned __int128>(engine()) * range;
  if (std::uint64_t(m) < range) {
    const std::uint64_t threshold = (0 - range) % range;
    while (std::uint64_t(m) < threshold) m = static_cast<unsigned __int128>(engine()) * range;
  }
  return std::uint64_t(m >> 64);
}

// Calls f(j) for every index j of the block lo ≤ j ≤ hi, the last axis outermost; stops at the
// first f that returns false (and returns false then).
template <int dim, class F>
bool for_each_in_block(const std::array<long, dim>& lo, const std::array<long, dim>& hi, F&& f) {
  std::array<long, dim> j;
  if constexpr (dim == 2) {
    for (j[1] = lo[1]; j[1] <= hi[1]; ++j[1])
      for (j[0] = lo[0]; j[0] <= hi[0]; ++j[0])
        if (!f(j)) return false;
  } else {
    for (j[2] = lo[2]; j[2] <= hi[2]; ++j[2])
      for (j[1] = lo[1]; j[1] <= hi[1]; ++j[1])
        for (j[0] = lo[0]; j[0] <= hi[0]; ++j[0])
          if (!f(j)) return false;
  }
  return true;
}

}  // namespace

template <int dim>
struct RandomSequentialAddition<dim>::Candidate {
  long long dead_draws = 0;  // plain-RSA draws in dead cells before this one (list sampling)
  Index i{};
  std::size_t cell = 0;
  Word word = 0;
  Vec<dim> x;
};

template <int dim>
RandomSequentialAddition<dim>::RandomSequentialAddition(const Box<dim>& box, double spacing,
                                                        const std::array<long, dim>& edge_segments,
                                                        double closest_forced)
    : box_(box), s2_(spacing * spacing) {
  const Vec<dim> extent = box.extent();
  const double cell =
      (closest_forced < spacing ? 0.999 * closest_forced : spacing) / std::sqrt(double(dim));
  for (int d = 0; d < dim; ++d) {
    n_[d] = std::max(static_cast<long>(std::ceil(extent[d] / cell)), edge_segments[d] + 1);
    h_[d] = extent[d] / double(n_[d]);
    reach_[d] = static_cast<long>(std::ceil(spacing / h_[d]));
  }
  // Storage in tiles of 64 cells (8 × 8 in 2D, 4 × 4 × 4 in 3D: 256 or 512 bytes): a
  // candidate's neighbourhood lies on a few cache lines of a few tiles. Padding cells are dead.
  constexpr long side = dim == 2 ? 8 : 4;
  std::size_t tiles = 1;
  for (int d = 0; d < dim; ++d) {
    tiles_[d] = (n_[d] + side - 1) / side;
    tiles *= std::size_t(tiles_[d]);
  }
  cell_.assign(tiles * 64, kEmptyDead<dim>);
  Index lo{}, hi;
  for (int d = 0; d < dim; ++d) hi[d] = n_[d] - 1;
  for_each_in_block<dim>(lo, hi, [&](const Index& j) {
    cell_[tiled(j)] = kEmptyLive<dim>;
    return true;
  });
  cells_ = 1;
  for (int d = 0; d < dim; ++d) cells_ *= std::size_t(n_[d]);
  live_count_ = cells_;
}

template <int dim>
bool RandomSequentialAddition<dim>::live(std::size_t cell) const {
  return cell_[cell] == kEmptyLive<dim>;
}

template <int dim>
std::size_t RandomSequentialAddition<dim>::tiled(const Index& i) const {
  constexpr int bits = dim == 2 ? 3 : 2;  // log2 of the tile's side
  long tile = 0, within = 0;
  for (int d = dim - 1; d >= 0; --d) {
    tile = tile * tiles_[d] + (i[d] >> bits);
    within = (within << bits) + (i[d] & ((1L << bits) - 1));
  }
  return std::size_t((tile << 6) + within);
}

template <int dim>
typename RandomSequentialAddition<dim>::Index RandomSequentialAddition<dim>::untiled(
    std::size_t cell) const {
  constexpr int bits = dim == 2 ? 3 : 2;
  std::size_t tile = cell >> 6, within = cell & 63;
  Index i;
  for (int d = 0; d < dim; ++d) {
    i[d] = long(tile % std::size_t(tiles_[d])) * (1L << bits) +
           long(within & ((std::size_t(1) << bits) - 1));
    tile /= std::size_t(tiles_[d]);
    within >>= bits;
  }
  return i;
}

template <int dim>
Vec<dim> RandomSequentialAddition<dim>::position(const Index& i, Word word) const {
  // The middle of the offset's step: never on a cell face, so a point's cell is its own.
  Vec<dim> x;
  for (int d = 0; d < dim; ++d)
    x[d] = box_.min[d] +
           (double(i[d]) + (double((word >> (16 * d)) & 0xFFFFu) + 0.5) / double(kSteps)) * h_[d];
  return x;
}

template <int dim>
void RandomSequentialAddition<dim>::force_insert(const Vec<dim>& x) {
  Index c;
  for (int d = 0; d < dim; ++d)
    c[d] =
        std::clamp<long>(static_cast<long>(std::floor((x[d] - box_.min[d]) / h_[d])), 0, n_[d] - 1);
  const std::size_t cell = tiled(c);
  if (cell_[cell] != kEmptyLive<dim> && cell_[cell] != kEmptyDead<dim>)
    throw std::logic_error("lattice: two points in one sampling cell");
  forced_.emplace(cell, x);
  insert(c, kForced<dim>, x);
}

template <int dim>
void RandomSequentialAddition<dim>::insert(const Index& i, Word word, const Vec<dim>& x) {
  const std::size_t cell = tiled(i);
  if (live(cell)) --live_count_;
  cell_[cell] = word;
  points_.push_back(x);
  // Kill the cells that this point's ball covers entirely: every point of a cell whose corners
  // are all closer than s is closer than s.
  Index lo, hi;
  for (int d = 0; d < dim; ++d) {
    lo[d] = std::max(0L, i[d] - reach_[d]);
    hi[d] = std::min(n_[d] - 1, i[d] + reach_[d]);
  }
  for_each_in_block<dim>(lo, hi, [&](const Index& j) {
    const std::size_t other = tiled(j);
    if (!live(other)) return true;
    double farthest = 0;  // the squared distance to the cell's farthest corner
    for (int d = 0; d < dim; ++d) {
      const double a = box_.min[d] + double(j[d]) * h_[d] - x[d], b = a + h_[d];
      farthest += std::max(a * a, b * b);
    }
    if (farthest < s2_) {
      cell_[other] = kEmptyDead<dim>;
      --live_count_;
    }
    return true;
  });
}

template <int dim>
void RandomSequentialAddition<dim>::prefetch_neighbourhood(const Index& i) const {
  Index lo, hi;
  for (int d = 0; d < dim; ++d) {
    lo[d] = std::max(0L, i[d] - reach_[d]);
    hi[d] = std::min(n_[d] - 1, i[d] + reach_[d]);
  }
  // The two ends of every row along x.
  const long x0 = lo[0], x1 = hi[0];
  hi[0] = lo[0];
  for_each_in_block<dim>(lo, hi, [&](Index j) {
    j[0] = x0;
    __builtin_prefetch(&cell_[tiled(j)]);
    j[0] = x1;
    __builtin_prefetch(&cell_[tiled(j)]);
    return true;
  });
}

template <int dim>
bool RandomSequentialAddition<dim>::is_free(const Candidate& candidate) const {
  constexpr int last = dim - 1;
  const Index& i = candidate.i;
  Index lo, hi;
  for (int d = 0; d < dim; ++d) {
    lo[d] = std::max(0L, i[d] - reach_[d]);
    hi[d] = std::min(n_[d] - 1, i[d] + reach_[d]);
  }
  const auto clear = [&](const Index& j) {
    const std::size_t cell = tiled(j);
    const Word word = cell_[cell];
    if (holds_drawn_point<dim>(word)) return (position(j, word) - candidate.x).squaredNorm() >= s2_;
    if (word == kForced<dim>) return (forced_.at(cell) - candidate.x).squaredNorm() >= s2_;
    return true;
  };
  // Nearest rows (2D) or layers (3D) first: most candidates are rejected by a close point.
  for (long offset = 0; offset <= reach_[last]; ++offset)
    for (long j : {i[last] - offset, i[last] + offset}) {
      if (j < lo[last] || j > hi[last] || (offset == 0 && j != i[last])) continue;
      Index slab_lo = lo, slab_hi = hi;
      slab_lo[last] = slab_hi[last] = j;
      if (!for_each_in_block<dim>(slab_lo, slab_hi, clear)) return false;
      if (offset == 0) break;
    }
  return true;
}

template <int dim>
void RandomSequentialAddition<dim>::fill(std::size_t max_consecutive_failures,
                                         RandomStream& random) {
  std::size_t failures = 0;
  fill_from_box(max_consecutive_failures, failures, random);
  if (failures < max_consecutive_failures)
    fill_from_live_cells(max_consecutive_failures, failures, random);
}

// The candidate's draws in dead cells, then the candidate itself (one in a dead cell is a
// certain rejection); false once the rejections in a row reach `max_consecutive_failures`.
template <int dim>
bool RandomSequentialAddition<dim>::add_or_reject(const Candidate& c, std::size_t& failures,
                                                  std::size_t max_consecutive_failures) {
  failures += std::size_t(c.dead_draws);
  if (failures >= max_consecutive_failures) return false;
  if (live(c.cell) && is_free(c)) {
    insert(c.i, c.word, c.x);
    failures = 0;
    return true;
  }
  return ++failures < max_consecutive_failures;
}

// Plain RSA: every candidate uniform in the box. Drawing a batch ahead changes nothing (the
// draws do not depend on the points), and lets its grid reads overlap.
template <int dim>
void RandomSequentialAddition<dim>::fill_from_box(std::size_t max_consecutive_failures,
                                                  std::size_t& failures, RandomStream& random) {
  auto& engine = random.engine();
  std::array<std::uint64_t, dim> positions;
  for (int d = 0; d < dim; ++d) positions[d] = std::uint64_t(n_[d]) * kSteps;
  std::array<Candidate, kBatch> batch;
  while (failures < max_consecutive_failures &&
         double(live_count_) >= double(cells_) * list_below_) {
    // Two stages: the cells of the whole batch, then the neighbourhoods of the live ones.
    for (Candidate& c : batch) {
      c.word = 0;
      for (int d = 0; d < dim; ++d) {
        const std::uint64_t g = uniform_below(engine, positions[d]);
        c.i[d] = long(g / kSteps);
        c.word |= Word(g % kSteps) << (16 * d);
      }
      c.cell = tiled(c.i);
      __builtin_prefetch(&cell_[c.cell]);
    }
    for (Candidate& c : batch)
      if (live(c.cell)) {
        c.x = position(c.i, c.word);
        prefetch_neighbourhood(c.i);
      }
    for (const Candidate& c : batch)
      if (!add_or_reject(c, failures, max_consecutive_failures)) return;
  }
}

// Near saturation: candidates uniform over the live cells, from a list of them in grid order
// (dead ones are dropped from it lazily, so that a kill touches only the grid near its point).
template <int dim>
void RandomSequentialAddition<dim>::fill_from_live_cells(std::size_t max_consecutive_failures,
                                                         std::size_t& failures,
                                                         RandomStream& random) {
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
      c.i = untiled(c.cell);
      c.word = 0;
      for (int d = 0; d < dim; ++d) c.word |= Word(offset(engine)) << (16 * d);
      c.x = position(c.i, c.word);
      prefetch_neighbourhood(c.i);
    }
    // A cell killed since the batch was drawn is a certain rejection, as in plain RSA.
    for (const Candidate& c : batch)
      if (!add_or_reject(c, failures, max_consecutive_failures)) return;
  }
}

template class RandomSequentialAddition<2>;
template class RandomSequentialAddition<3>;

}  // namespace forcechain::mesh
