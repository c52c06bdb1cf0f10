#pragma once
// Lattice construction (physics.md §2 "Lattice"): regular triangular or random points with a
// rejection distance, Delaunay bonds, Voronoi volumes and facets clipped to the box.
// No CGAL here: the triangulation lives in lattice_builder.cpp.
#include <cstddef>

#include "core/lattice_geometry.h"
#include "core/progress.h"
#include "core/random.h"
#include "core/vec.h"
#include "mesh/solid_domain.h"

namespace forcechain::mesh {

enum class LatticeType { triangular, random };
/// Saturated random sequential addition with rejection distance s gives Delaunay edges of
/// mean length ≈ 1.45 s (measured 1.45 on 1M points; 1.41 on 15k, where the evenly spaced edge
/// points weigh more): how a mean bond length asked for becomes a rejection distance, and the
/// spacing of the points placed on a circle.
constexpr double random_mean_bond_over_spacing = 1.45;

/// The lattice's domain inside its box (2D): the box; the box less a circular hole at its
/// centre; the disk at the box centre.
enum class LatticeShape { box, plate_with_hole, disk };

struct LatticeParameters {
  LatticeType type = LatticeType::random;
  // Regular lattice: the bond length h. Random lattice: the rejection (minimum) distance
  // between points [m].
  double spacing = 0;
  // Random lattice: random sequential addition stops after this many consecutive rejections.
  std::size_t max_consecutive_failures = 2000;
  // Out-of-plane thickness t in 2D [m]: the built lattice's LatticeGeometry::thickness, which
  // its bond areas and facet inertias include.
  double thickness = 1;
  LatticeShape shape = LatticeShape::box;
  double radius = 0;                      // of the hole or the disk [m]
  double load_arc = 0.10471975511965977;  // disk: half-angle of the top and bottom sets [rad]
  // Random lattice in a box: the solid of a cemented packing to conform to (solid_domain.h),
  // or none (the box's lattice, cut at the pores later by the labelling).
  const SolidDomain* solid = nullptr;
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
///
/// Circular shapes (2D). Random lattice: points are first placed on the circle too (an even
/// number, one at the top and one at the bottom, spaced ≤ 1.45 spacing: the interior's mean
/// bond length, so that the rim is no stiffer than the bulk), the box is filled around
/// them, and the points outside the domain dropped (so the domain is saturated up to its
/// boundary). Triangular lattice: the points outside the domain are dropped (a staircase
/// boundary). Cells at the circle are bounded by the radial images of the points near it
/// (r → 2R − r); node volumes and facets are those cells and facets cut by the circle (exact
/// circular segments), so Σ V^a falls short of the domain's area by domain_volume_error
/// (reported; the images do not bound the cells exactly). node_cell keeps the uncut polygon.
/// Sets: a plate adds "hole" (the nodes whose cells reach into the hole) and "corner-right"
/// (the bottom node of largest x); a disk has "rim" (cells reaching outside the circle),
/// "top" and "bottom" (the rim nodes within load_arc of the vertical axis) and "corner" (the
/// lowest rim node).
/// Conforming to a solid (random lattice, box shape): points are first placed on the solid's
/// outline too (spaced ≤ 1.45 spacing, as on a circle), the box is filled around them, the
/// points of the pores within two spacings of the outline dropped, and the cells of the
/// solid's points within two spacings of it bounded by their mirror images across it (the
/// nearest point of the outline); node volumes and facets are those cells and facets cut by
/// the solid, so that the pores' nodes (labelled void later) hold none of it, and
/// domain_volume_error is Σ V^a / solid area − 1 (the domain stays the box).
/// Periodic boxes are not supported yet (InputError).
template <int dim>
LatticeGeometry<dim> build_lattice(const Box<dim>& box, const LatticeParameters& parameters,
                                   RandomStream& random, const Reporter& reporter = Reporter(true));

/// Mean of bond_length (0 for a lattice without bonds): the resolution measure of physics.md §2.
template <int dim>
double mean_bond_length(const LatticeGeometry<dim>& lattice);

}  // namespace forcechain::mesh
