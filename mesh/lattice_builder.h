#pragma once
// Lattice construction (physics.md §2 "Lattice"): regular triangular or random points with a
// rejection distance, Delaunay bonds, Voronoi volumes and facets clipped to the box.
// No CGAL here: the triangulation lives in lattice_builder.cpp.
#include <cstddef>

#include "core/progress.h"
#include "core/random.h"
#include "core/vec.h"
#include "mesh/lattice_geometry.h"

namespace forcechain::mesh {

enum class LatticeType { triangular, random };

struct LatticeParameters {
  LatticeType type = LatticeType::random;
  // Regular lattice: the bond length h. Random lattice: the rejection (minimum) distance
  // between points [m].
  double spacing = 0;
  // Random lattice: random sequential addition stops after this many consecutive rejections.
  std::size_t max_consecutive_failures = 2000;
  double thickness = 1;  // out-of-plane thickness t in 2D [m]
};

/// The lattice of the box: node positions, Voronoi cells, volumes (cell areas clipped to the
/// box, Σ = box volume) and Delaunay bonds with their Voronoi facets. Every node starts as
/// matrix with node_particle = −1, every bond as a matrix bond (phase_labelling.h relabels).
///
/// Random lattice: points are first placed on the box edges (corners included, spaced by
/// L/⌈L/spacing⌉ ≤ spacing), then added at random inside with the rejection distance
/// `spacing` until `max_consecutive_failures` consecutive rejections. Triangular lattice:
/// rows spaced h·√3/2 from y = min, odd rows shifted by h/2, every point inside the box.
/// Boundary cells are bounded by mirroring the points near each face across the faces and
/// corners. Nodes are in Hilbert order (locality for the assembly and the solver).
///
/// boundary_nodes: "bottom", "top", "left", "right" (nodes exactly on those faces) and
/// "corner" (the bottom node of smallest x). 3D throws InputError for now.
/// Periodic boxes are not supported yet (InputError).
template <int dim>
LatticeGeometry<dim> build_lattice(const Box<dim>& box, const LatticeParameters& parameters,
                                   RandomStream& random, const Reporter& reporter = Reporter(true));

/// Mean of bond_length (0 for a lattice without bonds): the resolution measure of physics.md §2.
template <int dim>
double mean_bond_length(const LatticeGeometry<dim>& lattice);

}  // namespace forcechain::mesh
