#pragma once
// results.h5 (design.md, "Outputs of a run"): the packing, the lattice, the LEM solution and
// the contact networks of a run in one HDF5 file, SI units in a `units` attribute on each
// dataset, written to a partial name and renamed when complete.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/contact_network.h"
#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "core/packing.h"
#include "io/hdf5_file.h"

namespace forcechain::io {

/// What a run has to write; a null pointer (or an empty map) writes no group for it.
template <int dim>
struct ResultsView {
  const Packing<dim>* packing = nullptr;
  const LatticeGeometry<dim>* lattice = nullptr;
  const LatticeSolution<dim>* solution = nullptr;  // /lem; needs `lattice` for the shapes
  std::map<std::string, const ContactNetwork<dim>*> contacts;  // method ("lem", "md", "cd") →
  /// method → its networks at the end of each phase of its loading: /contacts/<method>/phases/<k>
  std::map<std::string, const std::vector<PhaseContactNetwork<dim>>*> contact_phases;
  /// Later stages (analysis, md, fem) add their own groups to the same file here, before it is
  /// committed: each is called in order with the open file, e.g.
  /// `[&](H5File& f) { f.write("/analysis/coordination", z, n, 1, "1"); }`.
  std::vector<std::function<void(H5File&)>> write_extra;
};

/// Writes path atomically with the groups that `view` holds. Throws InputError if the file
/// cannot be created, std::runtime_error if a write fails (no file is left at path then).
template <int dim>
void write_results(const std::string& path, const ResultsView<dim>& view);

/// The groups one at a time, for files with other contents (checkpoints, partial results).
/// /packing/center, radius (+ id, label when the packing has them); attrs box_min, box_max,
/// periodic.
template <int dim>
void write_packing(H5File& file, const Packing<dim>& packing,
                   const std::string& group = "/packing");
/// /lattice/node_position, node_phase, node_particle, node_volume, bond_nodes, bond_kind,
/// bond_length, bond_area; attr thickness.
template <int dim>
void write_lattice(H5File& file, const LatticeGeometry<dim>& lattice,
                   const std::string& group = "/lattice");
/// /lem/displacement, rotation, bond_force, bond_moment, node_stress (M × dim × dim); attrs
/// iterations, relative_residual, converged, elastic_energy, mean_stress.
template <int dim>
void write_lem(H5File& file, const LatticeSolution<dim>& solution,
               const std::string& group = "/lem");
/// /contacts/<method>/pairs, point, normal, branch, normal_force, tangential_force, kind.
template <int dim>
void write_contacts(H5File& file, const ContactNetwork<dim>& network, const std::string& group);
/// <group>/<k> for k = 0, 1, ...: each phase's network as write_contacts writes it, with the
/// attributes protocol, protocol_index, phase, friction, converged, steps, solid_fraction and
/// pressure naming the phase.
template <int dim>
void write_phase_contacts(H5File& file, const std::vector<PhaseContactNetwork<dim>>& phases,
                          const std::string& group);

/// Reads /packing of a results file and validates it (validate_packing). Throws InputError
/// naming the file and dataset if the file or a dataset is missing, or if the packing in the
/// file is not of dimension dim.
template <int dim>
Packing<dim> read_packing_h5(const std::string& path);
/// Same from an open file (and another group).
template <int dim>
Packing<dim> read_packing(const H5File& file, const std::string& group = "/packing");

/// Reads /contacts/<method> back (e.g. for an analysis stage resumed from an earlier run).
/// The lattice of an earlier run (its /lattice group, with the datasets beyond the schema that
/// write_lattice adds: facets, contact flags, bridges, boundary sets, and the Voronoi cells:
/// 2D polygons node_cell_offsets + node_cell_vertices; 3D polyhedra node_cell_face_offsets +
/// node_cell_faces (VTK face streams) + cell_vertices, with bond_facet_second_moment), so that
/// a later run can take it as its Input. InputError if the file or a dataset is missing.
template <int dim>
LatticeGeometry<dim> read_lattice_h5(const std::string& path);
template <int dim>
LatticeGeometry<dim> read_lattice(const H5File& file, const std::string& group = "/lattice");

template <int dim>
ContactNetwork<dim> read_contacts_h5(const std::string& path, const std::string& method);
/// The network under `group` of an open file (method: the network's name). InputError if a
/// dataset is missing or of the wrong shape.
template <int dim>
ContactNetwork<dim> read_contacts(const H5File& file, const std::string& group,
                                  const std::string& method);
/// What write_phase_contacts wrote under `group`, in order; empty if the group is missing.
template <int dim>
std::vector<PhaseContactNetwork<dim>> read_phase_contacts(const H5File& file,
                                                          const std::string& group,
                                                          const std::string& method);

}  // namespace forcechain::io
