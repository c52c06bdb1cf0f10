#pragma once
// The two phases of positive and negative particle pressure: clusters on the contact graph
// and their percolation (physics.md §6).
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/contact_network.h"
#include "core/packing.h"

namespace forcechain::analysis {

struct PressurePhaseOptions {
  /// Edges of the contact graph: contacts with |f_n| > active_threshold·⟨|f_n|⟩ (the same
  /// "active" rule as coordination.h).
  double active_threshold = 1e-9;
  /// Phases: p_i > t·⟨|p|⟩ positive, p_i < −t·⟨|p|⟩ negative, the rest (no force, or zero to
  /// round-off) in neither; t = pressure_threshold, the mean over all particles.
  double pressure_threshold = 1e-9;
  /// A particle touches a face of a non-periodic axis when its surface is within this distance
  /// of the face [m] (c_d − r − min_d ≤ distance or max_d − c_d − r ≤ distance; overlapping a
  /// wall counts). Unset: half the mean radius.
  std::optional<double> face_distance;
};

/// The clusters of one phase (particles of that sign joined by active contacts).
template <int dim>
struct PhaseClusters {
  std::size_t particles = 0;       // particles in the phase
  std::vector<std::size_t> sizes;  // cluster sizes, largest first (ties: lowest particle first)
  std::vector<int> cluster;        // per particle: index into `sizes`, −1 if not in the phase
  /// Per cluster and axis: the cluster percolates. A non-periodic axis: it holds a particle
  /// touching each of the two opposite faces. A periodic axis: it wraps around, i.e. some
  /// cycle of its contacts has a non-zero winding number along the axis (image offsets are
  /// carried along the union–find from the branch vectors of the network; crossing the
  /// periodic boundary without closing such a cycle does not count).
  std::vector<std::array<bool, dim>> percolates;
  /// percolates[0], or all false without clusters.
  std::array<bool, dim> largest_percolates{};
  double largest_fraction = 0;  // sizes[0] / particles (0 if the phase is empty)
};

template <int dim>
struct PressurePhases {
  PhaseClusters<dim> positive;         // p_i > 0: compressed particles (compression-positive p)
  PhaseClusters<dim> negative;         // p_i < 0: particles in tension
  std::size_t neutral_particles = 0;   // in neither phase
  std::size_t contacts = 0;            // active contacts (edges of the contact graph)
  std::size_t interface_contacts = 0;  // active contacts joining a positive and a negative particle
  double interface_fraction = 0;       // interface_contacts / contacts (0 without contacts)
};

/// `pressure`: one per particle, compression-positive (ParticleStresses::pressure); the phases
/// and interface are symmetric in the sign convention, only the names positive/negative
/// depend on it. Throws InputError for a pressure list of the wrong length or a contact naming
/// a particle outside the packing.
template <int dim>
PressurePhases<dim> pressure_phases(const Packing<dim>& packing, const ContactNetwork<dim>& network,
                                    const std::vector<double>& pressure,
                                    const PressurePhaseOptions& options = {});

}  // namespace forcechain::analysis
