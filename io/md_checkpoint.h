#pragma once
// MD checkpoints (design.md: "Checkpoints (MD, CD) are HDF5 files written the same way", issue
// 4): the whole dynamic state of a dem::MdSystem (MdSnapshot, core/md_state.h) and of the
// protocol driving it, so that restore() of a checkpoint read back continues the run bit for
// bit (serial). Every double is stored as an IEEE binary64 dataset or attribute (never
// through text), sizes and counters as 64-bit integers, flags as 0/1.
//
// Layout (version 2; prefix "" for a checkpoint file, write_md_snapshot can put it under a
// group <g>, e.g. "/md" of results.h5). The particles, the cell and walls, and the method's
// contact state are groups of their own, so that each method (MD, CD) stores its own contact
// state beside the shared particles and cell. N particles, W walls, P neighbour pairs,
// C contacts, K non-default wall histories, A = 1 (2D) or 3 (3D) angular components;
// per-pair arrays are parallel:
//   /  attrs format = "forcechain-md-checkpoint", version = 2, dim        (checkpoint only)
//   /protocol         attrs protocol, phase, scene, value_keys (strings)   (checkpoint only)
//   /protocol/values  (K) the protocol's values, named by the K lines of value_keys (units "":
//                     each value has its own)
//   <g> attrs time, steps, friction_enabled
//   <g>/particles/position, velocity, force (N×dim), angular_velocity, torque (N×A),
//                 radius, mass, inertia, material (N), optional clamp, rotation_held (N)
//   <g>/cell  attrs box_min, box_max, periodic, lees_edwards_offset
//   <g>/cell/velocity_gradient (dim×dim)
//   <g>/cell/walls/point, normal, velocity, force (W×dim), material, contacts (W); attrs name_<w>
//   <g>/contact_state  attrs method = "md", wall_contact_force_sum, wall_contact_count
//   <g>/contact_state/stress_moment (dim×dim)
//   <g>/contact_state/neighbours/i, j (P), image (P×dim), row_begin (N+1),
//                  reference_position (R×dim), reference_wrap (dim); attrs reference_box_min,
//                  reference_box_max, reference_periodic, reference_offset, built,
//                  candidate_checks, builds, levels
//   <g>/contact_state/contact_history/tangential_spring, tangential_normal (P×dim),
//                  sliding (P), rolling_moment (P×A), rolling (P)
//   <g>/contact_state/wall_history/size (W: particles per wall), wall, particle (K), then the
//                  same five arrays for those K entries; every other entry is a default
//                  ContactHistory (zero bits and false: -0.0 counts as non-default and is kept)
//   <g>/contact_state/contacts/i, j (C), point, normal, branch, tangential_force (C×dim),
//                  normal_force (C), rolling_moment (C×A) (the last force evaluation's MdContact
//                  list)
//   <g>/contact_state/interactions/offsets (I+1), values: the pair interactions' states
//                  concatenated
//   /phases/<k>/...   the contact network at the end of each protocol phase run so far, as
//                     results.h5 /contacts/md/phases/<k> (checkpoint only; absent: none yet)
// Version 1 files are read too: they held the cell's attributes (with the contact state's
// wall_contact_force_sum, wall_contact_count), velocity_gradient and stress_moment on <g>
// itself, the walls in <g>/walls and the contact state's groups directly under <g>.
#include <map>
#include <string>

#include "core/contact_network.h"
#include "core/md_state.h"
#include "io/hdf5_file.h"

namespace forcechain::io {

/// The protocol's own state (filled by the protocol code): its name, its current phase, and
/// named numbers (servo velocities and targets, phase counters, strain series, ...). Keys are
/// non-empty and contain no line break. `scene` is the resolved scene text, kept for the
/// record.
struct MdProtocolState {
  std::string protocol;
  std::string phase;
  std::map<std::string, double> values;
  std::string scene;
};

template <int dim>
struct MdCheckpoint {
  MdSnapshot<dim> snapshot;
  MdProtocolState protocol;
  std::vector<PhaseContactNetwork<dim>> phases;  // the phases ended before the checkpoint
};

/// Writes the checkpoint to partial_path(path) and renames it when complete. InputError if
/// the file cannot be created; std::invalid_argument for an inconsistent snapshot (arrays
/// not parallel) or a bad protocol key, before anything is written; std::runtime_error if a
/// write fails. No file is left at path unless the whole checkpoint was written.
template <int dim>
void write_md_checkpoint(const std::string& path, const MdSnapshot<dim>& snapshot,
                         const MdProtocolState& protocol,
                         const std::vector<PhaseContactNetwork<dim>>& phases = {});

/// Reads a checkpoint back (version 1 or 2). InputError naming the file and what is wrong when
/// it is missing, not HDF5 (or truncated), not a forcechain MD checkpoint, of another version
/// or dimension, holds another method's contact state, or when a dataset is missing or of the
/// wrong shape.
template <int dim>
MdCheckpoint<dim> read_md_checkpoint(const std::string& path);

/// The snapshot's groups alone, under `group` ("" for the root), for other files (the final
/// state in results.h5); read_md_snapshot also reads the version 1 layout (no <g>/cell). Same
/// errors as above.
template <int dim>
void write_md_snapshot(H5File& file, const MdSnapshot<dim>& snapshot,
                       const std::string& group = "");
template <int dim>
MdSnapshot<dim> read_md_snapshot(const H5File& file, const std::string& group = "");

}  // namespace forcechain::io
