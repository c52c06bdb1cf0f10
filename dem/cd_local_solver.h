#pragma once
// One contact's frictional problem solved exactly, the other contacts' impulses held fixed
// (physics.md §4): given its diagonal Delassus block W (dim × dim, positive definite), the
// local free velocity q (q_c plus what the other impulses do at c) and μ, find r with
//   u = W r + q,   K_μ ∋ r ⊥ u + μ|u_t| e_n ∈ K_μ*        (dem/cd_problem.h)
// by enumerating what the contact can do:
//   open   q_n ≥ 0: r = 0 (then u = q opens or grazes);
//   stick  u = 0: r = −W⁻¹ q, if it lies in the cone;
//   slide  u_n = 0, u_t ≠ 0, r = r_n (1, −μ û_t) on the cone's surface, r_n = −q_n / (n·W d).
// In 2D the slip direction is ±t: closed form. In 3D it is the angle φ of û_t = (cos φ,
// sin φ), a root of the trigonometric polynomial of degree 2 that says u_t ∥ û_t (the
// enumerative local solver of Siconos, fc3d_unitary_enumerative, reduces the same case to a
// quartic); it is found by Newton from the slip direction of the frictionless impulse, and
// where Newton fails by all the roots of the quartic z² g(z) (z = e^{iφ}, a companion
// matrix's eigenvalues), each polished by Newton in φ and checked. A ball–ball or
// ball–wall block is exactly diag(a, b, b) (the levers lie along n): its slip direction is
// then q_t's, in closed form.
#include "core/vec.h"

namespace forcechain::dem {

enum class ContactStatus { open, stick, slide };

template <int dim>
struct LocalSolution {
  Vec<dim> reaction = Vec<dim>::Zero();  // r [N·s]
  ContactStatus status = ContactStatus::open;
};

/// How the 3D slide is found. `ball_closed_form`: a block diag(a, b, b) in closed form, any
/// other as `general`; `general`: Newton on the slip angle from two first guesses, then the
/// quartic's roots; `roots`: the quartic's roots alone (to test that path, and for blocks
/// where Newton is known to fail).
enum class SlideMethod { ball_closed_form, general, roots };

/// The exact solver of one contact, set up once for its block W and μ (the inverse of W and
/// the shape of the block) and called with every new q (each Gauss–Seidel sweep).
template <int dim>
class SingleContactSolver {
 public:
  SingleContactSolver() = default;
  /// Throws NumericalError when W is not positive definite (its symmetric part's Cholesky
  /// factorization fails) or not finite; InputError for μ < 0 or not finite.
  SingleContactSolver(const Mat<dim>& w, double mu,
                      SlideMethod method = SlideMethod::ball_closed_form);

  LocalSolution<dim> solve(const Vec<dim>& q) const;

  const Mat<dim>& delassus() const noexcept { return w_; }
  double friction() const noexcept { return mu_; }

 private:
  LocalSolution<dim> slide(const Vec<dim>& q, const Vec<dim>& stick) const;

  Mat<dim> w_ = Mat<dim>::Identity();
  Mat<dim> inverse_ = Mat<dim>::Identity();
  double mu_ = 0;
  SlideMethod method_ = SlideMethod::ball_closed_form;
  bool ball_shape_ = false;  // W = diag(a, b, b) to round-off (3D)
};

/// One-off form of SingleContactSolver(w, mu, method).solve(q).
template <int dim>
LocalSolution<dim> solve_single_contact(const Mat<dim>& w, const Vec<dim>& q, double mu,
                                        SlideMethod method = SlideMethod::ball_closed_form);

}  // namespace forcechain::dem
