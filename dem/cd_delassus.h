#pragma once
// The Delassus operator W = H M⁻¹ Hᵀ of rigid disks or spheres (physics.md §4): what an
// impulse at one contact does to the relative velocity at another, through the particles
// they share. H maps the particles' velocities and angular velocities to the contacts'
// relative velocities in their frames, u_c = F_c (v_j + ω_j × l_j − v_i − ω_i × l_i)
// (dem/cd_problem.h's signs: n from i to j, u the velocity of j's point minus i's); Hᵀ maps
// the contact impulses back to the particles (+F_cᵀ r_c on j at lever l_j, −F_cᵀ r_c on i).
//
// The inputs are what the operator needs and nothing more: per contact the two particles (or
// one and a wall), its frame and the lever arms from the two centres to the contact point;
// per particle its inverse mass and inverse moment of inertia. No particle system, no
// positions: a periodic cell's contact simply has lever_j measured from j's image.
#include <vector>

#include "core/vec.h"
#include "dem/cd_problem.h"

namespace forcechain::dem {

/// The other side of a contact with a wall or any obstacle that does not move.
inline constexpr int kObstacle = -1;

template <int dim>
struct CdContact {
  int i = 0;          // particle
  int j = kObstacle;  // particle, or kObstacle
  /// Rows: the unit normal n (from i to j), then the tangent t (2D) or t1, t2 (3D);
  /// orthonormal. The components of r and u are taken along these rows.
  Mat<dim> frame = Mat<dim>::Identity();
  Vec<dim> lever_i = Vec<dim>::Zero();  // contact point − c_i [m]
  Vec<dim> lever_j = Vec<dim>::Zero();  // contact point − c_j (of j's image) [m]; unused
                                        // for an obstacle
};

/// Inverse mass and inverse moment of inertia of a disk or sphere (isotropic inertia); both 0
/// for a particle held fixed.
struct BodyMobility {
  double inverse_mass = 0;     // 1/m [1/kg]
  double inverse_inertia = 0;  // 1/I [1/(kg·m²)]

  bool moves() const noexcept { return inverse_mass > 0 || inverse_inertia > 0; }
};

/// A disk (2D, I = m r²/2, per unit thickness as m) or sphere (3D, I = 2/5 m r²) of mass m
/// and radius r. Throws InputError for a mass or radius that is not positive and finite.
template <int dim>
BodyMobility ball_mobility(double mass, double radius);

/// A particle that does not move (a fixed boundary particle): no mass to move.
inline BodyMobility fixed_body() { return BodyMobility{}; }

/// The frame of a unit normal n: in 2D (n, t) with t = n rotated by +90°; in 3D (n, t1, t2)
/// right-handed with t1 a smooth function of n except across n_z = 0⁻/0⁺ (Duff et al.,
/// "Building an orthonormal basis, revisited", JCGT 6 (2017)), the same on every call.
template <int dim>
Mat<dim> contact_frame(const Vec<dim>& normal);

/// The contact of particles i and j at `point` with unit normal `normal` (i → j), centres c_i
/// and c_j (j's periodic image nearest to i), in the frame contact_frame(normal).
template <int dim>
CdContact<dim> particle_contact(int i, int j, const Vec<dim>& point, const Vec<dim>& normal,
                                const Vec<dim>& center_i, const Vec<dim>& center_j);

/// The contact of particle i with an obstacle (wall) at `point`, `normal` from i into it.
template <int dim>
CdContact<dim> obstacle_contact(int i, const Vec<dim>& point, const Vec<dim>& normal,
                                const Vec<dim>& center_i);

/// W = H M⁻¹ Hᵀ, one block per pair of contacts that share a moving particle (walls and
/// fixed particles couple nothing). Throws InputError for a particle index out of range, a
/// frame that is not orthonormal (to 1e-9), a non-finite lever, a negative or non-finite
/// mobility, or a contact of which neither side moves (its W_cc would vanish).
template <int dim>
DelassusMatrix<dim> delassus_operator(const std::vector<CdContact<dim>>& contacts,
                                      const std::vector<BodyMobility>& bodies);

/// u = H (v, ω): the relative velocity of each contact in its frame (an obstacle at rest).
template <int dim>
std::vector<Vec<dim>> relative_velocities(const std::vector<CdContact<dim>>& contacts,
                                          const std::vector<Vec<dim>>& velocity,
                                          const std::vector<AngularVec<dim>>& angular_velocity);

/// (p, L) += Hᵀ r: the impulses and angular impulses (about each centre) of the contact
/// impulses r on the particles (−r on i, +r on j, in the global frame).
template <int dim>
void add_contact_impulses(const std::vector<CdContact<dim>>& contacts,
                          const std::vector<Vec<dim>>& r, std::vector<Vec<dim>>& impulse,
                          std::vector<AngularVec<dim>>& angular_impulse);

}  // namespace forcechain::dem
