#pragma once
// Lattice construction (physics.md §2 "Lattice"): regular (triangular in 2D, FCC in 3D) or
// random points with a rejection distance, Delaunay bonds, Voronoi volumes and facets clipped
// to the box. No CGAL here: the triangulations live in lattice_builder.cpp (2D) and
// lattice_builder_3d.cpp (3D).
#include <cstddef>

#include "core/lattice_geometry.h"
#include "core/progress.h"
#include "core/random.h"
#include "core/vec.h"
#include "mesh/solid_domain.h"

namespace forcechain::mesh {

/// triangular: 2D only (bond length h); fcc: 3D only (face-centred cubic, nearest-neighbour
/// distance h, cube axes along x, y, z).
enum class LatticeType { triangular, random, fcc };
/// Saturated random sequential addition with rejection distance s gives Delaunay edges of
/// mean length ≈ 1.45 s (measured 1.45 on 1M points; 1.41 on 15k, where the evenly spaced edge
/// points weigh more): how a mean bond length asked for becomes a rejection distance, and the
/// spacing of the points placed on a circle.
constexpr double random_mean_bond_over_spacing = 1.45;
/// The same in 3D (saturated RSA on the faces and in the bulk, the degenerate Delaunay edges
/// left out), measured in a unit cube: 1.509 on 698k points (s = 0.00933), 1.506 on 202k
/// (s = 0.0142); 1.473 on 10k (s = 0.04), where the bonds at the box's faces, shorter on
/// average, weigh more.
constexpr double random_mean_bond_over_spacing_3d = 1.51;
/// The ratio for the lattice's dimension.
template <int dim>
constexpr double random_mean_bond_over_spacing_of =
    dim == 2 ? random_mean_bond_over_spacing : random_mean_bond_over_spacing_3d;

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
  // Random lattice in a box (2D): the solid of a cemented packing to conform to
  // (solid_domain.h), or none (the box's lattice, cut at the pores later by the labelling).
  // Must be null in 3D.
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
/// boundary_nodes: "bottom", "top", "left", "right" (nodes exactly on those faces),
/// "corner" (the bottom node of smallest x) and "corner-right" (the bottom node of largest x).
///
/// 3D (the box only; z is vertical). Random lattice: the corners, points along the 12 edges
/// (spaced L/⌈L/spacing⌉), on each face a 2D random sequential addition seeded by its edges'
/// points, then the interior by 3D random sequential addition, each stage until
/// `max_consecutive_failures` consecutive rejections. FCC lattice: the sites from box.min, every
/// site in the box. Delaunay bonds (CGAL); the points near the faces are mirrored across the
/// faces, edges and corners, so that each cell is its Voronoi cell clipped to the box (cells of
/// nodes on a face are cut by its plane). Facets are the polygons of the circumcentres around
/// each Delaunay edge; Delaunay edges whose facet has an area ≤ 1e-12 spacing² (cospherical
/// points: every octahedron of the FCC lattice) are no bonds. Each node's polyhedron is in
/// node_cell_faces over cell_vertices; node_volume = Σ over its faces of area × distance to the
/// face / 3; each bond has its facet's area, centroid and second-moment tensor. Sets: also
/// "front" (y min) and "back" (y max), "bottom" and "top" being the z faces (z is vertical in
/// 3D); "corner" is the bottom node nearest the (x min, y min) edge (smallest x + y),
/// "corner-right" the one nearest the (x max, y min) edge (largest x − y).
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

/// The smallest facet relative to the mean bond length L̄: min bond_area / L̄² in 3D, min facet
/// length (bond_area / thickness) / L̄ in 2D; 0 without bonds. How close the lattice comes to a
/// degenerate bond (a facet that transmits next to nothing).
template <int dim>
double smallest_relative_facet(const LatticeGeometry<dim>& lattice);

/// The "corner" node among `bottom` (nodes of the bottom face): the one nearest the (x min,
/// y min) edge, smallest x (2D) or x + y (3D), the first such in the set; −1 if it is empty.
/// With `right`, the "corner-right" node: largest x (2D) or x − y (3D).
template <int dim>
int corner_node(const LatticeGeometry<dim>& lattice, const std::vector<int>& bottom,
                bool right = false);

}  // namespace forcechain::mesh
