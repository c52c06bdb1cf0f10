#pragma once
// A packing: particle centres and radii in a box (physics.md §1).
#include <string>
#include <vector>

#include "core/vec.h"

namespace forcechain {

template <int dim>
struct Packing {
  Box<dim> box;
  std::vector<Vec<dim>> center;
  std::vector<double> radius;
  std::vector<int> id;     // optional: empty, or one per particle (e.g. from an imported file)
  std::vector<int> label;  // optional: material/type label per particle

  std::size_t size() const { return center.size(); }
  void add(const Vec<dim>& c, double r) {
    center.push_back(c);
    radius.push_back(r);
  }
  /// Σ particle volumes (areas in 2D per unit thickness).
  double solid_volume() const;
  /// Solid fraction ρ^p = solid volume / box volume.
  double solid_fraction() const;
  double min_radius() const;
  double max_radius() const;
};

/// A pair of particles whose surfaces are within `gap` of each other (negative: overlap).
struct ParticlePair {
  int i, j;
  double gap;  // |c_i − c_j| − r_i − r_j  [m]
};

/// All pairs with gap ≤ max_gap, found with a uniform cell grid (O(N) for bounded size
/// ratio; the cell size follows the largest particle). Pairs are i < j, sorted. On periodic
/// axes the gap is that of the nearest periodic copy: a caller that needs the branch vector
/// must take the nearest copy too.
template <int dim>
std::vector<ParticlePair> near_pairs(const Packing<dim>& packing, double max_gap);

struct OverlapReport {
  std::size_t overlapping_pairs = 0;
  double max_relative_overlap = 0;  // max over pairs of −gap / min(r_i, r_j)
  int worst_i = -1, worst_j = -1;
};

/// Pairs that overlap by more than `tolerance`·min(r_i, r_j).
template <int dim>
OverlapReport find_overlaps(const Packing<dim>& packing, double tolerance = 1e-9);

/// Validates a packing read from outside: finite coordinates, positive radii, centres in the
/// box. Throws InputError naming `source` and the first bad particle.
template <int dim>
void validate_packing(const Packing<dim>& packing, const std::string& source);

}  // namespace forcechain
