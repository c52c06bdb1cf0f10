// Contact dynamics' Gauss–Seidel against Siconos 4.4 (fc3d_nsgs, fc2d_nsgs_sbm), the
// independent oracle (dem/cd_gauss_seidel.h, tests/dem/siconos_oracle.h): problems with known
// solutions (a ball on a floor, a column: the weights), and heaps of about a hundred balls
// deposited between walls under one step of gravity, solved by both from rest in the same
// contact order to the same natural-map tolerance; 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "dem/cd_gauss_seidel.h"
#include "tests/dem/cd_test_util.h"
#include "tests/dem/siconos_oracle.h"

using namespace forcechain;
using namespace forcechain::dem;
using namespace forcechain::dem::testing;

namespace {

// Both solvers on the column of n balls: contact k carries the weight of balls k … n − 1,
// no tangential impulse. Tolerance 1e-12 on the natural-map error (Siconos' own criterion
// for it, ours for us); W is tridiagonal with cond(W) ≈ n² = 100, so each impulse is within
// ~1e-10 of its weight: asserted to 1e-9.
template <int dim>
void both_carry_the_weights(int n) {
  const BallScene<dim> s = column<dim>(n);
  const ContactProblem<dim> problem = s.gravity_problem(0.4);
  std::vector<Vec<dim>> ours;
  ASSERT_TRUE(solve_gauss_seidel(problem, ours, natural_map_criterion(1e-12)).converged);
  siconos::Problem<dim> oracle(problem);
  // fc2d_nsgs_sbm evaluates only the light error (with a full check at the end).
  const auto theirs = oracle.nsgs(
      {}, 1e-12, 100000,
      dim == 3 ? siconos::ErrorEvaluation::full : siconos::ErrorEvaluation::light_full_final);
  ASSERT_EQ(theirs.info, 0) << theirs.sweeps << " sweeps, error " << theirs.error;
  expect_column_weights(s, ours, 1e-9);
  expect_column_weights(s, siconos::blocks<dim>(theirs.reaction), 1e-9);
}

TEST(CdSiconos, BallOnAFloor2D) { both_carry_the_weights<2>(1); }
TEST(CdSiconos, BallOnAFloor3D) { both_carry_the_weights<3>(1); }
TEST(CdSiconos, ColumnOfTen2D) { both_carry_the_weights<2>(10); }
TEST(CdSiconos, ColumnOfTen3D) { both_carry_the_weights<3>(10); }

// A heap of balls deposited between walls (hyperstatic: about dim + 1 contacts per ball, so
// the impulses are not unique), one step of gravity from rest, μ = 0.4. Both solvers sweep
// the contacts in the same order from r = 0 and solve each contact exactly (ours in closed
// form or by Newton on the slip angle to round-off, Siconos by its nonsmooth Newton to
// round-off), so both follow one sequence of iterates and stop at the first sweep whose
// natural-map error is below 1e-10 (the same function, checked below on both solutions).
// They agree on:
//  - the errors: ours and Siconos' of the same impulses to 1e-14 (absolute, the error being
//    relative already: round-off in u = W r + q, summed in another order);
//  - the impulses: to 1e-6 of the largest. They are tied only by the common sequence of
//    iterates; near convergence each sweep still moves them by about the error's size or
//    more (the error measures velocities, the impulses follow through W⁻¹, large on a tall
//    heap), and the two solvers' errors, differing by round-off, may cross the tolerance a
//    few sweeps apart: the impulses then differ by a few sweeps' changes, far below 1e-6.
// Without friction the velocities after the step are unique (dem/test_cd_gauss_seidel.cpp):
// ours in random order and Siconos' in its order agree on them to 1e-6 of g dt.
template <int dim>
void heap_agrees_with_siconos(std::size_t balls) {
  const BallScene<dim> s = deposited_heap<dim>(balls, 17);
  const double tolerance = 1e-10;
  const auto evaluation =
      dim == 3 ? siconos::ErrorEvaluation::full : siconos::ErrorEvaluation::light_full_final;
  {
    const ContactProblem<dim> problem = s.gravity_problem(0.4);
    ASSERT_GT(problem.contacts(), static_cast<int>(dim * balls / 2));
    std::vector<Vec<dim>> ours;
    const GaussSeidelReport report =
        solve_gauss_seidel(problem, ours, natural_map_criterion(tolerance));
    ASSERT_TRUE(report.converged) << report.sweeps;
    siconos::Problem<dim> oracle(problem);
    const auto nsgs = oracle.nsgs({}, tolerance, 100000, evaluation);
    ASSERT_EQ(nsgs.info, 0) << nsgs.sweeps << " sweeps, error " << nsgs.error;
    const std::vector<Vec<dim>> theirs = siconos::blocks<dim>(nsgs.reaction);
    for (const std::vector<Vec<dim>>* r : {&std::as_const(ours), &theirs}) {
      const double mine = natural_map_error(problem, *r);
      EXPECT_LE(mine, tolerance);
      EXPECT_NEAR(mine, oracle.error(siconos::flat(*r)), 1e-14);
    }
    double largest = 0, difference = 0;
    for (int c = 0; c < problem.contacts(); ++c) {
      largest = std::max(largest, theirs[c].norm());
      difference = std::max(difference, (ours[c] - theirs[c]).norm());
    }
    EXPECT_LE(difference, 1e-6 * largest);
    std::printf(
        "[ heap %dD ] %d balls, %d contacts, mu 0.4: %d sweeps (Siconos %d), "
        "max |r - r_siconos| / max |r| = %.2e\n",
        dim, static_cast<int>(balls), problem.contacts(), report.sweeps, nsgs.sweeps,
        difference / largest);
  }
  const ContactProblem<dim> problem = s.gravity_problem(0.0);
  std::vector<Vec<dim>> ours;
  GaussSeidelOptions o = natural_map_criterion(tolerance);
  o.order = SweepOrder::random;
  o.seed = 4;
  ASSERT_TRUE(solve_gauss_seidel(problem, ours, o).converged);
  siconos::Problem<dim> oracle(problem);
  const auto nsgs = oracle.nsgs({}, tolerance, 100000, evaluation);
  ASSERT_EQ(nsgs.info, 0) << nsgs.sweeps << " sweeps, error " << nsgs.error;
  const std::vector<Vec<dim>> free(s.center.size(), -kGravity * kTimeStep * up<dim>());
  const auto v = s.velocities_after(free, ours);
  const auto w = s.velocities_after(free, siconos::blocks<dim>(nsgs.reaction));
  double difference = 0;
  for (std::size_t b = 0; b < v.size(); ++b)
    difference = std::max(difference, (v[b] - w[b]).norm());
  EXPECT_LE(difference, 1e-6 * kGravity * kTimeStep);
}

TEST(CdSiconos, HeapAgreesWithSiconos2D) { heap_agrees_with_siconos<2>(120); }
TEST(CdSiconos, HeapAgreesWithSiconos3D) { heap_agrees_with_siconos<3>(100); }

}  // namespace
