#pragma once
// What the 2D and 3D lattice builders share (mesh/ only; no CGAL): the points along the box's
// edges, the checks of the parameters, the box's boundary sets and the report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "mesh/lattice_builder.h"

namespace forcechain::mesh::detail {

/// Segments of an edge of length L with points spaced ≤ s: ⌈L/s⌉, at least 1.
inline long edge_segments(double length, double spacing) {
  return std::max<long>(1, static_cast<long>(std::ceil(length / spacing - 1e-9)));
}

/// Point i of the n + 1 points spaced evenly from lo to hi (both ends exactly).
inline double edge_coordinate(double lo, double extent, double hi, long i, long n) {
  return i == n ? hi : lo + extent * double(i) / double(n);
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// InputError unless the spacing, the box, the thickness and the trial count make a lattice.
template <int dim>
void check_parameters(const Box<dim>& box, const LatticeParameters& p);

/// The sets of the box's faces, "bottom", "top" (the last axis), "left", "right" (x) and in 3D
/// "front", "back" (y) (the
/// nodes within 1e-12 spacing of each face, present even if empty), "corner" and
/// "corner-right" (corner_node; absent without bottom nodes).
template <int dim>
void fill_box_sets(LatticeGeometry<dim>& lattice, double spacing);

/// Takes the points as the lattice's nodes, every one matrix, in no particle or bridge.
template <int dim>
void set_matrix_nodes(LatticeGeometry<dim>& lattice, std::vector<Vec<dim>> points);

/// One line through the reporter: the type, the counts, the mean bond length, the smallest
/// facet and the times.
template <int dim>
void report_lattice(const Reporter& reporter, const LatticeParameters& p,
                    const LatticeGeometry<dim>& lattice, double seconds_points,
                    double seconds_total, const std::string& extra = "");

}  // namespace forcechain::mesh::detail
