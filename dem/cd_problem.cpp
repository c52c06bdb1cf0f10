#include "dem/cd_problem.h"

#include <algorithm>
#include <cfloat>
#include <string>

#include "core/errors.h"

namespace forcechain::dem {

namespace {

template <int dim>
bool finite(const Mat<dim>& block) {
  return block.allFinite();
}

}  // namespace

template <int dim>
DelassusMatrix<dim>::DelassusMatrix(std::vector<Block> diagonal, std::vector<std::size_t> row_start,
                                    std::vector<int> column, std::vector<Block> block)
    : diagonal_(std::move(diagonal)),
      row_start_(std::move(row_start)),
      column_(std::move(column)),
      block_(std::move(block)) {
  const std::size_t n = diagonal_.size();
  require_input(row_start_.size() == n + 1 && row_start_.front() == 0 &&
                    row_start_.back() == block_.size() && column_.size() == block_.size(),
                "Delassus matrix: " + std::to_string(n) + " block rows need " +
                    std::to_string(n + 1) + " row starts from 0 to the block count " +
                    std::to_string(block_.size()) + " (found " + std::to_string(row_start_.size()) +
                    " row starts, " + std::to_string(column_.size()) + " columns)");
  for (std::size_t c = 0; c < n; ++c) {
    require_input(row_start_[c] <= row_start_[c + 1],
                  "Delassus matrix: row starts decrease at block row " + std::to_string(c));
    for (std::size_t k = row_start_[c]; k < row_start_[c + 1]; ++k) {
      const int j = column_[k];
      const bool increasing = k == row_start_[c] || column_[k - 1] < j;
      require_input(
          j >= 0 && static_cast<std::size_t>(j) < n && j != static_cast<int>(c) && increasing,
          "Delassus matrix: block row " + std::to_string(c) + " has column " + std::to_string(j) +
              "; expected increasing columns in [0, " + std::to_string(n) + ") other than the row");
    }
  }
}

template <int dim>
DelassusMatrix<dim> DelassusMatrix<dim>::from_dense(const Eigen::MatrixXd& dense, double drop) {
  require_input(dense.rows() == dense.cols() && dense.rows() % dim == 0,
                "Delassus matrix: a dense matrix of " + std::to_string(dense.rows()) + " x " +
                    std::to_string(dense.cols()) + " is not square in blocks of " +
                    std::to_string(dim));
  const int n = static_cast<int>(dense.rows() / dim);
  std::vector<Block> diagonal(n);
  std::vector<std::size_t> row_start{0};
  std::vector<int> column;
  std::vector<Block> block;
  for (int c = 0; c < n; ++c) {
    diagonal[c] = dense.block<dim, dim>(dim * c, dim * c);
    for (int k = 0; k < n; ++k) {
      if (k == c) continue;
      const Block b = dense.block<dim, dim>(dim * c, dim * k);
      if (b.cwiseAbs().maxCoeff() > drop) {
        column.push_back(k);
        block.push_back(b);
      }
    }
    row_start.push_back(block.size());
  }
  return DelassusMatrix(std::move(diagonal), std::move(row_start), std::move(column),
                        std::move(block));
}

template <int dim>
void DelassusMatrix<dim>::multiply_add(const std::vector<Vec<dim>>& r,
                                       std::vector<Vec<dim>>& u) const {
  for (int c = 0; c < contacts(); ++c) u[c] += diagonal_[c] * r[c] + off_diagonal_product(c, r);
}

template <int dim>
void ContactProblem<dim>::validate() const {
  const std::size_t n = contacts();
  require_input(free_velocity.size() == n && friction.size() == n &&
                    (cohesion.empty() || cohesion.size() == n),
                "contact problem: W has " + std::to_string(n) + " contacts but q has " +
                    std::to_string(free_velocity.size()) + ", mu " +
                    std::to_string(friction.size()) + " and the cohesion " +
                    std::to_string(cohesion.size()) + " (expected " + std::to_string(n) +
                    "; the cohesion may be empty)");
  for (std::size_t c = 0; c < n; ++c) {
    require_input(std::isfinite(friction[c]) && friction[c] >= 0,
                  "contact problem: friction coefficient of contact " + std::to_string(c) + " = " +
                      figure(friction[c]) + "; expected a finite mu >= 0");
    require_input(cohesion.empty() || (std::isfinite(cohesion[c]) && cohesion[c] >= 0),
                  "contact problem: cohesion of contact " + std::to_string(c) + " = " +
                      (cohesion.empty() ? std::string() : figure(cohesion[c])) +
                      "; expected a finite c >= 0");
    require_input(free_velocity[c].allFinite(), "contact problem: free velocity of contact " +
                                                    std::to_string(c) + " is not finite");
    require_input(
        finite<dim>(delassus.diagonal(c)),
        "contact problem: diagonal block of W at contact " + std::to_string(c) + " is not finite");
  }
  for (std::size_t k = 0; k < delassus.off_diagonal_blocks(); ++k)
    require_input(finite<dim>(delassus.block(k)),
                  "contact problem: an off-diagonal block of W (column " +
                      std::to_string(delassus.column(k)) + ") is not finite");
}

template <int dim>
std::vector<Vec<dim>> contact_velocities(const ContactProblem<dim>& problem,
                                         const std::vector<Vec<dim>>& r) {
  std::vector<Vec<dim>> u = problem.free_velocity;
  problem.delassus.multiply_add(r, u);
  return u;
}

template <int dim>
double natural_map_error(const ContactProblem<dim>& problem, const std::vector<Vec<dim>>& r) {
  const std::vector<Vec<dim>> u = contact_velocities(problem, r);
  double residual = 0, norm_q = 0, norm_r = 0, norm_u = 0;
  for (int c = 0; c < problem.contacts(); ++c) {
    Vec<dim> shifted = r[c];
    shifted(0) += problem.cohesion_of(c);
    residual += natural_map_residual<dim>(shifted, u[c], problem.friction[c]).squaredNorm();
    norm_q += problem.free_velocity[c].squaredNorm();
    norm_r += shifted.squaredNorm();
    norm_u += u[c].squaredNorm();
  }
  const double scale = std::sqrt(std::max({norm_q, norm_r, norm_u}));
  // As Siconos: an absolute error when every norm is below round-off.
  return scale > DBL_EPSILON ? std::sqrt(residual) / scale : std::sqrt(residual);
}

template class DelassusMatrix<2>;
template class DelassusMatrix<3>;
template struct ContactProblem<2>;
template struct ContactProblem<3>;
template std::vector<Vec<2>> contact_velocities(const ContactProblem<2>&,
                                                const std::vector<Vec<2>>&);
template std::vector<Vec<3>> contact_velocities(const ContactProblem<3>&,
                                                const std::vector<Vec<3>>&);
template double natural_map_error(const ContactProblem<2>&, const std::vector<Vec<2>>&);
template double natural_map_error(const ContactProblem<3>&, const std::vector<Vec<3>>&);

}  // namespace forcechain::dem
