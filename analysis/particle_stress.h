#pragma once
// Particle stresses and pressures (physics.md §6).
#include <cstddef>
#include <optional>
#include <vector>

#include "core/contact_network.h"
#include "core/packing.h"
#include "core/vec.h"

namespace forcechain::analysis {

struct ParticleStressOptions {
  /// Solid fraction ν in the free volume V_i; unset: packing.solid_fraction(). A caller whose
  /// packing holds wall particles (or any particle that is not part of the material) sets it.
  std::optional<double> solid_fraction;
  /// 2D only [m]. Forces of a 2D network are per unit thickness unless a thickness is given:
  /// with the default 1 the stresses are force per length over area; with thickness t the
  /// forces are taken as total forces and V_i = t·π d_i²/(4ν). Ignored in 3D.
  double thickness = 1;
};

/// Sign conventions. σ_i is tension-positive (continuum mechanics): a particle squeezed by its
/// contacts has a negative-definite σ_i. The particle pressure is compression-positive, like
/// the normal force: p_i = −(1/dim)·tr σ_i, so compressed particles have p_i > 0 and particles
/// pulled by cohesive/tensile contacts have p_i < 0. `mean_stress` = (1/dim)·tr σ_i = −p_i is
/// physics.md's (1/dim) tr σ_i in the tension-positive convention.
template <int dim>
struct ParticleStresses {
  std::vector<Mat<dim>> stress;     // σ_i [Pa], tension-positive; zero without contacts
  std::vector<double> free_volume;  // V_i [m^dim] (2D: area × thickness)
  std::vector<double> pressure;     // p_i = −tr σ_i / dim [Pa], compression-positive
  std::vector<double> mean_stress;  // tr σ_i / dim = −p_i [Pa]
  std::vector<int> contacts;        // contacts of the network that touch particle i
  double solid_fraction = 0;        // ν used
  double thickness = 1;             // used (1 in 3D)
};

/// (σ_i)_ab = (1/V_i) Σ_j f_a^ij r_b^ij (physics.md §6): f^ij the force of j on i, for a
/// contact (i, j) of the network −f_n n + f_t on i and the opposite on j; r^ij the contact point
/// relative to the centre, r = point − c_i on i (nearest image on periodic axes) and
/// r − branch on j (so the branch vector of the network decides the image of j).
/// V_i = π d_i²·t/(4ν) in 2D, π d_i³/(6ν) in 3D.
/// Every contact of the network counts, active or not (a zero force adds nothing).
/// Throws InputError for a contact naming a particle outside the packing or the same particle
/// twice, ν outside (0, 1], or a non-positive thickness.
template <int dim>
ParticleStresses<dim> particle_stresses(const Packing<dim>& packing,
                                        const ContactNetwork<dim>& network,
                                        const ParticleStressOptions& options = {});

/// Σ_i (V_i/V) σ_i compared with a macroscopic stress (tension-positive, as σ_i).
template <int dim>
struct StressComparison {
  Mat<dim> volume_weighted = Mat<dim>::Zero();  // Σ_i (V_i/V) σ_i [Pa]
  Mat<dim> macroscopic = Mat<dim>::Zero();      // the given stress [Pa]
  double volume = 0;                            // V [m^dim]
  /// ‖Σ − σ_macro‖_F / ‖σ_macro‖_F (0 if both are zero, +∞ if only σ_macro is zero).
  double relative_difference = 0;
};

/// Σ_i (V_i/V) σ_i over the particles with include[i] (all if `include` is empty; a caller
/// that models walls as particles leaves them out, their contacts still count on the particles
/// they touch). Since V_i σ_i = Σ f ⊗ r, the sum does not depend on ν; with both particles of
/// every contact included it is Love's (1/V) Σ_c f^c ⊗ l^c (force on i, branch c_j − c_i).
/// V: `volume` if given, else the box volume (2D: box area × thickness).
template <int dim>
Mat<dim> volume_weighted_stress(const Packing<dim>& packing, const ParticleStresses<dim>& stresses,
                                const std::vector<bool>& include = {},
                                std::optional<double> volume = std::nullopt);

template <int dim>
StressComparison<dim> compare_with_macroscopic_stress(const Packing<dim>& packing,
                                                      const ParticleStresses<dim>& stresses,
                                                      const Mat<dim>& macroscopic,
                                                      const std::vector<bool>& include = {},
                                                      std::optional<double> volume = std::nullopt);

}  // namespace forcechain::analysis
