#include "lattice/node_block_matrix.h"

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
  // A node row's blocks: the distinct column nodes of its three rows, in order of first
  // appearance (ascending columns give ascending blocks).
  std::vector<long long> stamp(nodes, -1);
  std::vector<std::size_t> slot(nodes, 0);
  block_start_.assign(nodes + 1, 0);
  std::size_t ghosts = 0;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e)
      if (column[e] < 0 || std::size_t(column[e]) >= rows) ++ghosts;
  if (ghosts > 0) {
    ghost_start_.assign(rows + 1, 0);
    ghost_column_.reserve(ghosts);
    ghost_value_.reserve(ghosts);
  }
  // Count the blocks first: one allocation of the values (design.md pitfalls: fresh memory).
  std::size_t blocks = 0;
  for (std::size_t a = 0; a < nodes; ++a)
    for (std::size_t r = kBlock * a; r < kBlock * (a + 1); ++r)
      for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
        const std::size_t col = std::size_t(column[e]);
        if (column[e] < 0 || col >= rows) continue;
        if (stamp[col / kBlock] != static_cast<long long>(a)) {
          stamp[col / kBlock] = static_cast<long long>(a);
          ++blocks;
        }
      }
  std::fill(stamp.begin(), stamp.end(), -1);
  block_column_.reserve(blocks);
  block_value_.assign(blocks * kBlock * kBlock, 0.0);
  for (std::size_t a = 0; a < nodes; ++a) {
    for (int c = 0; c < kBlock; ++c) {
      const std::size_t r = kBlock * a + c;
      for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) {
        if (column[e] < 0)
          throw std::invalid_argument("NodeBlockMatrix: negative column in row " +
                                      std::to_string(r));
        const std::size_t col = std::size_t(column[e]);
        if (col >= rows) {
          ghost_column_.push_back(column[e]);
          ghost_value_.push_back(value[e]);
          continue;
        }
        const std::size_t b = col / kBlock;
        if (stamp[b] != static_cast<long long>(a)) {
          stamp[b] = static_cast<long long>(a);
          slot[b] = block_column_.size();
          block_column_.push_back(static_cast<int>(b));
        }
        block_value_[kBlock * kBlock * slot[b] + kBlock * c + col % kBlock] += value[e];
      }
      if (ghosts > 0) ghost_start_[r + 1] = ghost_column_.size();
    }
    block_start_[a + 1] = block_column_.size();
  }
}

double NodeBlockMatrix::ghost_product(std::size_t row, const double* x) const {
  double sum = 0;
  for (std::size_t e = ghost_start_[row]; e < ghost_start_[row + 1]; ++e)
    sum += ghost_value_[e] * x[ghost_column_[e]];
  return sum;
}

// For every node a: (A x) on its three rows, then finish(a, Ax0, Ax1, Ax2). Each block's
// product is summed on its own before it joins the row's sum: one dependent addition per
// block and row instead of three (the loop was bound by that latency chain).
template <class Finish>
void NodeBlockMatrix::for_each_row_product(const double* x, Finish&& finish) const {
  const std::size_t nodes = rows_ / kBlock;
  const bool ghosts = has_ghosts();
  for (std::size_t a = 0; a < nodes; ++a) {
    double y0 = 0, y1 = 0, y2 = 0;
    const double* B = block_value_.data() + kBlock * kBlock * block_start_[a];
    for (std::size_t k = block_start_[a]; k < block_start_[a + 1]; ++k, B += 9) {
      const double* xb = x + kBlock * std::size_t(block_column_[k]);
      const double x0 = xb[0], x1 = xb[1], x2 = xb[2];
      y0 += B[0] * x0 + B[1] * x1 + B[2] * x2;
      y1 += B[3] * x0 + B[4] * x1 + B[5] * x2;
      y2 += B[6] * x0 + B[7] * x1 + B[8] * x2;
    }
    if (ghosts) {
      // (No address taken of y0-y2: that would keep them out of registers in the loop above.)
      const std::size_t r = kBlock * a;
      y0 += ghost_product(r, x);
      y1 += ghost_product(r + 1, x);
      y2 += ghost_product(r + 2, x);
    }
    finish(kBlock * a, y0, y1, y2);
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
  const std::size_t nodes = rows_ / kBlock;
  for (std::size_t a = 0; a < nodes; ++a)
    for (std::size_t k = block_start_[a]; k < block_start_[a + 1]; ++k)
      if (std::size_t(block_column_[k]) == a)
        for (int c = 0; c < kBlock; ++c)
          d[kBlock * a + c] = block_value_[kBlock * kBlock * k + kBlock * c + c];
  return d;
}

}  // namespace forcechain::lattice
