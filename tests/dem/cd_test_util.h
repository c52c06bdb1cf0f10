#pragma once
// Contact-dynamics problems with known answers or known properties, shared by the Gauss–Seidel
// and the Siconos tests: a column of balls on a floor, a heap deposited between walls, each
// under one step of gravity from rest (free velocity v = g dt).
#include <gtest/gtest.h>

#include <vector>

#include "core/packing.h"
#include "core/packing_generation.h"
#include "core/progress.h"
#include "core/random.h"
#include "dem/cd_delassus.h"
#include "dem/cd_gauss_seidel.h"
#include "dem/cd_problem.h"

namespace forcechain::dem::testing {

constexpr double kGravity = 9.81;   // [m/s²]
constexpr double kTimeStep = 1e-3;  // [s]
constexpr double kDensity = 2600;   // [kg/m³]

template <int dim>
Vec<dim> up() {
  return Vec<dim>::Unit(dim - 1);
}

/// Balls of given centres and radii with their contacts, masses and mobilities.
template <int dim>
struct BallScene {
  std::vector<Vec<dim>> center;
  std::vector<double> radius, mass;
  std::vector<BodyMobility> bodies;
  std::vector<CdContact<dim>> contacts;

  void add_ball(const Vec<dim>& c, double r) {
    center.push_back(c);
    radius.push_back(r);
    mass.push_back(kDensity * ball_volume<dim>(r));
    bodies.push_back(ball_mobility<dim>(mass.back(), r));
  }
  double total_mass() const {
    double m = 0;
    for (double x : mass) m += x;
    return m;
  }
  /// The problem of one step from the free velocities v (no spin), friction μ everywhere.
  ContactProblem<dim> problem(const std::vector<Vec<dim>>& velocity, double mu) const {
    ContactProblem<dim> p;
    p.delassus = delassus_operator<dim>(contacts, bodies);
    p.free_velocity = relative_velocities<dim>(
        contacts, velocity, std::vector<AngularVec<dim>>(center.size(), AngularVec<dim>::Zero()));
    p.friction.assign(contacts.size(), mu);
    return p;
  }
  /// One step of gravity g along `direction` (unit) from rest.
  ContactProblem<dim> gravity_problem(double mu, const Vec<dim>& direction = -up<dim>()) const {
    return problem(std::vector<Vec<dim>>(center.size(), kGravity * kTimeStep * direction), mu);
  }
  /// The particles' velocities after the impulses r: v_free + M⁻¹ Hᵀ r (no spin before).
  std::vector<Vec<dim>> velocities_after(const std::vector<Vec<dim>>& free_velocity,
                                         const std::vector<Vec<dim>>& r) const {
    std::vector<Vec<dim>> p(center.size(), Vec<dim>::Zero());
    std::vector<AngularVec<dim>> l(center.size(), AngularVec<dim>::Zero());
    add_contact_impulses<dim>(contacts, r, p, l);
    std::vector<Vec<dim>> v(center.size());
    for (std::size_t b = 0; b < v.size(); ++b)
      v[b] = free_velocity[b] + bodies[b].inverse_mass * p[b];
    return v;
  }
};

/// n balls of radii 1, 0.5, 0.8, 0.6, … cm stacked on the floor z = 0 (y = 0 in 2D): contact 0
/// is the bottom ball's with the floor, contact k (k ≥ 1) ball k's on ball k − 1 below it.
template <int dim>
BallScene<dim> column(int n) {
  BallScene<dim> s;
  double top = 0;
  for (int k = 0; k < n; ++k) {
    const double r = 0.01 * (k % 2 == 0 ? 1.0 - 0.1 * (k % 3) : 0.5 + 0.05 * (k % 4));
    s.add_ball((top + r) * up<dim>(), r);
    top += 2 * r;
    const Vec<dim> point = s.center[k] - r * up<dim>();
    s.contacts.push_back(
        k == 0 ? obstacle_contact<dim>(0, point, -up<dim>(), s.center[0])
               : particle_contact<dim>(k, k - 1, point, -up<dim>(), s.center[k], s.center[k - 1]));
  }
  return s;
}

/// A heap of `particles` balls deposited by sequential deposition (d from 1 to 2 mm, uniform by
/// volume fraction) in a box whose floor and side walls are obstacles: every ball rests on
/// dim others or walls. Contacts: the pairs and the walls within 1e-9 of the smallest
/// diameter (the deposition places tangencies in closed form).
template <int dim>
BallScene<dim> deposited_heap(std::size_t particles, std::uint64_t seed) {
  SequentialDepositionParameters p;
  p.sizes.d_min = 1e-3;
  p.sizes.d_max = 2e-3;
  p.particles = particles;
  RandomStream random(seed, "packing");
  const Packing<dim> packing = sequential_deposition<dim>(p, random, Reporter(true));
  BallScene<dim> s;
  for (std::size_t b = 0; b < packing.size(); ++b) s.add_ball(packing.center[b], packing.radius[b]);
  const double reach = 1e-9 * p.sizes.d_min;
  for (const ParticlePair& pair : near_pairs(packing, reach)) {
    const Vec<dim> branch = s.center[pair.j] - s.center[pair.i];
    const Vec<dim> n = branch.normalized();
    const Vec<dim> point = s.center[pair.i] + (s.radius[pair.i] + 0.5 * pair.gap) * n;
    s.contacts.push_back(
        particle_contact<dim>(pair.i, pair.j, point, n, s.center[pair.i], s.center[pair.j]));
  }
  for (std::size_t b = 0; b < packing.size(); ++b)
    for (int d = 0; d < dim; ++d)
      for (const int side : {0, 1}) {
        if (d == dim - 1 && side == 1) continue;  // no lid
        const double wall = side == 0 ? packing.box.min(d) : packing.box.max(d);
        const double gap = std::abs(s.center[b](d) - wall) - s.radius[b];
        if (gap > reach) continue;
        const Vec<dim> n = (side == 0 ? -1.0 : 1.0) * Vec<dim>::Unit(d);
        s.contacts.push_back(obstacle_contact<dim>(static_cast<int>(b),
                                                   s.center[b] + s.radius[b] * n, n, s.center[b]));
      }
  return s;
}

/// Gauss–Seidel stopping on the natural-map error at `tolerance`, without a practical cap.
inline GaussSeidelOptions natural_map_criterion(double tolerance) {
  GaussSeidelOptions o;
  o.criterion = ConvergenceCriterion::natural_map;
  o.tolerance = tolerance;
  o.max_sweeps = 200000;
  return o;
}

/// Contact k of column(n) carries the weight of balls k … n − 1 for one step, r_n = Σ m g dt,
/// and no tangential impulse: each to `relative` of its weight.
template <int dim>
void expect_column_weights(const BallScene<dim>& s, const std::vector<Vec<dim>>& r,
                           double relative) {
  double above = 0;
  for (int k = static_cast<int>(s.mass.size()) - 1; k >= 0; --k) {
    above += s.mass[k];
    const double weight = above * kGravity * kTimeStep;
    EXPECT_NEAR(r[k](0), weight, relative * weight) << "contact " << k;
    EXPECT_LE(r[k].template tail<dim - 1>().norm(), relative * weight) << "contact " << k;
  }
}

}  // namespace forcechain::dem::testing
