#pragma once
// The frictional contact problem of contact dynamics (physics.md §4), in the contact frames:
// for every contact c find the impulse r_c and the relative velocity u_c with
//
//   u = W r + q,    K_μ ∋ r_c  ⊥  u_c + μ |u_c,t| e_n ∈ K_μ*                       (De Saxcé)
//
// W the Delassus operator (dem/cd_delassus.h), q the free relative velocity, K_μ = {r :
// |r_t| ≤ μ r_n} the Coulomb cone and K_μ* = {v : μ |v_t| ≤ v_n} its dual. The bipotential
// form holds Signorini (u_n ≥ 0, r_n ≥ 0, u_n r_n = 0) and Coulomb (stick: |r_t| ≤ μ r_n with
// u_t = 0; slide: r_t = −μ r_n u_t/|u_t|) in one cone complementarity (De Saxcé & Feng, Int. J.
// Mech. Sci. 33 (1991); the form Siconos' fc2d/fc3d problems take, Acary & Brogliato 2008).
//
// Components: (n, t) in 2D, (n, t1, t2) in 3D, in each contact's orthonormal frame. Signs
// (those of Siconos and LMGC90): the normal n points from particle i to particle j (or the
// wall); u is the velocity of j's material point minus i's at the contact, so u_n > 0 opens
// the contact; r is the impulse of i on j [N·s] (−r acts on i), so r_n > 0 is compressive, as
// the normal force of ContactNetwork (design.md).
//
// Cohesion: a tensile threshold c ≥ 0 per contact [N·s]: r_n ≥ −c, the Coulomb cone's apex
// shifted to −c e_n (|r_t| ≤ μ (r_n + c): Mohr–Coulomb with a cohesion μc). The law is then
// the one above for r + c e_n, and while u_n > 0 the contact pulls with r_n = −c.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/vec.h"

namespace forcechain::dem {

/// The Delassus operator W in blocks of dim × dim, one per pair of contacts that share a
/// moving particle. Diagonal blocks W_cc are held apart from the others, and the off-diagonal
/// blocks of one block row lie contiguously with their column indices (CSR of blocks), so that
/// a Gauss–Seidel sweep reads one row as one run of memory.
template <int dim>
class DelassusMatrix {
 public:
  using Block = Mat<dim>;

  DelassusMatrix() = default;
  /// From its parts: `diagonal` (one block per contact), and for block row c the off-diagonal
  /// blocks block[row_start[c] .. row_start[c + 1]) in columns column[...], each column ≠ c,
  /// increasing within a row. Throws InputError when the sizes or the columns do not fit.
  DelassusMatrix(std::vector<Block> diagonal, std::vector<std::size_t> row_start,
                 std::vector<int> column, std::vector<Block> block);
  /// From a dense matrix of (dim·n)², keeping the off-diagonal blocks with any entry whose
  /// magnitude exceeds `drop` (for tests and problems that come dense).
  static DelassusMatrix from_dense(const Eigen::MatrixXd& dense, double drop = 0);

  int contacts() const noexcept { return static_cast<int>(diagonal_.size()); }
  const Block& diagonal(int c) const noexcept { return diagonal_[c]; }
  std::size_t row_begin(int c) const noexcept { return row_start_[c]; }
  std::size_t row_end(int c) const noexcept { return row_start_[c + 1]; }
  int column(std::size_t k) const noexcept { return column_[k]; }
  const Block& block(std::size_t k) const noexcept { return block_[k]; }
  std::size_t off_diagonal_blocks() const noexcept { return block_.size(); }

  /// Σ_{k ≠ c} W_ck r_k: what the other contacts' impulses do at contact c.
  Vec<dim> off_diagonal_product(int c, const std::vector<Vec<dim>>& r) const noexcept {
    Vec<dim> sum = Vec<dim>::Zero();
    for (std::size_t k = row_start_[c], end = row_start_[c + 1]; k < end; ++k)
      sum.noalias() += block_[k] * r[column_[k]];
    return sum;
  }
  /// u += W r.
  void multiply_add(const std::vector<Vec<dim>>& r, std::vector<Vec<dim>>& u) const;

 private:
  std::vector<Block> diagonal_;
  std::vector<std::size_t> row_start_{0};
  std::vector<int> column_;
  std::vector<Block> block_;
};

/// The whole of W, dense (tests). Defined here, not in the module: a dynamic Eigen matrix
/// must be allocated and freed by code built alike, and the module is built with
/// -march=native, whose wider alignment makes Eigen allocate differently (CMakeLists.txt).
template <int dim>
Eigen::MatrixXd dense(const DelassusMatrix<dim>& w) {
  const int n = w.contacts();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(dim * n, dim * n);
  for (int c = 0; c < n; ++c) {
    m.block<dim, dim>(dim * c, dim * c) = w.diagonal(c);
    for (std::size_t k = w.row_begin(c); k < w.row_end(c); ++k)
      m.block<dim, dim>(dim * c, dim * w.column(k)) = w.block(k);
  }
  return m;
}

/// The problem (W, q, μ[, c]) of one contact-dynamics step.
template <int dim>
struct ContactProblem {
  DelassusMatrix<dim> delassus;         // W [1/kg]
  std::vector<Vec<dim>> free_velocity;  // q: u when r = 0 [m/s]
  std::vector<double> friction;         // μ ≥ 0 per contact
  std::vector<double> cohesion;         // c ≥ 0 per contact [N·s]; empty: none

  int contacts() const noexcept { return delassus.contacts(); }
  double cohesion_of(int c) const noexcept { return cohesion.empty() ? 0.0 : cohesion[c]; }
  /// Throws InputError naming the first bad entry: sizes that differ from W's, μ or c
  /// negative or not finite, a non-finite q or W block.
  void validate() const;
};

/// Projection on the Coulomb cone K_μ = {x : |x_t| ≤ μ x_n} (closed form: the cone, its polar
/// cone mapped to 0, or the nearest point of the cone's surface).
template <int dim>
inline Vec<dim> project_on_coulomb_cone(const Vec<dim>& x, double mu) {
  const double normal = x(0);
  const double tangential = x.template tail<dim - 1>().norm();
  if (tangential <= mu * normal) return x;
  if (mu * tangential <= -normal) return Vec<dim>::Zero();
  const double projected_normal = (normal + mu * tangential) / (1 + mu * mu);
  Vec<dim> p;
  p(0) = projected_normal;
  p.template tail<dim - 1>() = (mu * projected_normal / tangential) * x.template tail<dim - 1>();
  return p;
}

/// The natural map of the De Saxcé complementarity, r − P_K(r − (u + μ|u_t| e_n)): zero iff
/// (r, u) satisfy Signorini–Coulomb (r the impulse measured from the cone's apex, i.e.
/// r + c e_n with cohesion).
template <int dim>
inline Vec<dim> natural_map_residual(const Vec<dim>& r, const Vec<dim>& u, double mu) {
  Vec<dim> x = r - u;
  x(0) -= mu * u.template tail<dim - 1>().norm();
  return r - project_on_coulomb_cone<dim>(x, mu);
}

/// u = W r + q.
template <int dim>
std::vector<Vec<dim>> contact_velocities(const ContactProblem<dim>& problem,
                                         const std::vector<Vec<dim>>& r);

/// The error of r as a solution of the whole problem, whatever solver produced it:
/// ‖(natural_map_residual(r_c + c_c e_n, u_c, μ_c))_c‖₂ / max(‖q‖₂, ‖r + c e_n‖₂, ‖u‖₂),
/// with u = W r + q: the relative error Siconos reports (fc3d_compute_error, fc2d likewise),
/// computed here independently, so that both solvers are judged by one measure. Like
/// Siconos', it adds impulses and velocities as numbers: it depends on the units.
template <int dim>
double natural_map_error(const ContactProblem<dim>& problem, const std::vector<Vec<dim>>& r);

}  // namespace forcechain::dem
