#pragma once
// Verlet neighbour list from a hierarchical cell grid (physics.md §3: "cell lists with a
// Verlet skin; cost O(N) also for polydisperse packings"), in a periodic, deformable cell
// with an optional Lees–Edwards offset.
//
// Why hierarchical: one grid with cells sized by the largest particle makes a small particle
// check every particle in 3^dim big cells, i.e. O((d_max/d_min)^dim) candidates per particle
// in a dense polydisperse packing. Here particles are sorted into levels by interaction size
// s = 2r + skin, one level per factor 2 (as the RSA grid of core/packing_generation.cpp), each
// level with its own grid of cells at least as wide as its largest s. A particle looks for
// partners in its own level and the coarser ones only (a pair is found from its smaller
// particle), visiting at most 3^dim cells per level, each holding O(1) particles of that
// level: O(N · levels) work, levels = 1 + ⌈log2(s_max/s_min)⌉ (Ogarko & Luding, Comput. Phys.
// Commun. 183 (2012) 931). The grids are flat arrays filled by counting sort (cells with no
// particles cost one integer), their cell count capped at a few times the level's particle
// count so that memory stays O(N) for sparse levels.
#include <array>
#include <cstddef>
#include <vector>

#include "core/md_state.h"
#include "core/vec.h"

namespace forcechain::dem {

/// One candidate pair (core/md_state.h): i < j, and the periodic image of j that is within
/// reach of i. The branch vector is c_j + image_shift(image, box, offset) − c_i, with c the
/// positions given to build() (taken as they are, wrapped into the box or not) and the box
/// and offset of the current step (the images follow the cell as it deforms).
using forcechain::NeighbourPair;

/// Translation of the periodic image with counts n: Σ_d n_d L_d e_d, plus n_y·offset along
/// x (Lees–Edwards: the images above and below the cell, across the y faces, slide by the
/// shear offset along x). L = box.extent().
template <int dim>
inline Vec<dim> image_shift(const std::array<int, dim>& image, const Box<dim>& box,
                            double lees_edwards_offset = 0) {
  Vec<dim> shift = Vec<dim>::Zero();
  const Vec<dim> length = box.extent();
  for (int d = 0; d < dim; ++d) shift[d] = image[d] * length[d];
  shift[0] += image[1] * lees_edwards_offset;
  return shift;
}

/// Candidate pairs (surface gap < skin) of a set of spheres (disks in 2D), rebuilt when the
/// particles or the cell have moved enough to let a pair not in the list come into contact.
///
/// Periodic axes are those of the box; on them each pair is listed with the nearest image of
/// j, which is the only one within reach: build() requires every periodic extent to be at
/// least 2·(2 r_max + skin). A Lees–Edwards offset needs x and y periodic. Non-periodic axes
/// (walls, which are not particles) are spanned by the positions, wherever they are.
///
/// Output: a flat pair array sorted by (i, j), grouped by i (CSR: the pairs of i are
/// pairs()[row_begin(i) .. row_begin(i + 1))). For given inputs the list is the same on
/// every run (no hashing, no threads, no dependence on memory addresses).
template <int dim>
class NeighbourList {
 public:
  struct Parameters {
    double skin = 0;  // Verlet skin: pairs with gap < skin are listed [m]
  };

  explicit NeighbourList(const Parameters& parameters);

  /// Rebuilds the list for these particles in this cell. Throws InputError for a negative
  /// or non-finite skin, mismatched sizes, non-positive or non-finite radii, non-finite
  /// positions, a periodic extent below 2·(2 r_max + skin), or a Lees–Edwards offset without
  /// periodic x and y.
  void build(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
             const Box<dim>& box, double lees_edwards_offset = 0);

  /// True when a pair not in the list may now have gap < 0: when 2·max_i |c_i − c_i⁰| plus
  /// the largest move of a neighbouring image due to the cell (|ΔL| + |Δoffset|) exceeds
  /// the skin (c⁰, L⁰, offset⁰: as at the last build), or when there has been no build,
  /// the particle count or periodic axes changed. With the cell unchanged this is the
  /// standard criterion "some particle moved more than skin/2". Positions are compared as
  /// given: a caller that wraps a particle into the box moves it by a box length, so the
  /// list is rebuilt (as it must be: the images of its pairs changed). Radii that change
  /// are the caller's business (build again).
  bool needs_rebuild(const std::vector<Vec<dim>>& positions, const Box<dim>& box,
                     double lees_edwards_offset = 0) const;
  /// The same, for a cell unchanged since the last build.
  bool needs_rebuild(const std::vector<Vec<dim>>& positions) const;

  /// build() if needs_rebuild(); returns whether it rebuilt.
  bool update(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
              const Box<dim>& box, double lees_edwards_offset = 0);

  const std::vector<NeighbourPair<dim>>& pairs() const { return pairs_; }
  std::size_t size() const { return pairs_.size(); }
  /// CSR row start of particle i (i = particle count gives the end).
  std::size_t row_begin(int i) const { return row_begin_[i]; }

  const Parameters& parameters() const { return parameters_; }
  /// Candidate pairs whose distance was computed in the last build (the cost measure).
  std::size_t candidate_checks() const { return candidate_checks_; }
  /// Grid levels used in the last build.
  int levels() const { return levels_; }
  /// Builds since construction.
  std::size_t builds() const { return builds_; }

  /// Everything the list remembers, for checkpoints: a list restored with set_state() makes
  /// the same rebuild decisions and the same pairs as the one it was taken from.
  using State = NeighbourListState<dim>;
  State state() const;
  /// InputError when the state is inconsistent (row starts not matching the pairs).
  void set_state(const State& state);

 private:
  Parameters parameters_;
  std::vector<NeighbourPair<dim>> pairs_;
  std::vector<std::size_t> row_begin_;
  // State at the last build, for needs_rebuild().
  std::vector<Vec<dim>> reference_positions_;
  Box<dim> reference_box_;
  double reference_offset_ = 0;
  std::array<int, dim> reference_wrap_{};  // max over particles of |images wrapped| per axis
  bool built_ = false;
  std::size_t candidate_checks_ = 0;
  int levels_ = 0;
  std::size_t builds_ = 0;
};

}  // namespace forcechain::dem
