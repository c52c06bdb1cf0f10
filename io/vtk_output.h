#pragma once
// VTK XML files for ParaView (design.md, "Outputs of a run"): lattice.vtu, cells.vtu,
// particles.vtp, contacts.vtp and .pvd time series. Binary appended data (zlib), written to
// partial_path(path) and renamed when complete. 2D points get z = 0; vectors are padded to 3
// components and tensors to 3×3 (9 components, row-major) as ParaView expects.
// Array names are snake_case as in results.h5.
#include <map>
#include <string>
#include <vector>

#include "core/contact_network.h"
#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "core/packing.h"

namespace forcechain::io {

/// How the VTK files' binary data are compressed: none, LZ4 (fast, about 1.3× the size of
/// zlib's output) or zlib, at a level 1…9 (VTK's vtkDataCompressor levels). Every reader of
/// VTK 8 on (ParaView ≥ 5.5, so 5.11) reads all three. One setting for the process: the scene's
/// Output/VTK compression, for every VTK file the run writes (MD series included).
enum class VtkCompression { none, lz4, zlib };
void set_vtk_compression(VtkCompression compression, int level);

/// Bonds as VTK_LINE cells between the nodes.
/// Cell arrays: bond_kind, bond_length, and with a solution bond_force (3 comps, force of node b
/// on node a) and normal_force (−bond_force·e_ab: compression > 0, as in the contacts).
/// Point arrays: node_phase, node_particle, and with a solution displacement (3 comps),
/// rotation (1 comp in 2D, 3 in 3D) and node_stress (tensor, 9 comps).
template <int dim>
void write_lattice_vtu(const std::string& path, const LatticeGeometry<dim>& lattice,
                       const LatticeSolution<dim>* solution = nullptr);

/// The stress map: each node's Voronoi cell as a VTK_POLYGON (2D, lattice.node_cell) or a
/// VTK_POLYHEDRON (3D, lattice.node_cell_faces over lattice.cell_vertices), so that a ParaView
/// Slice through a 3D sample shows the stress on the cut plane.
/// Cell arrays: node_index, node_phase, node_particle, and with a solution node_stress
/// (tensor, 9 comps), its components stress_xx, stress_yy, stress_xy (2D) or stress_xx, _yy,
/// _zz, _xy, _xz, _yz (3D), and pressure (−tr σ / dim, compression > 0).
/// Nodes with an empty cell are left out (node_index maps cells back to nodes). A lattice
/// without cells (read from a file without them) gives each node as a VTK_VERTEX with the same
/// arrays.
/// node_scalars: more cell arrays, one value per node (e.g. the continuum's stress at the node
/// and the difference); std::invalid_argument if one has not a value per node.
template <int dim>
void write_cells_vtu(const std::string& path, const LatticeGeometry<dim>& lattice,
                     const LatticeSolution<dim>* solution = nullptr,
                     const std::map<std::string, std::vector<double>>& node_scalars = {});

/// Particles as points (with VTK_VERTEX cells) and point arrays radius, id and label (when the
/// packing has them), and each of `scalar_arrays` (one value per particle: pressure, ...) and
/// `vector_arrays` (velocity, ..., padded to 3 comps). Render with Glyph (Scale by radius).
/// Throws std::invalid_argument if an array's length is not the number of particles.
template <int dim>
void write_particles_vtp(const std::string& path, const Packing<dim>& packing,
                         const std::map<std::string, std::vector<double>>& scalar_arrays = {},
                         const std::map<std::string, std::vector<Vec<dim>>>& vector_arrays = {});

/// Each contact's branch segment, from c_i to c_i + branch (so periodic contacts are drawn
/// as short segments, not across the box), as a line with cell arrays normal_force,
/// tangential_force (3 comps), kind, particle_i, particle_j. Two points per contact.
template <int dim>
void write_contacts_vtp(const std::string& path, const Packing<dim>& packing,
                        const ContactNetwork<dim>& network);

struct PvdEntry {
  double time;
  std::string file;  // as written into the .pvd: relative to the .pvd's directory
  int part = 0;      // several files at one time (e.g. lattice and cells)
};

/// A ParaView collection (.pvd) of the entries, in the order given.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

}  // namespace forcechain::io
