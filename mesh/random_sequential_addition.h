#pragma once
// Random sequential addition (RSA) of points with a rejection distance s in a 2D or 3D box
// (physics.md §2): candidates uniform in the box, each kept if it is ≥ s from every point kept
// before it, until a given number of consecutive rejections.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "core/random.h"
#include "core/vec.h"

namespace forcechain::mesh {

/// RSA over a cell grid, O(N). The cells partition the box exactly, with sides ≤ s/√dim (and
/// below the closest distance between forced points), so each holds at most one point.
///
/// Why the grid is one word per cell: RSA over a large box is bound by random reads of the
/// grid (each candidate reads the 5 × 5 cells around it in 2D, 5 × 5 × 5 in 3D), and on the
/// project's VM the cost per candidate grew with the grid's size (2D: 0.09-0.13 µs at 69k
/// points, 5 MB of grid and lists; 0.34-0.50 µs at 1.04M points, 80 MB). A word (32 bits in 2D,
/// 64 in 3D) holds either the cell's point, as 16-bit offsets in the cell per axis, or a state
/// in the last axis's field (empty and live, empty and dead, a forced point). So candidates are
/// drawn on a grid of 65534 positions per cell and axis (uniform on it, exactly), and the points
/// kept are those positions: a step of 1.1e-5 of the spacing.
///
/// A cell is dead once a single point covers it entirely (all its corners closer than s):
/// every candidate there is a certain rejection. While at least a quarter of the cells are
/// live, candidates are drawn uniform in the box (plain RSA; one in a dead cell is rejected
/// without a distance test). Below that they are drawn from a list of the live cells, and the
/// number of candidates plain RSA would have drawn in dead cells meanwhile is drawn from its
/// geometric distribution and counted as rejections. The points kept and the stopping rule have
/// the distribution of plain RSA in both.
template <int dim>
class RandomSequentialAddition {
 public:
  RandomSequentialAddition(const Box<dim>& box, double spacing,
                           const std::array<long, dim>& edge_segments, double closest_forced);

  /// Places a point without the distance test (edge, face and rim points), kept exactly.
  void force_insert(const Vec<dim>& x);

  /// Adds candidates until `max_consecutive_failures` consecutive rejections (or no live cell).
  void fill(std::size_t max_consecutive_failures, RandomStream& random);

  const std::vector<Vec<dim>>& points() const { return points_; }

  /// Candidates come from the list of live cells once fewer than this fraction of the cells
  /// are live (default 1/4; 0: never; above 1: from the start). Either way is plain RSA's
  /// distribution; this only moves the cost.
  void set_list_sampling_below(double live_fraction) { list_below_ = live_fraction; }

 private:
  using Word = std::conditional_t<dim == 2, std::uint32_t, std::uint64_t>;  // one cell
  using Index = std::array<long, dim>;
  struct Candidate;
  bool live(std::size_t cell) const;
  std::size_t tiled(const Index& i) const;
  Index untiled(std::size_t cell) const;
  Vec<dim> position(const Index& i, Word word) const;
  void prefetch_neighbourhood(const Index& i) const;
  bool is_free(const Candidate& candidate) const;
  void insert(const Index& i, Word word, const Vec<dim>& x);
  bool add_or_reject(const Candidate& candidate, std::size_t& failures,
                     std::size_t max_consecutive_failures);
  void fill_from_box(std::size_t max_consecutive_failures, std::size_t& failures,
                     RandomStream& random);
  void fill_from_live_cells(std::size_t max_consecutive_failures, std::size_t& failures,
                            RandomStream& random);

  Box<dim> box_;
  double s2_;
  double list_below_ = 0.25;
  Index n_{}, reach_{}, tiles_{};
  std::array<double, dim> h_{};
  std::size_t cells_ = 0, live_count_ = 0;
  std::vector<Word> cell_;  // per cell, in tiles of 64 cells (8 × 8, 4 × 4 × 4): point or state
  std::unordered_map<std::size_t, Vec<dim>> forced_;  // cell -> its forced point
  std::vector<Vec<dim>> points_;
};

}  // namespace forcechain::mesh
