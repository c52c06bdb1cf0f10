#pragma once
// The narrow view of one contacting pair that every contact law reads (style.md: a law
// receives what the pair needs, not the particle system). Built once per pair and step by
// the integrator from the two particles (or a particle and a wall); the laws never see
// positions, particle indices or other contacts.
//
// Conventions (design.md, physics.md): the normal n is the unit vector from i to j; the
// overlap δ = R_i + R_j − |c_j − c_i| is positive when the particles overlap, and the gap
// δ_n = −δ of physics.md §5 is positive when they are apart. Forces returned by the laws are
// the force of j on i: a normal force f_n (compressive > 0) acts on i as −f_n n, a
// tangential force vector f_t acts on i as +f_t (and on j as −f_t). Angular quantities are
// scalars in 2D (about the out-of-plane axis) and 3-vectors in 3D.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "core/vec.h"

/// Forces inlining on the MD pair loop's hot path, where GCC's size heuristics otherwise
/// leave the contact laws as calls (measured: 1.5× slower pair loop).
#if defined(__GNUC__)
#define FORCECHAIN_HOT_INLINE __attribute__((always_inline)) inline
#else
#define FORCECHAIN_HOT_INLINE inline
#endif

namespace forcechain::dem {

// Angular velocity, torque, moment: 1 component in 2D (z), 3 in 3D (core/vec.h).
using forcechain::angular_dim;
using forcechain::AngularVec;

/// ω × r (in 2D ω is the z component: ω × r = ω (−r_y, r_x)).
template <int dim>
inline Vec<dim> cross(const AngularVec<dim>& w, const Vec<dim>& r) {
  if constexpr (dim == 2) {
    return Vec<2>(-w(0) * r(1), w(0) * r(0));
  } else {
    return w.cross(r);
  }
}

/// r × f, the moment of f applied at lever arm r (a scalar z moment in 2D).
template <int dim>
inline AngularVec<dim> moment(const Vec<dim>& r, const Vec<dim>& f) {
  if constexpr (dim == 2) {
    return AngularVec<2>(r(0) * f(1) - r(1) * f(0));
  } else {
    return r.cross(f);
  }
}

template <int dim>
struct ContactGeometry {
  double overlap = 0;                   // δ [m], > 0 overlapping; gap δ_n = −δ
  Vec<dim> normal = Vec<dim>::UnitX();  // unit, from i to j
  /// Velocity of i's material point at the contact point minus j's, rotations included
  /// [m/s]: v_i + ω_i × r_i − (v_j + ω_j × r_j). Its normal part is the approach speed.
  Vec<dim> relative_velocity = Vec<dim>::Zero();
  AngularVec<dim> relative_angular_velocity = AngularVec<dim>::Zero();  // ω_i − ω_j [1/s]
  /// (ω_i + ω_j)/2: the spin of the pair about n that the tangent frame follows (3D).
  AngularVec<dim> mean_angular_velocity = AngularVec<dim>::Zero();
  Vec<dim> lever_i = Vec<dim>::Zero();  // contact point − c_i [m]
  Vec<dim> lever_j = Vec<dim>::Zero();  // contact point − c_j [m]
  double radius_i = 1, radius_j = 1;    // [m]; a wall has radius_j = +∞
  double effective_radius = 0.5;        // R* = R_i R_j/(R_i + R_j) (R_i for a wall) [m]
  double effective_mass = 0.5;          // m* = m_i m_j/(m_i + m_j) (m_i for a wall) [kg]
  double dt = 0;                        // time step [s]

  double gap() const noexcept { return -overlap; }
  /// v_n = (v_i − v_j)·n, positive when the pair closes.
  double approach_speed() const noexcept { return relative_velocity.dot(normal); }
  /// v_t = v − (v·n) n.
  Vec<dim> tangential_velocity() const noexcept {
    return relative_velocity - approach_speed() * normal;
  }
};

/// What the normal and tangential laws read of a contact: a subset of ContactGeometry that
/// the MD pair loop builds directly when no law of the pair needs the angular velocities
/// themselves (no rolling resistance).
template <int dim>
struct ContactKinematics {
  Vec<dim> normal;             // unit, from i to j
  double overlap;              // δ [m]
  Vec<dim> relative_velocity;  // at the contact point, i minus j (ContactGeometry's) [m/s]
  /// (ω_i + ω_j)/2 · n dt: the turn of the tangent frame about n in this step (3D; 0 in 2D).
  double spin_angle;
  double effective_radius, effective_mass, dt;
};

template <int dim>
inline ContactKinematics<dim> kinematics(const ContactGeometry<dim>& g) {
  ContactKinematics<dim> k{g.normal,         g.overlap, g.relative_velocity, 0, g.effective_radius,
                           g.effective_mass, g.dt};
  if constexpr (dim == 3) k.spin_angle = g.mean_angular_velocity.dot(g.normal) * g.dt;
  return k;
}

namespace detail {
/// InputError for coincident centres (out of line: the check stays off the hot path).
[[noreturn]] void reject_centre_distance(double distance);
}  // namespace detail

/// The view of particles i and j (centres, radii, velocities, angular velocities, masses).
/// The contact point sits in the middle of the overlap: c_i + (R_i − δ/2) n. For periodic
/// cells pass the image of c_j nearest to c_i. Coincident centres throw InputError.
/// Inline: the MD force loop builds one per contact and step.
template <int dim>
inline ContactGeometry<dim> pair_geometry(const Vec<dim>& center_i, const Vec<dim>& center_j,
                                          double radius_i, double radius_j,
                                          const Vec<dim>& velocity_i, const Vec<dim>& velocity_j,
                                          const AngularVec<dim>& angular_velocity_i,
                                          const AngularVec<dim>& angular_velocity_j, double mass_i,
                                          double mass_j, double dt) {
  const Vec<dim> branch = center_j - center_i;
  const double distance = branch.norm();
  if (!(distance > 0)) detail::reject_centre_distance(distance);
  ContactGeometry<dim> g;
  g.normal = branch / distance;
  g.overlap = radius_i + radius_j - distance;
  g.lever_i = (radius_i - 0.5 * g.overlap) * g.normal;
  g.lever_j = g.lever_i - branch;  // the same contact point seen from c_j
  g.relative_velocity = velocity_i + cross<dim>(angular_velocity_i, g.lever_i) -
                        (velocity_j + cross<dim>(angular_velocity_j, g.lever_j));
  g.relative_angular_velocity = angular_velocity_i - angular_velocity_j;
  g.mean_angular_velocity = 0.5 * (angular_velocity_i + angular_velocity_j);
  g.radius_i = radius_i;
  g.radius_j = radius_j;
  g.effective_radius = radius_i * radius_j / (radius_i + radius_j);
  g.effective_mass = mass_i * mass_j / (mass_i + mass_j);
  g.dt = dt;
  return g;
}

/// The view of particle i against a rigid planar wall through `wall_point` with unit normal
/// `wall_normal` pointing from the particle side into the wall (so it is n, i → wall),
/// moving with `wall_velocity` and not rotating. The contact point is the particle's
/// surface point c_i + R_i n shifted back by δ/2.
template <int dim>
ContactGeometry<dim> wall_geometry(const Vec<dim>& center_i, double radius_i,
                                   const Vec<dim>& velocity_i,
                                   const AngularVec<dim>& angular_velocity_i, double mass_i,
                                   const Vec<dim>& wall_point, const Vec<dim>& wall_normal,
                                   const Vec<dim>& wall_velocity, double dt);

}  // namespace forcechain::dem
