#include "lattice/node_block_matrix.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace forcechain::lattice {

NodeBlockMatrix::NodeBlockMatrix(std::size_t rows, const std::size_t* row_start, const int* column,
                                 const double* value)
    : rows_(rows) {
  if (rows % kBlock != 0)
    throw std::invalid_argument("NodeBlockMatrix: " + std::to_string(rows) +
                                " rows are not whole nodes of 3 DOFs");
  const std::size_t nodes = rows / kBlock;
  std::size_t ghosts = 0;
  int last_column = -1;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
      if (column[e] < 0)
        throw std::invalid_argument("NodeBlockMatrix: negative column in row " + std::to_string(r));
      if (std::size_t(column[e]) >= rows) ++ghosts;
      last_column = std::max(last_column, column[e]);
    }
  // Node a's blocks: its diagonal block first, then the distinct column nodes b > a of its
  // three rows. Counted first, for one allocation (fresh memory is slow on this VM:
  // bench/README.md).
  std::vector<long long> stamp(nodes, -1);  // the node row that last saw block b
  std::vector<std::size_t> slot(nodes, 0);
  auto for_each_upper = [&](auto&& visit) {
    for (std::size_t a = 0; a < nodes; ++a) {
      visit(a, a, -1, 0.0);  // the diagonal block, always
      for (int c = 0; c < kBlock; ++c) {
        const std::size_t r = kBlock * a + c;
        for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
          const std::size_t col = std::size_t(column[e]);
          if (col < rows && col / kBlock >= a)
            visit(a, col / kBlock, int(kBlock * c + col % kBlock), value[e]);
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
  block_value_.assign(blocks * kBlock * kBlock, 0.0);
  for_each_upper([&](std::size_t a, std::size_t b, int entry, double v) {
    if (stamp[b] != static_cast<long long>(a)) {
      stamp[b] = static_cast<long long>(a);
      slot[b] = block_column_.size();
      block_column_.push_back(static_cast<int>(b));
    }
    if (entry >= 0) block_value_[kBlock * kBlock * slot[b] + std::size_t(entry)] += v;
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

double NodeBlockMatrix::ghost_product(std::size_t row, const double* x) const {
  double sum = 0;
  for (std::size_t e = ghost_start_[row]; e < ghost_start_[row + 1]; ++e)
    sum += ghost_value_[e] * x[ghost_column_[e]];
  return sum;
}

// For every node a in order: (A x) on its three rows, then finish(3a, Ax0, Ax1, Ax2). Block
// (a, b > a) adds B x_b to node a's rows and Bᵀ x_a to node b's, which waits in carry_ until
// b's turn: every contribution to a row is in when its node is reached, so the Chebyshev
// update can follow at once. carry_ is zero between calls.
template <class Finish>
void NodeBlockMatrix::for_each_row_product(const double* x, Finish&& finish) const {
  const std::size_t nodes = rows_ / kBlock;
  const bool ghosts = has_ghosts();
  double* __restrict carry = carry_.data();
  const double* __restrict B = block_value_.data();
  const int* __restrict column = block_column_.data();
  for (std::size_t a = 0; a < nodes; ++a) {
    const std::size_t i = kBlock * a;
    const double xa0 = x[i], xa1 = x[i + 1], xa2 = x[i + 2];
    std::size_t k = block_start_[a];
    const std::size_t end = block_start_[a + 1];
    // The diagonal block first.
    double y0 = carry[i] + B[0] * xa0 + B[1] * xa1 + B[2] * xa2;
    double y1 = carry[i + 1] + B[3] * xa0 + B[4] * xa1 + B[5] * xa2;
    double y2 = carry[i + 2] + B[6] * xa0 + B[7] * xa1 + B[8] * xa2;
    carry[i] = carry[i + 1] = carry[i + 2] = 0;
    B += 9;
    for (++k; k < end; ++k, B += 9) {
      const std::size_t j = kBlock * std::size_t(column[k]);
      const double x0 = x[j], x1 = x[j + 1], x2 = x[j + 2];
      y0 += B[0] * x0 + B[1] * x1 + B[2] * x2;
      y1 += B[3] * x0 + B[4] * x1 + B[5] * x2;
      y2 += B[6] * x0 + B[7] * x1 + B[8] * x2;
      carry[j] += B[0] * xa0 + B[3] * xa1 + B[6] * xa2;
      carry[j + 1] += B[1] * xa0 + B[4] * xa1 + B[7] * xa2;
      carry[j + 2] += B[2] * xa0 + B[5] * xa1 + B[8] * xa2;
    }
    if (ghosts) {
      // (No address taken of y0-y2: that would keep them out of registers in the loop above.)
      y0 += ghost_product(i, x);
      y1 += ghost_product(i + 1, x);
      y2 += ghost_product(i + 2, x);
    }
    finish(i, y0, y1, y2);
  }
}

void NodeBlockMatrix::multiply(const double* x, double* y) const {
  for_each_row_product(x, [y](std::size_t r, double y0, double y1, double y2) {
    y[r] = y0;
    y[r + 1] = y1;
    y[r + 2] = y2;
  });
}

void NodeBlockMatrix::residual(const double* x, const double* b, double* r) const {
  for_each_row_product(x, [b, r](std::size_t i, double y0, double y1, double y2) {
    r[i] = b[i] - y0;
    r[i + 1] = b[i + 1] - y1;
    r[i + 2] = b[i + 2] - y2;
  });
}

void NodeBlockMatrix::chebyshev_step(const double* x, const double* b, const double* d_inv,
                                     double c_r, double c_w, double* w, double* x_next) const {
  if (c_w == 0) {
    for_each_row_product(x, [=](std::size_t i, double y0, double y1, double y2) {
      const double ax[3] = {y0, y1, y2};
      for (int c = 0; c < kBlock; ++c) {
        const double wi = c_r * d_inv[i + c] * (b[i + c] - ax[c]);
        w[i + c] = wi;
        x_next[i + c] = x[i + c] + wi;
      }
    });
  } else {
    for_each_row_product(x, [=](std::size_t i, double y0, double y1, double y2) {
      const double ax[3] = {y0, y1, y2};
      for (int c = 0; c < kBlock; ++c) {
        const double wi = c_r * d_inv[i + c] * (b[i + c] - ax[c]) + c_w * w[i + c];
        w[i + c] = wi;
        x_next[i + c] = x[i + c] + wi;
      }
    });
  }
}

std::vector<double> NodeBlockMatrix::diagonal() const {
  std::vector<double> d(rows_, 0.0);
  for (std::size_t a = 0; a < rows_ / kBlock; ++a)  // the diagonal block leads each node
    for (int c = 0; c < kBlock; ++c)
      d[kBlock * a + c] = block_value_[kBlock * kBlock * block_start_[a] + kBlock * c + c];
  return d;
}

}  // namespace forcechain::lattice
