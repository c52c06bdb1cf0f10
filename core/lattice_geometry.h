#pragma once
// The lattice as the LEM sees it: nodes with phases and Voronoi volumes, bonds with lengths
// and Voronoi facets (physics.md §2). Plain data, no CGAL: every module can include it.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/vec.h"

namespace forcechain {

enum class NodePhase : int { void_space = 0, particle = 1, matrix = 2 };
enum class BondKind : int { particle = 1, matrix = 2, interface = 3 };

template <int dim>
struct LatticeGeometry {
  Box<dim> box;
  // Out-of-plane thickness t in 2D [m]; 1 in 3D. The one place it is kept: bond_area and
  // bond_facet_inertia include it, and the LEM's elements and node stresses read it here.
  double thickness = 1;

  // Nodes.
  std::vector<Vec<dim>> node_position;
  std::vector<NodePhase> node_phase;
  std::vector<int> node_particle;  // particle index, or −1
  std::vector<double> node_volume;  // Voronoi cell clipped to the box [m^dim]; ×t in 2D → area only
  // Voronoi cell of each node as a polygon (2D, counter-clockwise); empty in 3D.
  std::vector<std::vector<Vec<dim>>> node_cell;
  // 3D: each node's Voronoi cell clipped to the box as a polyhedron, in VTK's face stream
  // (VTK_POLYHEDRON): the number of faces, then for each face its number of vertices and their
  // indices into cell_vertices, ordered counter-clockwise seen from outside the cell. Shared
  // vertices keep it compact (a cell has about 14 faces of 5–6 vertices). Empty in 2D.
  std::vector<std::vector<int>> node_cell_faces;
  std::vector<Vec<dim>> cell_vertices;

  // Bonds (Delaunay edges or regular-lattice neighbours).
  std::vector<std::array<int, 2>> bond_nodes;
  std::vector<BondKind> bond_kind;
  std::vector<bool> bond_is_contact;  // interface bond joining two different particles
  std::vector<double> bond_length;    // |x_b − x_a| [m]
  std::vector<double> bond_area;      // Voronoi facet: length × t in 2D, polygon area in 3D [m²]
  std::vector<Vec<dim>> bond_facet_center;  // centroid of the Voronoi facet [m]
  std::vector<double>
      bond_facet_inertia;  // facet second moment about its centroid: 2D t·ℓ³/12 [m^4]
  // 3D: the facet polygon's second-moment tensor about its centroid, ∫ r⊗r dA with r in the
  // facet's plane, in the global frame [m^4]: its trace is the polar moment J, and its
  // eigenvectors in the plane are the facet's principal axes (the facet's normal is the bond's
  // direction, a Voronoi facet being normal to its Delaunay edge). bond_facet_inertia holds
  // its smaller principal value. Empty in 2D.
  std::vector<Mat<dim>> bond_facet_second_moment;
  // Length of the bond inside the particle outline of node a and of node b (0 for a node in no
  // particle; both |x_b − x_a| for a particle bond) [m]: where an interface or contact bond
  // crosses the outlines, for bonds of segments in series (lattice/series_bond.h). Where two
  // outlines overlap (a contact) the two lengths add up to more than the bond. Filled by the
  // phase labelling; empty on a lattice without particles.
  std::vector<std::array<double, 2>> bond_particle_length;

  // Cementing bridges (physics.md §2): the particle pairs they join, the common width factor w,
  // and for each matrix node the bridge it belongs to (index into bridge_pairs, or −1).
  std::vector<std::array<int, 2>> bridge_pairs;
  std::vector<int> node_bridge;
  double bridge_width_factor = 0;

  // Named sets of contour nodes: "bottom", "top" (the last axis: y in 2D, z in 3D), "left",
  // "right" (x), and in 3D "front", "back" (y min, y max).
  std::map<std::string, std::vector<int>> boundary_nodes;

  // The domain's volume when it is not the whole box (a plate with a hole, a disk; 2D: area),
  // 0 for the box; and the relative difference Σ V^a / domain volume − 1 of the Voronoi cells
  // (0 to rounding on a box; the cells are bounded by radial images at a circle, so a small
  // deficit remains there).
  // The circular shapes (mesh/lattice_builder.h), centred in the box: the hole's radius of a
  // plate, the disk's radius and its load arc (the half-angle of "top" and "bottom") [m, rad].
  double hole_radius = 0;
  double disk_radius = 0;
  double load_arc = 0;
  double domain_volume = 0;
  double domain_volume_error = 0;
  double volume() const { return domain_volume > 0 ? domain_volume : box.volume(); }

  std::size_t nodes() const { return node_position.size(); }
  std::size_t bonds() const { return bond_nodes.size(); }
};

}  // namespace forcechain
