#pragma once
// Random sequential addition (RSA) of points with a rejection distance s in a 2D box
// (physics.md §2): candidates uniform in the box, each kept if it is ≥ s from every point kept
// before it, until a given number of consecutive rejections.
#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/random.h"
#include "core/vec.h"

namespace forcechain::mesh {

/// RSA over a cell grid, O(N). The cells partition the box exactly, with sides ≤ s/√2 (and
/// below the closest distance between forced points), so each holds at most one point.
///
/// Why the grid is one 32-bit word per cell: RSA over a large box is bound by random reads of
/// the grid (each candidate reads the 5 × 5 cells around it), and on the project's VM the
/// cost per candidate grew with the grid's size (0.09-0.13 µs at 69k points, 5 MB of grid and
/// lists; 0.34-0.50 µs at 1.04M points, 80 MB). A word holds either the cell's point, as 16-bit
/// offsets in the cell, or a state (empty and live, empty and dead, a forced point). So candidates
/// are drawn on a grid of 65534 × 65534 positions per cell (uniform on it, exactly), and the points
/// kept are those positions: a step of 1.1e-5 of the spacing.
///
/// A cell is dead once a single point covers it entirely (all four corners closer than s):
/// every candidate there is a certain rejection. While at least a quarter of the cells are
/// live, candidates are drawn uniform in the box (plain RSA; one in a dead cell is rejected
/// without a distance test). Below that they are drawn from a list of the live cells, and the
/// number of candidates plain RSA would have drawn in dead cells meanwhile is drawn from its
/// geometric distribution and counted as rejections. The points kept and the stopping rule have
/// the distribution of plain RSA in both.
class RandomSequentialAddition {
 public:
  RandomSequentialAddition(const Box<2>& box, double spacing,
                           const std::array<long, 2>& edge_segments, double closest_forced);

  /// Places a point without the distance test (edge and rim points), kept exactly.
  void force_insert(const Vec<2>& x);

  /// Adds candidates until `max_consecutive_failures` consecutive rejections (or no live cell).
  void fill(std::size_t max_consecutive_failures, RandomStream& random);

  const std::vector<Vec<2>>& points() const { return points_; }

  /// Candidates come from the list of live cells once fewer than this fraction of the cells
  /// are live (default 1/4; 0: never; above 1: from the start). Either way is plain RSA's
  /// distribution; this only moves the cost.
  void set_list_sampling_below(double live_fraction) { list_below_ = live_fraction; }

 private:
  struct Candidate;
  bool live(std::size_t cell) const;
  std::size_t tiled(long ix, long iy) const;
  Vec<2> position(long ix, long iy, std::uint32_t word) const;
  void prefetch_neighbourhood(long ix, long iy) const;
  bool is_free(const Candidate& candidate) const;
  void insert(long ix, long iy, std::uint32_t word, const Vec<2>& x);
  bool add_or_reject(const Candidate& candidate, std::size_t& failures,
                     std::size_t max_consecutive_failures);
  void fill_from_box(std::size_t max_consecutive_failures, std::size_t& failures,
                     RandomStream& random);
  void fill_from_live_cells(std::size_t max_consecutive_failures, std::size_t& failures,
                            RandomStream& random);

  Box<2> box_;
  double s2_;
  double list_below_ = 0.25;
  std::array<long, 2> n_{}, reach_{};
  std::array<double, 2> h_{};
  long tiles_x_ = 0;
  std::size_t cells_ = 0, live_count_ = 0;
  std::vector<std::uint32_t> cell_;                 // per cell, in 8 × 8 tiles: point or state
  std::unordered_map<std::size_t, Vec<2>> forced_;  // cell -> its forced point
  std::vector<Vec<2>> points_;
};

}  // namespace forcechain::mesh
