#include "dem/cd_gauss_seidel.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "core/errors.h"
#include "dem/cd_local_solver.h"

namespace forcechain::dem {

namespace {

void check_options(const GaussSeidelOptions& o) {
  require_input(
      std::isfinite(o.tolerance) && o.tolerance >= 0,
      "Gauss-Seidel tolerance = " + figure(o.tolerance) + "; expected a finite value >= 0");
  require_input(o.max_sweeps >= 1, "Gauss-Seidel sweep cap = " + std::to_string(o.max_sweeps) +
                                       "; expected at least 1");
  require_input(o.relaxation > 0 && o.relaxation < 2,
                "Gauss-Seidel relaxation = " + figure(o.relaxation) + "; expected 0 < omega < 2");
}

/// Sums of one sweep for the criteria.
struct SweepSums {
  double change_squared = 0, largest_change_squared = 0, impulse = 0;
  int active = 0, sliding = 0, open = 0;
};

template <int dim>
double measure(const SweepSums& s, double sum) {
  if (s.active == 0) return 0;
  const double mean = s.impulse / s.active;
  if (!(mean > 0)) return sum > 0 ? INFINITY : 0;
  return sum / mean;
}

}  // namespace

template <int dim>
GaussSeidelReport solve_gauss_seidel(const ContactProblem<dim>& problem, std::vector<Vec<dim>>& r,
                                     const GaussSeidelOptions& options) {
  check_options(options);
  problem.validate();
  const int n = problem.contacts();
  if (static_cast<int>(r.size()) != n) r.assign(n, Vec<dim>::Zero());
  const DelassusMatrix<dim>& w = problem.delassus;

  std::vector<SingleContactSolver<dim>> local(n);
  for (int c = 0; c < n; ++c) {
    try {
      local[c] = SingleContactSolver<dim>(
          w.diagonal(c), problem.friction[c],
          options.use_ball_shape ? SlideMethod::ball_closed_form : SlideMethod::general);
    } catch (const NumericalError& e) {
      throw NumericalError("contact " + std::to_string(c) + ": " + e.what());
    }
  }
  // With cohesion c the law holds for r' = r + c e_n, and u = W_cc r' + (q − c W_cc e_n).
  const bool cohesive = !problem.cohesion.empty();
  std::vector<Vec<dim>> cohesion_shift;
  if (cohesive) {
    cohesion_shift.resize(n);
    for (int c = 0; c < n; ++c) cohesion_shift[c] = problem.cohesion[c] * w.diagonal(c).col(0);
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 engine(options.seed);
  const double omega = options.relaxation;

  GaussSeidelReport report;
  SweepSums sums;
  double error = INFINITY;
  for (int sweep = 1; sweep <= options.max_sweeps; ++sweep) {
    if (options.order == SweepOrder::random) std::shuffle(order.begin(), order.end(), engine);
    sums = SweepSums{};
    for (int index = 0; index < n; ++index) {
      const int c = order[index];
      Vec<dim> q = problem.free_velocity[c] + w.off_diagonal_product(c, r);
      if (cohesive) q -= cohesion_shift[c];
      const LocalSolution<dim> s = local[c].solve(q);
      Vec<dim> next = s.reaction;
      if (omega != 1) {
        next = omega * next +
               (1 - omega) *
                   (cohesive ? Vec<dim>(r[c] + problem.cohesion[c] * Vec<dim>::UnitX()) : r[c]);
        if (omega > 1) next = project_on_coulomb_cone<dim>(next, problem.friction[c]);
      }
      if (cohesive) next(0) -= problem.cohesion[c];
      const double change = (next - r[c]).squaredNorm();
      const double size = next.norm();
      if (size > 0 || change > 0) {
        ++sums.active;
        sums.change_squared += change;
        sums.largest_change_squared = std::max(sums.largest_change_squared, change);
        sums.impulse += size;
      }
      sums.open += s.status == ContactStatus::open;
      sums.sliding += s.status == ContactStatus::slide;
      r[c] = next;
    }
    if (!std::isfinite(sums.change_squared + sums.impulse)) {
      for (int c = 0; c < n; ++c)
        if (!r[c].allFinite())
          throw NumericalError("Gauss-Seidel: impulse of contact " + std::to_string(c) +
                               " not finite at sweep " + std::to_string(sweep) +
                               " (free velocity " + figure(problem.free_velocity[c](0)) +
                               " normal, W_nn " + figure(w.diagonal(c)(0, 0)) + ")");
    }
    report.sweeps = sweep;
    report.quad = measure<dim>(sums, std::sqrt(sums.change_squared / std::max(sums.active, 1)));
    report.maxm = measure<dim>(sums, std::sqrt(sums.largest_change_squared));
    double value = 0;
    switch (options.criterion) {
      case ConvergenceCriterion::quad:
        value = report.quad;
        break;
      case ConvergenceCriterion::maxm:
        value = report.maxm;
        break;
      case ConvergenceCriterion::natural_map:
        value = error = natural_map_error(problem, r);
        break;
    }
    if (value <= options.tolerance) {
      report.converged = true;
      break;
    }
  }
  report.active_contacts = sums.active;
  report.sliding_contacts = sums.sliding;
  report.open_contacts = sums.open;
  report.natural_map_error = options.criterion == ConvergenceCriterion::natural_map
                                 ? error
                                 : natural_map_error(problem, r);
  return report;
}

template GaussSeidelReport solve_gauss_seidel(const ContactProblem<2>&, std::vector<Vec<2>>&,
                                              const GaussSeidelOptions&);
template GaussSeidelReport solve_gauss_seidel(const ContactProblem<3>&, std::vector<Vec<3>>&,
                                              const GaussSeidelOptions&);

}  // namespace forcechain::dem
