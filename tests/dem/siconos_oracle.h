#pragma once
// A ContactProblem handed to Siconos' numerics (4.4, libsiconos-numerics-dev): the independent
// solver that the contact-dynamics tests check against and bench_cd_siconos measures against.
// Only tests and benchmarks include this; no module depends on Siconos.
//
// The problem goes over as it is: W as a sparse-block matrix (SBM, Siconos' format for its
// Gauss–Seidel, blocks column-major as Eigen's), the same blocks in the same contact order,
// q and μ. Siconos' frame convention is this one (normal first, u = W r + q, r in the Coulomb
// cone, De Saxcé's form: fc3d/fc2d problems of Acary & Brogliato 2008).
// Siconos' headers are C99: `restrict` is no C++ keyword.
#define restrict __restrict
#include <FrictionContactProblem.h>
#include <Friction_cst.h>
#include <NumericsMatrix.h>
#include <SolverOptions.h>
#include <SparseBlockMatrix.h>
#include <fc2d_Solvers.h>
#include <fc2d_compute_error.h>
#include <fc3d_Solvers.h>
#include <fc3d_compute_error.h>
#undef restrict

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "dem/cd_problem.h"

namespace forcechain::dem::siconos {

struct NsgsResult {
  std::vector<double> reaction, velocity;  // dim per contact, flat
  int info = -1;                           // 0: converged
  int sweeps = 0;
  double error = 0;  // Siconos' own final error (its criterion)
};

/// Siconos' error evaluation in its NSGS: `full` the natural-map error (fc3d_compute_error)
/// after every sweep, `light` ‖Δr‖/‖r‖ of the sweep (cheap), `light_full_final` light with a
/// full check at the end (Siconos' default).
enum class ErrorEvaluation { full, light, light_full_final };

template <int dim>
class Problem {
 public:
  explicit Problem(const ContactProblem<dim>& p) {
    const int n = p.contacts();
    const DelassusMatrix<dim>& w = p.delassus;
    SparseBlockStructuredMatrix* sbm = SBM_new();
    sbm->nbblocks = static_cast<unsigned>(n + w.off_diagonal_blocks());
    sbm->blocknumber0 = sbm->blocknumber1 = static_cast<unsigned>(n);
    sbm->blocksize0 = static_cast<unsigned*>(std::malloc(n * sizeof(unsigned)));
    sbm->blocksize1 = static_cast<unsigned*>(std::malloc(n * sizeof(unsigned)));
    for (int c = 0; c < n; ++c) sbm->blocksize0[c] = sbm->blocksize1[c] = dim * (c + 1);
    sbm->filled1 = n + 1;
    sbm->filled2 = sbm->nbblocks;
    sbm->index1_data = static_cast<size_t*>(std::malloc((n + 1) * sizeof(size_t)));
    sbm->index2_data = static_cast<size_t*>(std::malloc(sbm->nbblocks * sizeof(size_t)));
    sbm->block = static_cast<double**>(std::malloc(sbm->nbblocks * sizeof(double*)));
    std::size_t b = 0;
    const auto put = [&](int column, const Mat<dim>& block) {
      sbm->index2_data[b] = column;
      sbm->block[b] = static_cast<double*>(std::malloc(dim * dim * sizeof(double)));
      std::memcpy(sbm->block[b], block.data(), dim * dim * sizeof(double));
      ++b;
    };
    for (int c = 0; c < n; ++c) {
      sbm->index1_data[c] = b;
      bool diagonal_done = false;
      for (std::size_t k = w.row_begin(c); k < w.row_end(c); ++k) {
        if (!diagonal_done && w.column(k) > c) {
          put(c, w.diagonal(c));
          diagonal_done = true;
        }
        put(w.column(k), w.block(k));
      }
      if (!diagonal_done) put(c, w.diagonal(c));
    }
    sbm->index1_data[n] = b;
    NumericsMatrix* m = NM_new_SBM(dim * n, dim * n, sbm);
    auto* q = static_cast<double*>(std::malloc(dim * n * sizeof(double)));
    auto* mu = static_cast<double*>(std::malloc(n * sizeof(double)));
    for (int c = 0; c < n; ++c) {
      for (int d = 0; d < dim; ++d) q[dim * c + d] = p.free_velocity[c](d);
      mu[c] = p.friction[c];
    }
    problem_ = frictionContactProblem_new_with_data(dim, n, m, q, mu);
  }
  ~Problem() { frictionContactProblem_free(problem_); }
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  ::FrictionContactProblem* get() { return problem_; }
  int contacts() const { return problem_->numberOfContacts; }

  /// Siconos' NSGS (fc3d_nsgs with its default local solver, the hybrid nonsmooth Newton on
  /// Alart–Curnier's function with projected-gradient safeguard; fc2d_nsgs_sbm in 2D) from
  /// `start`, contacts in their order every sweep.
  NsgsResult nsgs(const std::vector<double>& start, double tolerance, int max_sweeps,
                  ErrorEvaluation evaluation) {
    SolverOptions* options =
        solver_options_create(dim == 3 ? SICONOS_FRICTION_3D_NSGS : SICONOS_FRICTION_2D_NSGS);
    options->iparam[SICONOS_IPARAM_MAX_ITER] = max_sweeps;
    options->dparam[SICONOS_DPARAM_TOL] = tolerance;
    options->iparam[SICONOS_FRICTION_3D_IPARAM_ERROR_EVALUATION] =
        evaluation == ErrorEvaluation::full ? SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_FULL
        : evaluation == ErrorEvaluation::light
            ? SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_LIGHT
            : SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_LIGHT_WITH_FULL_FINAL;
    NsgsResult result;
    result.reaction = start;
    result.reaction.resize(dim * contacts(), 0.0);
    result.velocity.assign(dim * contacts(), 0.0);
    result.info = 1;  // fc3d_nsgs returns at once when given info == 0
    if constexpr (dim == 3)
      fc3d_nsgs(problem_, result.reaction.data(), result.velocity.data(), &result.info, options);
    else
      fc2d_nsgs_sbm(problem_, result.reaction.data(), result.velocity.data(), &result.info,
                    options);
    result.sweeps = options->iparam[SICONOS_IPARAM_ITER_DONE];
    result.error = options->dparam[SICONOS_DPARAM_RESIDU];
    solver_options_delete(options);
    return result;
  }

  /// Siconos' natural-map error of impulses r (fc3d_compute_error / fc2d_compute_error,
  /// normalised by max(‖q‖, ‖r‖, ‖u‖)).
  double error(const std::vector<double>& r) {
    std::vector<double> z = r, u(r.size());
    double e = 0;
    double norm_q = 0;
    for (int k = 0; k < dim * contacts(); ++k) norm_q += problem_->q[k] * problem_->q[k];
    norm_q = std::sqrt(norm_q);
    if constexpr (dim == 3)
      fc3d_compute_error(problem_, z.data(), u.data(), 0.0, nullptr, norm_q, &e);
    else
      fc2d_compute_error(problem_, z.data(), u.data(), 0.0, norm_q, &e);
    return e;
  }

 private:
  ::FrictionContactProblem* problem_ = nullptr;
};

template <int dim>
std::vector<double> flat(const std::vector<Vec<dim>>& r) {
  std::vector<double> x(dim * r.size());
  for (std::size_t c = 0; c < r.size(); ++c)
    for (int d = 0; d < dim; ++d) x[dim * c + d] = r[c](d);
  return x;
}

template <int dim>
std::vector<Vec<dim>> blocks(const std::vector<double>& x) {
  std::vector<Vec<dim>> r(x.size() / dim);
  for (std::size_t c = 0; c < r.size(); ++c)
    for (int d = 0; d < dim; ++d) r[c](d) = x[dim * c + d];
  return r;
}

}  // namespace forcechain::dem::siconos
