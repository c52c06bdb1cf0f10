#pragma once
// The output series of an MD run (issue 4, design.md "Outputs of a run"): per output step
//   DIR/md/particles_NNNNN.vtp   points with radius, velocity, angular_velocity, force,
//                                material and any per-particle scalars given (pressure, ...)
//   DIR/md/contacts_NNNNN.vtp    branch segments with normal_force, tangential_force, kind,
//                                particle_i, particle_j (write_contacts_vtp)
// (NNNNN: the output index 0, 1, 2, ...), and one collection DIR/md.pvd indexing every step
// written so far with its time: the particles as part 0 and the contacts as part 1 of each
// time step (design.md's "a .pvd per time series": one series, two parts). ParaView opens
// md.pvd as a multiblock time series: Extract Block → Glyph (scale by radius) for the
// particles, Tube coloured by normal_force for the contacts. md.pvd is rewritten atomically
// after both files of a step are complete, so it never names a file that is not there.
//
// Velocities and angular velocities are written as the particle state holds them: in a
// deforming periodic cell these are the fluctuations about the cell's affine field (MdSystem).
// In 2D angular_velocity is one component (ω_z), in 3D three. Positions as held (on periodic
// axes they are wrapped into the cell at neighbour-list rebuilds only).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/contact_network.h"
#include "core/md_state.h"
#include "io/vtk_output.h"

namespace forcechain::io {

/// One particles.vtp of an MD state (also the final DIR/particles.vtp of a run). Extra
/// scalar arrays (one value per particle) are added under their names; std::invalid_argument
/// for a wrong length or a name the file already has (radius, velocity, ...).
template <int dim>
void write_md_particles_vtp(const std::string& path, const ParticleState<dim>& particles,
                            const Box<dim>& box,
                            const std::map<std::string, std::vector<double>>& scalar_arrays = {});
/// One contacts.vtp: the network's branch segments, drawn from the particles' positions.
template <int dim>
void write_md_contacts_vtp(const std::string& path, const ParticleState<dim>& particles,
                           const Box<dim>& box, const ContactNetwork<dim>& network);

template <int dim>
class MdSeriesWriter {
 public:
  /// Creates DIR/md if missing (InputError if it cannot). Starts an empty series: an existing
  /// md.pvd is replaced at the first write.
  explicit MdSeriesWriter(std::string directory);

  /// Writes output step steps_written() of a state given by its parts (e.g. a state read
  /// from a checkpoint) and rewrites md.pvd.
  void write(double time, const ParticleState<dim>& particles, const Box<dim>& box,
             const ContactNetwork<dim>& network,
             const std::map<std::string, std::vector<double>>& scalar_arrays = {});
  /// The same from a system's current state: its time(), particles(), box() and
  /// contact_network(). A template so that io/ needs no dem/ header for dem::MdSystem.
  template <class System>
  void write(const System& system,
             const std::map<std::string, std::vector<double>>& scalar_arrays = {}) {
    write(system.time(), system.particles(), system.box(), system.contact_network(), scalar_arrays);
  }

  std::size_t steps_written() const { return times_.size(); }
  const std::string& directory() const { return directory_; }
  std::string pvd_path() const { return directory_ + "/md.pvd"; }
  /// DIR/md/particles_NNNNN.vtp and DIR/md/contacts_NNNNN.vtp of output step `index`.
  std::string particles_path(std::size_t index) const;
  std::string contacts_path(std::size_t index) const;

 private:
  std::string directory_;
  std::vector<double> times_;
};

}  // namespace forcechain::io
