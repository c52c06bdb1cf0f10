#pragma once
// Coordination numbers, rattlers and the force-bearing backbone (physics.md §1).
#include <cstddef>
#include <vector>

#include "core/contact_network.h"
#include "core/packing.h"

namespace forcechain::analysis {

/// Which contacts count. A contact is *active* when |f_n| > active_threshold·⟨|f_n|⟩, the mean
/// taken over all contacts of the network; the default 1e-9 only drops contacts whose force is
/// zero to round-off (touching but unloaded, or a force cancelled by the solver).
/// Relative to the mean so that it does not depend on the load level or on the unit of force
/// (2D forces per unit thickness or total). Tangential forces are not looked at.
struct ActiveContactOptions {
  double active_threshold = 1e-9;
};

/// Per contact: whether it is active (size network.size()). All false for a network whose forces
/// are all zero. Throws InputError for a negative threshold.
template <int dim>
std::vector<bool> active_contacts(const ContactNetwork<dim>& network,
                                  const ActiveContactOptions& options = {});

/// Coordination of a contact network over `particle_count` particles. z = 2·(contacts)/
/// (particles). Each entry of the network is one contact: a pair listed twice (several contact
/// points) counts twice. Contacts with walls are not part of a ContactNetwork, so a particle
/// held by a wall counts only its particle contacts; a caller that models walls as particles
/// passes them in the particle count (and finds them on the backbone).
struct Coordination {
  std::size_t particles = 0;        // N
  std::size_t active_contacts = 0;  // C, active contacts between any particles
  double z_all = 0;                 // 2C/N over all particles

  // Backbone: rattlers removed iteratively. A rattler has fewer than dim+1 active contacts
  // with particles not yet removed; the removal repeats until nothing changes (the
  // (dim+1)-core of the active contact graph, which does not depend on the removal order).
  std::size_t backbone_particles = 0;
  std::size_t backbone_contacts = 0;  // active contacts with both particles on the backbone
  double z_backbone = 0;              // 2·backbone_contacts/backbone_particles (0 if empty)
  std::size_t rattlers = 0;           // N − backbone_particles
  double rattler_fraction = 0;        // rattlers/N
  std::size_t removal_rounds = 0;     // rounds of simultaneous removal until nothing changed
  std::vector<bool> rattler;          // per particle
  std::vector<int> active_degree;     // per particle: its active contacts (all particles)

  // Bond coordination by sign of the normal force, over the active contacts: compressive
  // f_n > 0, tensile f_n < 0 (so z_compressive + z_tensile = z_all), over all particles and
  // on the backbone.
  std::size_t compressive_contacts = 0, tensile_contacts = 0;
  double z_compressive = 0, z_tensile = 0;
  std::size_t backbone_compressive_contacts = 0, backbone_tensile_contacts = 0;
  double z_backbone_compressive = 0, z_backbone_tensile = 0;
};

/// Throws InputError when a contact names a particle outside [0, particle_count) or the same
/// particle twice.
template <int dim>
Coordination coordination(const ContactNetwork<dim>& network, std::size_t particle_count,
                          const ActiveContactOptions& options = {});

template <int dim>
Coordination coordination(const Packing<dim>& packing, const ContactNetwork<dim>& network,
                          const ActiveContactOptions& options = {}) {
  return coordination(network, packing.size(), options);
}

}  // namespace forcechain::analysis
