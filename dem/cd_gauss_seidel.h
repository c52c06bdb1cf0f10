#pragma once
// Nonlinear Gauss–Seidel over all contacts of a ContactProblem (physics.md §4; Jean & Moreau
// 1992, Jean 1999): each contact in turn is solved exactly with the others' impulses fixed
// (dem/cd_local_solver.h), its local free velocity q_c + Σ_{k≠c} W_ck r_k read from its row
// of W, until the impulses stop changing.
//
// Convergence, measured after every sweep on the contacts that carry or carried an impulse
// (the "active" ones, n_a of them), with Δr_c the change of r_c in the sweep and
// ⟨|r|⟩ = Σ|r_c|/n_a the mean impulse (after LMGC90's nlgs criteria, on impulses):
//   quad = √(Σ|Δr_c|²/n_a) / ⟨|r|⟩    the quadratic mean change ("Quad"),
//   maxm = max|Δr_c| / ⟨|r|⟩          the largest change ("Maxm").
// Either can be the stopping criterion, or the natural-map error of the whole problem
// (natural_map_error, dem/cd_problem.h: Siconos' measure), which costs one product W r per
// sweep. Whatever stops it, the report carries all three for the final impulses.
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "dem/cd_problem.h"

namespace forcechain::dem {

enum class ConvergenceCriterion { quad, maxm, natural_map };
enum class SweepOrder { fixed, random };

struct GaussSeidelOptions {
  double tolerance = 1e-4;  // of the criterion
  int max_sweeps = 1000;
  ConvergenceCriterion criterion = ConvergenceCriterion::quad;
  /// r_c ← ω r_c^local + (1 − ω) r_c, ω ∈ (0, 2); 1: plain Gauss–Seidel. Over-relaxed
  /// impulses (ω > 1) are projected back on the (cohesion-shifted) Coulomb cone.
  double relaxation = 1;
  /// fixed: contacts 0, 1, …, n − 1 every sweep; random: a new permutation each sweep,
  /// drawn from `seed` (the same seed gives the same sweeps).
  SweepOrder order = SweepOrder::fixed;
  std::uint64_t seed = 0;
  /// false: the general 3D local slide for every block (SingleContactSolver), for benchmarks.
  bool use_ball_shape = true;
};

struct GaussSeidelReport {
  int sweeps = 0;
  double quad = 0;  // of the last sweep
  double maxm = 0;  // of the last sweep
  bool converged = false;
  double natural_map_error = 0;  // of the returned impulses, computed afresh
  int active_contacts = 0;       // n_a of the last sweep
  int sliding_contacts = 0;      // on the cone's surface with u_t ≠ 0, last sweep
  int open_contacts = 0;         // r = 0 by q_n ≥ 0, last sweep
};

/// Solves `problem` from the impulses in `r` (the warm start: the previous step's, or zeros;
/// resized to the contact count if it does not fit) and leaves the solution there. Throws
/// InputError for a negative or non-finite tolerance (0 runs max_sweeps), max_sweeps < 1, ω
/// outside (0, 2), or a bad problem (ContactProblem::validate); NumericalError for a
/// diagonal block that is not positive definite or a non-finite impulse (naming the contact
/// and the sweep). Not converging within max_sweeps is no error: the report says so.
template <int dim>
GaussSeidelReport solve_gauss_seidel(const ContactProblem<dim>& problem, std::vector<Vec<dim>>& r,
                                     const GaussSeidelOptions& options = {});

}  // namespace forcechain::dem
