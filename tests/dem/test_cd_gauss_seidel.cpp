// Nonlinear Gauss–Seidel over all contacts (dem/cd_gauss_seidel.h, physics.md §4): problems
// with known solutions (a ball on a floor, a column of balls: the weights; a ball on an
// incline: rolling or sliding friction in closed form; cohesion holding or letting go), the
// definitions of the Quad and Maxm measures, the sweep order, relaxation, warm start; 2D, 3D.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "core/errors.h"
#include "dem/cd_gauss_seidel.h"
#include "tests/dem/cd_test_util.h"

using namespace forcechain;
using namespace forcechain::dem;
using namespace forcechain::dem::testing;

namespace {

GaussSeidelOptions tight(ConvergenceCriterion criterion = ConvergenceCriterion::natural_map) {
  GaussSeidelOptions o = natural_map_criterion(1e-13);
  o.criterion = criterion;
  return o;
}

// Contact k of the column carries the weight of balls k … n − 1 for one step, r_n = Σ m g dt,
// with no tangential impulse. W is tridiagonal and positive definite: the solution is unique,
// and a natural-map error of 1e-13 bounds the impulses' relative error by about cond(W)·1e-13
// (cond ≈ n² ≈ 100 here): 1e-10 leaves a margin.
template <int dim>
void column_carries_the_weights(int n) {
  const BallScene<dim> s = column<dim>(n);
  const ContactProblem<dim> problem = s.gravity_problem(0.4);
  std::vector<Vec<dim>> r;
  const GaussSeidelReport report = solve_gauss_seidel(problem, r, tight());
  ASSERT_TRUE(report.converged) << report.sweeps << " sweeps, error " << report.natural_map_error;
  EXPECT_LE(report.natural_map_error, 1e-13);
  expect_column_weights(s, r, 1e-10);
}

TEST(CdGaussSeidel, BallOnAFloorCarriesItsWeight2D) { column_carries_the_weights<2>(1); }
TEST(CdGaussSeidel, BallOnAFloorCarriesItsWeight3D) { column_carries_the_weights<3>(1); }
TEST(CdGaussSeidel, ColumnCarriesTheWeights2D) { column_carries_the_weights<2>(10); }
TEST(CdGaussSeidel, ColumnCarriesTheWeights3D) { column_carries_the_weights<3>(10); }

// A ball at rest on a floor, gravity tilted by θ (an incline): for tan θ ≤ μ (1 + m R²/I) it
// rolls without slipping and the friction impulse is F = m g sin θ dt/(1 + m R²/I):
// 1/3 m g sin θ dt for a disk, 2/7 for a sphere; beyond, it slides with F = μ m g cos θ dt.
// The normal impulse is m g cos θ dt either way. One contact: exact to round-off.
template <int dim>
void ball_on_an_incline() {
  const double mu = 0.3, inertia_ratio = dim == 2 ? 0.5 : 0.4;  // I/(m R²)
  const double threshold = std::atan(mu * (1 + 1 / inertia_ratio));
  for (const double theta : {0.5 * threshold, 0.99 * threshold, 1.01 * threshold, 1.3}) {
    const BallScene<dim> s = column<dim>(1);
    const Vec<dim> direction = std::sin(theta) * Vec<dim>::UnitX() - std::cos(theta) * up<dim>();
    const ContactProblem<dim> problem = s.gravity_problem(mu, direction);
    std::vector<Vec<dim>> r;
    const GaussSeidelReport report = solve_gauss_seidel(problem, r, tight());
    ASSERT_TRUE(report.converged);
    std::vector<Vec<dim>> p(1, Vec<dim>::Zero());
    std::vector<AngularVec<dim>> l(1, AngularVec<dim>::Zero());
    add_contact_impulses<dim>(s.contacts, r, p, l);
    const double m = s.mass[0], g = kGravity * kTimeStep;
    const bool rolls = theta <= threshold;
    const double friction =
        rolls ? m * g * std::sin(theta) / (1 + 1 / inertia_ratio) : mu * m * g * std::cos(theta);
    Vec<dim> expected = m * g * std::cos(theta) * up<dim>();
    expected(0) = -friction;
    EXPECT_LE((p[0] - expected).norm(), 1e-13 * expected.norm()) << theta;
    // Rolling: the contact point stops (u_t = 0); sliding: it moves down the slope.
    const Vec<dim> u = contact_velocities(problem, r)[0];
    if (rolls)
      EXPECT_LE(u.template tail<dim - 1>().norm(), 1e-13 * g) << theta;
    else
      EXPECT_GT(u.template tail<dim - 1>().norm(), 1e-3 * g) << theta;
  }
}

TEST(CdGaussSeidel, BallOnAnInclineRollsOrSlides2D) { ball_on_an_incline<2>(); }
TEST(CdGaussSeidel, BallOnAnInclineRollsOrSlides3D) { ball_on_an_incline<3>(); }

// A ball under a ceiling (normal +z, from the ball into it), pulled off by gravity: without
// cohesion r = 0; with a tensile threshold c ≥ m g dt it is held, r_n = −m g dt and u = 0;
// with c < m g dt the contact pulls at its threshold, r_n = −c, and opens. With gravity tilted
// by θ, a held ball rolls along the ceiling (u = 0 at the contact, |r_t| = m g sin θ dt/(1 +
// m R²/I), as on an incline) while that is within μ (r_n + c), r_n = −m g cos θ dt: the cone's
// apex is at −c; beyond, it slides at |r_t| = μ (r_n + c).
template <int dim>
void cohesion_holds_or_lets_go() {
  BallScene<dim> s;
  s.add_ball(Vec<dim>::Zero(), 0.01);
  s.contacts.push_back(obstacle_contact<dim>(0, 0.01 * up<dim>(), up<dim>(), Vec<dim>::Zero()));
  const double weight = s.mass[0] * kGravity * kTimeStep, g = kGravity * kTimeStep, mu = 0.1;
  const double rolling = 1 / (1 + (dim == 2 ? 2.0 : 2.5));  // 1/(1 + m R²/I)
  const auto solve = [&](double c, double theta) {
    ContactProblem<dim> p =
        s.gravity_problem(mu, std::sin(theta) * Vec<dim>::UnitX() - std::cos(theta) * up<dim>());
    p.cohesion = {c};
    std::vector<Vec<dim>> r;
    EXPECT_TRUE(solve_gauss_seidel(p, r, tight()).converged);
    return std::make_pair(r[0], contact_velocities(p, r)[0]);
  };
  auto [r, u] = solve(0.0, 0.0);
  EXPECT_EQ(r, Vec<dim>::Zero());
  std::tie(r, u) = solve(2 * weight, 0.0);
  EXPECT_NEAR(r(0), -weight, 1e-13 * weight);
  EXPECT_LE(u.norm(), 1e-13 * g);
  std::tie(r, u) = solve(0.5 * weight, 0.0);
  EXPECT_NEAR(r(0), -0.5 * weight, 1e-13 * weight);
  EXPECT_NEAR(u(0), 0.5 * g, 1e-13 * g);
  // c = 2 m g dt, θ = 0.2: rolling asks 0.066 (disk) or 0.057 (sphere) m g dt of the
  // μ (c − m g cos θ dt) = 0.10 m g dt the contact can give.
  std::tie(r, u) = solve(2 * weight, 0.2);
  EXPECT_LE(u.norm(), 1e-13 * g);
  EXPECT_NEAR(r(0), -weight * std::cos(0.2), 1e-13 * weight);
  EXPECT_NEAR(r.template tail<dim - 1>().norm(), rolling * weight * std::sin(0.2), 1e-13 * weight);
  // c = 1.05 m g dt, θ = 0.3: the contact can give 0.0095 m g dt, rolling asks 0.08: slides.
  std::tie(r, u) = solve(1.05 * weight, 0.3);
  EXPECT_NEAR(r(0), -weight * std::cos(0.3), 1e-13 * weight);
  EXPECT_NEAR(r.template tail<dim - 1>().norm(), mu * (r(0) + 1.05 * weight), 1e-13 * weight);
  EXPECT_LE(std::abs(u(0)), 1e-13 * g);
  EXPECT_GT(u.template tail<dim - 1>().norm(), 1e-3 * g);
}

TEST(CdGaussSeidel, CohesionHoldsOrLetsGo2D) { cohesion_holds_or_lets_go<2>(); }
TEST(CdGaussSeidel, CohesionHoldsOrLetsGo3D) { cohesion_holds_or_lets_go<3>(); }

// Quad and Maxm as defined (dem/cd_gauss_seidel.h), recomputed from two runs that stop after
// k and k + 1 sweeps from the same start in the same order (the sweeps are deterministic).
template <int dim>
void measures_follow_their_definitions() {
  const BallScene<dim> s = deposited_heap<dim>(60, 5);
  const ContactProblem<dim> problem = s.gravity_problem(0.4);
  GaussSeidelOptions o;
  o.tolerance = 0;
  o.max_sweeps = 7;
  std::vector<Vec<dim>> before, after;
  solve_gauss_seidel(problem, before, o);
  o.max_sweeps = 8;
  const GaussSeidelReport report = solve_gauss_seidel(problem, after, o);
  EXPECT_EQ(report.sweeps, 8);
  EXPECT_FALSE(report.converged);
  double change = 0, largest = 0, impulse = 0;
  int active = 0;
  for (std::size_t c = 0; c < after.size(); ++c) {
    const double d = (after[c] - before[c]).norm();
    if (after[c].norm() == 0 && d == 0) continue;
    ++active;
    change += d * d;
    largest = std::max(largest, d);
    impulse += after[c].norm();
  }
  const double mean = impulse / active;
  EXPECT_EQ(report.active_contacts, active);
  EXPECT_NEAR(report.quad, std::sqrt(change / active) / mean, 1e-12 * report.quad);
  EXPECT_NEAR(report.maxm, largest / mean, 1e-12 * report.maxm);
  EXPECT_NEAR(report.natural_map_error, natural_map_error(problem, after), 0.0);
  EXPECT_GT(report.maxm, report.quad);  // the max exceeds the quadratic mean unless all equal
}

TEST(CdGaussSeidel, QuadAndMaxmFollowTheirDefinitions2D) { measures_follow_their_definitions<2>(); }
TEST(CdGaussSeidel, QuadAndMaxmFollowTheirDefinitions3D) { measures_follow_their_definitions<3>(); }

// A heap of frictionless balls: the velocities after the step are unique, whatever the
// (non-unique, hyperstatic) impulses: v⁺ = v_free + M⁻¹ Hᵀ r minimises the kinetic energy
// ½|v − v_free|²_M under non-penetration H_n v ≥ 0, a strictly convex problem. Every
// criterion, random order under two seeds and relaxation must reach it; the same seed gives
// the same impulses bit for bit. Tolerance 1e-12 on each criterion: the velocities are off
// by the residual times the inverse's Lipschitz constant, about the inverse convergence rate
// of the sweeps (~1e4 on a heap twenty balls high): 1e-8 of g dt; asserted to 1e-6 of g dt.
// (With friction the deposited heap need not be at rest: the deposition places each ball
// stably under its own weight, not under the loads of the balls placed later, and a ball on
// the floor pushed sideways by those above rolls.)
template <int dim>
void frictionless_heap_velocities_are_unique() {
  const BallScene<dim> s = deposited_heap<dim>(80, 9);
  const ContactProblem<dim> problem = s.gravity_problem(0.0);
  const std::vector<Vec<dim>> free(s.center.size(), -kGravity * kTimeStep * up<dim>());
  struct Case {
    ConvergenceCriterion criterion;
    SweepOrder order;
    std::uint64_t seed;
    double relaxation;
  };
  std::vector<std::vector<Vec<dim>>> solutions, velocities;
  for (const Case c : {Case{ConvergenceCriterion::natural_map, SweepOrder::fixed, 0, 1.0},
                       Case{ConvergenceCriterion::quad, SweepOrder::fixed, 0, 1.0},
                       Case{ConvergenceCriterion::maxm, SweepOrder::fixed, 0, 1.0},
                       Case{ConvergenceCriterion::quad, SweepOrder::random, 1, 1.0},
                       Case{ConvergenceCriterion::quad, SweepOrder::random, 2, 1.0},
                       Case{ConvergenceCriterion::quad, SweepOrder::random, 1, 1.0},
                       Case{ConvergenceCriterion::quad, SweepOrder::fixed, 0, 1.4},
                       Case{ConvergenceCriterion::quad, SweepOrder::fixed, 0, 0.8}}) {
    GaussSeidelOptions o;
    o.criterion = c.criterion;
    o.order = c.order;
    o.seed = c.seed;
    o.relaxation = c.relaxation;
    o.tolerance = 1e-12;
    o.max_sweeps = 200000;
    std::vector<Vec<dim>> r;
    const GaussSeidelReport report = solve_gauss_seidel(problem, r, o);
    EXPECT_TRUE(report.converged) << static_cast<int>(c.criterion) << " " << c.seed;
    solutions.push_back(r);
    velocities.push_back(s.velocities_after(free, r));
  }
  for (std::size_t k = 1; k < velocities.size(); ++k)
    for (std::size_t b = 0; b < s.center.size(); ++b)
      EXPECT_LE((velocities[k][b] - velocities[0][b]).norm(), 1e-6 * kGravity * kTimeStep)
          << "case " << k << ", ball " << b;
  EXPECT_EQ(solutions[3], solutions[5]);  // the same seed, the same sweeps
}

TEST(CdGaussSeidel, FrictionlessHeapVelocitiesAreUnique2D) {
  frictionless_heap_velocities_are_unique<2>();
}
TEST(CdGaussSeidel, FrictionlessHeapVelocitiesAreUnique3D) {
  frictionless_heap_velocities_are_unique<3>();
}

// Warm started from its solution, the column needs one sweep that changes nothing.
TEST(CdGaussSeidel, WarmStartFromTheSolutionStopsAtOnce) {
  const BallScene<3> s = column<3>(6);
  const ContactProblem<3> problem = s.gravity_problem(0.4);
  std::vector<Vec<3>> r;
  solve_gauss_seidel(problem, r, tight());
  GaussSeidelOptions o = tight(ConvergenceCriterion::maxm);
  o.tolerance = 1e-12;
  const GaussSeidelReport report = solve_gauss_seidel(problem, r, o);
  EXPECT_EQ(report.sweeps, 1);
  EXPECT_TRUE(report.converged);
}

TEST(CdGaussSeidel, SweepCapAndBadOptions) {
  const BallScene<3> s = column<3>(20);
  const ContactProblem<3> problem = s.gravity_problem(0.4);
  std::vector<Vec<3>> r;
  GaussSeidelOptions o = tight();
  o.max_sweeps = 3;
  const GaussSeidelReport report = solve_gauss_seidel(problem, r, o);
  EXPECT_EQ(report.sweeps, 3);
  EXPECT_FALSE(report.converged);
  for (const auto bad : {GaussSeidelOptions{-1.0}, GaussSeidelOptions{1e-4, 0},
                         GaussSeidelOptions{1e-4, 10, ConvergenceCriterion::quad, 2.0}})
    EXPECT_THROW(solve_gauss_seidel(problem, r, bad), InputError);
  ContactProblem<3> wrong = problem;
  wrong.friction.pop_back();
  EXPECT_THROW(solve_gauss_seidel(wrong, r), InputError);
  wrong = problem;
  wrong.cohesion.assign(problem.contacts(), -1.0);
  EXPECT_THROW(solve_gauss_seidel(wrong, r), InputError);
}

}  // namespace
