#include "lattice/node_block_matrix.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace forcechain::lattice {

NodeBlockMatrix::NodeBlockMatrix(int dofs_per_node, std::size_t rows, const std::size_t* row_start,
                                 const int* column, const double* value)
    : dofs_per_node_(dofs_per_node), rows_(rows) {
  if (!supports(dofs_per_node))
    throw std::invalid_argument("NodeBlockMatrix: " + std::to_string(dofs_per_node) +
                                " DOFs per node (expected 3 in 2D or 6 in 3D)");
  if (rows % std::size_t(dofs_per_node) != 0)
    throw std::invalid_argument("NodeBlockMatrix: " + std::to_string(rows) +
                                " rows are not whole nodes of " + std::to_string(dofs_per_node) +
                                " DOFs");
  std::size_t ghosts = 0;
  int last_column = -1;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
      if (column[e] < 0)
        throw std::invalid_argument("NodeBlockMatrix: negative column in row " + std::to_string(r));
      if (std::size_t(column[e]) >= rows) ++ghosts;
      last_column = std::max(last_column, column[e]);
    }
  if (dofs_per_node == 3)
    build<3>(row_start, column, value, ghosts);
  else
    build<6>(row_start, column, value, ghosts);
  carry_.assign(rows, 0.0);
  // The lower entries are not stored: each must be its upper mirror (the LEM stiffness is
  // symmetric; Jacobi scaling leaves it so to a few ulps). Checked on one product with a
  // generic x, against the scalar rows: any entry unlike its mirror shows in its row.
  std::vector<double> x(std::size_t(last_column) + 1), y(rows);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = 1.0 + 0.5 * std::sin(0.7 * double(j) + 0.3);
  multiply(x.data(), y.data());
  for (std::size_t r = 0; r < rows; ++r) {
    double expected = 0, scale = 0;
    for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
      expected += value[e] * x[std::size_t(column[e])];
      scale += std::abs(value[e] * x[std::size_t(column[e])]);
    }
    if (std::abs(y[r] - expected) > 1e-12 * scale)
      throw std::invalid_argument("NodeBlockMatrix: not symmetric: row " + std::to_string(r) +
                                  " differs from the mirror of the upper blocks by " +
                                  std::to_string(std::abs(y[r] - expected) / scale) +
                                  " of its size");
  }
}

// The blocks of n × n (n DOFs per node, a compile-time constant: the divisions by n below are
// multiplications, as in the kernels).
template <int n>
void NodeBlockMatrix::build(const std::size_t* row_start, const int* column, const double* value,
                            std::size_t ghosts) {
  const std::size_t rows = rows_, nodes = rows / n;
  // Node a's blocks: its diagonal block first, then the distinct column nodes b > a of its
  // n rows. Counted first, for one allocation (fresh memory is slow on this VM:
  // bench/README.md).
  std::vector<long long> stamp(nodes, -1);  // the node row that last saw block b
  std::vector<std::size_t> slot(nodes, 0);
  auto for_each_upper = [&](auto&& visit) {
    for (std::size_t a = 0; a < nodes; ++a) {
      visit(a, a, -1, 0.0);  // the diagonal block, always
      for (int c = 0; c < n; ++c) {
        const std::size_t r = n * a + c;
        for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
          const std::size_t col = std::size_t(column[e]);
          if (col < rows && col / n >= a) visit(a, col / n, int(n * c + col % n), value[e]);
        }
      }
    }
  };
  std::size_t blocks = 0;
  for_each_upper([&](std::size_t a, std::size_t b, int, double) {
    if (stamp[b] != static_cast<long long>(a)) {
      stamp[b] = static_cast<long long>(a);
      ++blocks;
    }
  });
  std::fill(stamp.begin(), stamp.end(), -1);
  block_start_.assign(nodes + 1, 0);
  block_column_.reserve(blocks);
  block_value_.assign(blocks * n * n, 0.0);
  for_each_upper([&](std::size_t a, std::size_t b, int entry, double v) {
    if (stamp[b] != static_cast<long long>(a)) {
      stamp[b] = static_cast<long long>(a);
      slot[b] = block_column_.size();
      block_column_.push_back(static_cast<int>(b));
    }
    if (entry >= 0) block_value_[n * n * slot[b] + std::size_t(entry)] += v;
    block_start_[a + 1] = block_column_.size();
  });
  if (ghosts > 0) {
    ghost_start_.assign(rows + 1, 0);
    ghost_column_.reserve(ghosts);
    ghost_value_.reserve(ghosts);
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e)
        if (std::size_t(column[e]) >= rows) {
          ghost_column_.push_back(column[e]);
          ghost_value_.push_back(value[e]);
        }
      ghost_start_[r + 1] = ghost_column_.size();
    }
  }
}

double NodeBlockMatrix::ghost_product(std::size_t row, const double* x) const {
  double sum = 0;
  for (std::size_t e = ghost_start_[row]; e < ghost_start_[row + 1]; ++e)
    sum += ghost_value_[e] * x[ghost_column_[e]];
  return sum;
}

// For every node a in order: (A x) on its n rows, then finish(n a, Ax) with Ax those n values.
// Block (a, b > a) adds B x_b to node a's rows and Bᵀ x_a to node b's, which waits in carry_
// until b's turn: every contribution to a row is in when its node is reached, so the Chebyshev
// update can follow at once. carry_ is zero between calls. The loops over n are unrolled, so
// that the node's sums stay in registers; B x_b is summed on its own, then added to the row's
// sum (a shorter chain of dependent additions).
// Inlined into each caller, so that the captures of its `finish` stay in registers (called,
// GCC passes the closure in memory: Chebyshev steps 5-10 % slower on a 3M-row 2D lattice).
template <int n, class Finish>
__attribute__((always_inline)) inline void NodeBlockMatrix::for_each_row_product(
    const double* x, Finish&& finish) const {
  const std::size_t nodes = rows_ / n;
  const bool ghosts = has_ghosts();
  double* __restrict carry = carry_.data();
  const double* __restrict B = block_value_.data();
  const int* __restrict column = block_column_.data();
  for (std::size_t a = 0; a < nodes; ++a) {
    const std::size_t i = n * a;
    double xa[n], y[n];
#pragma GCC unroll 6
    for (int c = 0; c < n; ++c) xa[c] = x[i + c];
    std::size_t k = block_start_[a];
    const std::size_t end = block_start_[a + 1];
    // The diagonal block first.
#pragma GCC unroll 6
    for (int r = 0; r < n; ++r) {
      double sum = carry[i + r];
#pragma GCC unroll 6
      for (int c = 0; c < n; ++c) sum += B[n * r + c] * xa[c];
      y[r] = sum;
    }
#pragma GCC unroll 6
    for (int r = 0; r < n; ++r) carry[i + r] = 0;
    B += n * n;
    for (++k; k < end; ++k, B += n * n) {
      const std::size_t j = n * std::size_t(column[k]);
      double xb[n];
#pragma GCC unroll 6
      for (int c = 0; c < n; ++c) xb[c] = x[j + c];
#pragma GCC unroll 6
      for (int r = 0; r < n; ++r) {
        double sum = B[n * r] * xb[0];
#pragma GCC unroll 6
        for (int c = 1; c < n; ++c) sum += B[n * r + c] * xb[c];
        y[r] += sum;
      }
#pragma GCC unroll 6
      for (int c = 0; c < n; ++c) {
        double sum = B[c] * xa[0];
#pragma GCC unroll 6
        for (int r = 1; r < n; ++r) sum += B[n * r + c] * xa[r];
        carry[j + c] += sum;
      }
    }
    if (ghosts) {
#pragma GCC unroll 6
      for (int r = 0; r < n; ++r) y[r] += ghost_product(i + r, x);
    }
    finish(i, static_cast<const double*>(y));
  }
}

template <int n>
void NodeBlockMatrix::multiply_nodes(const double* x, double* y) const {
  for_each_row_product<n>(x, [y](std::size_t i, const double* ax) {
#pragma GCC unroll 6
    for (int c = 0; c < n; ++c) y[i + c] = ax[c];
  });
}

template <int n>
void NodeBlockMatrix::residual_nodes(const double* x, const double* b, double* r) const {
  for_each_row_product<n>(x, [b, r](std::size_t i, const double* ax) {
#pragma GCC unroll 6
    for (int c = 0; c < n; ++c) r[i + c] = b[i + c] - ax[c];
  });
}

template <int n>
void NodeBlockMatrix::chebyshev_nodes(const double* x, const double* b, const double* d_inv,
                                      double c_r, double c_w, double* w, double* x_next) const {
  if (c_w == 0) {
    for_each_row_product<n>(x, [=](std::size_t i, const double* ax) {
#pragma GCC unroll 6
      for (int c = 0; c < n; ++c) {
        const double wi = c_r * d_inv[i + c] * (b[i + c] - ax[c]);
        w[i + c] = wi;
        x_next[i + c] = x[i + c] + wi;
      }
    });
  } else {
    for_each_row_product<n>(x, [=](std::size_t i, const double* ax) {
#pragma GCC unroll 6
      for (int c = 0; c < n; ++c) {
        const double wi = c_r * d_inv[i + c] * (b[i + c] - ax[c]) + c_w * w[i + c];
        w[i + c] = wi;
        x_next[i + c] = x[i + c] + wi;
      }
    });
  }
}

void NodeBlockMatrix::multiply(const double* x, double* y) const {
  if (dofs_per_node_ == 3)
    multiply_nodes<3>(x, y);
  else
    multiply_nodes<6>(x, y);
}

void NodeBlockMatrix::residual(const double* x, const double* b, double* r) const {
  if (dofs_per_node_ == 3)
    residual_nodes<3>(x, b, r);
  else
    residual_nodes<6>(x, b, r);
}

void NodeBlockMatrix::chebyshev_step(const double* x, const double* b, const double* d_inv,
                                     double c_r, double c_w, double* w, double* x_next) const {
  if (dofs_per_node_ == 3)
    chebyshev_nodes<3>(x, b, d_inv, c_r, c_w, w, x_next);
  else
    chebyshev_nodes<6>(x, b, d_inv, c_r, c_w, w, x_next);
}

std::vector<double> NodeBlockMatrix::diagonal() const {
  const std::size_t n = std::size_t(dofs_per_node_);
  std::vector<double> d(rows_, 0.0);
  for (std::size_t a = 0; a < rows_ / n; ++a)  // the diagonal block leads each node
    for (std::size_t c = 0; c < n; ++c)
      d[n * a + c] = block_value_[n * n * block_start_[a] + n * c + c];
  return d;
}

}  // namespace forcechain::lattice
