#pragma once
// A conforming simplex mesh of a cemented packing's geometry for the continuum (design.md:
// mesh/ → SimplexMesh<dim>; issue 5 "heterogeneous composite"): the particles and the
// cementing bridges of the lattice stage as labelled subdomains, the pores left out. Plain
// data here; CGAL (constrained Delaunay triangulation and Delaunay refinement) stays in the
// .cpp.
#include <array>
#include <cstddef>
#include <vector>

#include "core/lattice_geometry.h"
#include "core/packing.h"
#include "core/vec.h"

namespace forcechain::mesh {

template <int dim>
struct SimplexMesh {
  Box<dim> box;
  std::vector<Vec<dim>> vertex;
  std::vector<std::array<int, dim + 1>> cell;  // counter-clockwise in 2D
  std::vector<NodePhase> cell_phase;           // particle or matrix (pores are not meshed)
  // A particle cell in the overlap of two particles' outlines: their contact (the lattice's
  // interface bonds join two particles there).
  std::vector<bool> cell_is_contact;
  std::vector<int> cell_particle;  // particle index, or −1 in the matrix
  std::vector<int> cell_bridge;    // index into the bridges, or −1 in a particle

  std::size_t cells() const { return cell.size(); }
  double cell_volume(std::size_t c) const;
  /// Σ of the cells' areas (2D) of one phase.
  double phase_volume(NodePhase phase) const;
};

struct CompositeMeshParameters {
  double cell_size = 0;  // upper bound on the triangles' edge length [m]
  // Shape bound B = 1/(4 sin²θ_min) of Delaunay refinement: 0.125 ↔ θ_min ≈ 20.7°.
  double shape_bound = 0.125;
  int min_circle_segments = 12;        // a particle's outline has at least this many edges
  std::size_t max_vertices = 4000000;  // refinement stops with a NumericalError beyond this
};

struct CompositeMeshReport {
  std::size_t vertices = 0, cells = 0;
  std::size_t particle_cells = 0, matrix_cells = 0;
  std::size_t contact_cells = 0;  // particle cells in two outlines' overlap
  double contact_volume = 0;
  std::size_t removed_cells = 0;  // floating pieces (not edge-connected to the anchor)
  double removed_volume = 0;
  double particle_volume = 0, matrix_volume = 0;  // of the kept cells [m²]
  // (meshed particle area − exact Σ disk ∩ box) / exact, before the floating pieces go: the
  // outlines are polygons of the disks' area (overlaps counted twice in the exact sum).
  double particle_volume_error = 0;
  double matrix_volume_fraction = 0;  // kept matrix area / box area
  double min_angle = 0;               // smallest angle of a triangle [rad]
};

/// Meshes the box of `box` (2D): every particle's disk as a polygon of equal area with edges
/// of about cell_size, the bridges of the lattice stage (pairs `bridge_pairs`, half-width
/// w·min(R_i, R_j) about the segment between the centres, outside both particles: physics.md
/// §2 "Cementing matrix") with their sides as constraints, then Delaunay refinement to
/// cell_size and the shape bound. A triangle is particle i if its centroid lies in particle
/// i's polygon (the smallest power distance where polygons overlap, the cell then marked as
/// a contact), matrix if in a bridge,
/// and a pore otherwise (dropped). Only the triangles edge-connected to the one nearest to
/// `anchor` are kept (a piece joined by a vertex alone would hinge). Throws InputError for a
/// non-positive cell size, NumericalError if refinement exceeds max_vertices.
SimplexMesh<2> build_composite_mesh(const Packing<2>& packing, const Box<2>& box,
                                    const std::vector<std::array<int, 2>>& bridge_pairs,
                                    double width_factor, const Vec<2>& anchor,
                                    const CompositeMeshParameters& parameters,
                                    CompositeMeshReport* report = nullptr);

/// For each point, a point inside the mesh's cells: the point itself if a cell holds it,
/// else the nearest point of the nearest cell moved by 1e-9 of that cell's size toward its
/// centroid (a lattice node between a disk and its polygon, or on a pore's edge). The cell
/// that holds it goes to `cell_of_point` when given.
std::vector<Vec<2>> points_in_mesh(const SimplexMesh<2>& mesh, const std::vector<Vec<2>>& points,
                                   std::vector<int>* cell_of_point = nullptr);

}  // namespace forcechain::mesh
