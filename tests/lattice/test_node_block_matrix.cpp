// The node-block kernels (lattice/node_block_matrix.h) against the scalar CSR product they
// replace, written out here on the same rows, and against the dense matrix of those rows; with
// 3 DOFs per node (2D) and 6 (3D).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "lattice/node_block_matrix.h"

using forcechain::lattice::NodeBlockMatrix;

namespace {

struct Csr {
  std::size_t rows = 0;
  std::vector<std::size_t> row_start{0};
  std::vector<int> column;
  std::vector<double> value;

  std::vector<double> product(const std::vector<double>& x) const {
    std::vector<double> y(rows, 0.0);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e) y[r] += value[e] * x[column[e]];
    return y;
  }

  /// The rows as a dense rows × columns matrix (row-major), duplicate entries summed.
  std::vector<double> dense(std::size_t columns) const {
    std::vector<double> a(rows * columns, 0.0);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t e = row_start[r]; e < row_start[r + 1]; ++e)
        a[r * columns + std::size_t(column[e])] += value[e];
    return a;
  }
};

std::vector<double> dense_product(const std::vector<double>& a, const std::vector<double>& x) {
  const std::size_t columns = x.size(), rows = a.size() / columns;
  std::vector<double> y(rows, 0.0);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) y[r] += a[r * columns + c] * x[c];
  return y;
}

/// A symmetric chain of `nodes` nodes of n DOFs, each coupled to its next two (n × n blocks,
/// random values), some entries missing in pairs (i, j), (j, i), and per row a few ghost
/// columns at rows + g. Columns of a row are shuffled: the kernel must not rely on their order.
Csr chain(std::size_t nodes, std::size_t ghosts, unsigned seed, std::size_t n = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const std::size_t rows = n * nodes;
  std::vector<std::vector<std::pair<int, double>>> row(rows);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = i; j < std::min(rows, n * (i / n + 3)); ++j) {
      if ((i + j) % 7 == 3 && j / n != i / n) continue;  // a hole inside an off-diagonal block
      const double v = i == j ? 10.0 + value(rng) : value(rng);
      row[i].push_back({static_cast<int>(j), v});
      if (j != i) row[j].push_back({static_cast<int>(i), v});
    }
  Csr m;
  m.rows = rows;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t g = 0; g < ghosts; ++g)
      if ((r + g) % 3 == 0)
        row[r].push_back({static_cast<int>(rows + (r + 5 * g) % 17), value(rng)});
    std::shuffle(row[r].begin(), row[r].end(), rng);
    for (const auto& [c, v] : row[r]) {
      m.column.push_back(c);
      m.value.push_back(v);
    }
    m.row_start.push_back(m.column.size());
  }
  return m;
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return worst / scale;
}

// (DOFs per node, ghost columns per row).
class NodeBlockKernels : public ::testing::TestWithParam<std::tuple<int, std::size_t>> {};

TEST_P(NodeBlockKernels, MatchTheScalarProduct) {
  const auto [n, ghosts] = GetParam();
  const Csr m = chain(40, ghosts, 7, std::size_t(n));
  const NodeBlockMatrix K(n, m.rows, m.row_start.data(), m.column.data(), m.value.data());
  EXPECT_EQ(K.dofs_per_node(), n);
  EXPECT_EQ(K.rows(), 40u * std::size_t(n));
  EXPECT_EQ(K.blocks(), 40u + 39u + 38u);  // the diagonal and upper blocks, b − a ≤ 2
  EXPECT_EQ(K.has_ghosts(), ghosts > 0);

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(m.rows + 17), b(m.rows), d_inv(m.rows), w(m.rows);
  for (double& v : x) v = u(rng);
  for (double& v : b) v = u(rng);
  for (double& v : w) v = u(rng);
  for (std::size_t i = 0; i < m.rows; ++i) d_inv[i] = 1.0 / (2.0 + u(rng));
  const std::vector<double> Ax = m.product(x);

  // Each product sums at most 3n + 3 terms of size ≤ 11 against results of size ~10: a few
  // ulps of that, far below 1e-14 (a wrong or missing entry is a difference of order 1e-2).
  std::vector<double> y(m.rows);
  K.multiply(x.data(), y.data());
  EXPECT_LT(max_relative_difference(y, Ax), 1e-14);
  EXPECT_LT(max_relative_difference(y, dense_product(m.dense(x.size()), x)), 1e-14);
  K.multiply(x.data(), y.data());  // again: the scratch row is back to zero
  EXPECT_LT(max_relative_difference(y, Ax), 1e-14);

  std::vector<double> r(m.rows), r_expected(m.rows);
  K.residual(x.data(), b.data(), r.data());
  for (std::size_t i = 0; i < m.rows; ++i) r_expected[i] = b[i] - Ax[i];
  EXPECT_LT(max_relative_difference(r, r_expected), 1e-14);

  // w ← c_r D⁻¹ (b − A x) + c_w w, x_next = x + w; and with c_w = 0, w not read (NaN here).
  for (const double c_w : {0.37, 0.0}) {
    std::vector<double> w_step = w, x_next(m.rows + 17), w_expected(m.rows), x_expected(m.rows);
    if (c_w == 0) std::fill(w_step.begin(), w_step.end(), std::nan(""));
    const double c_r = 0.81;
    K.chebyshev_step(x.data(), b.data(), d_inv.data(), c_r, c_w, w_step.data(), x_next.data());
    for (std::size_t i = 0; i < m.rows; ++i) {
      w_expected[i] = c_r * d_inv[i] * r_expected[i] + c_w * w[i];
      x_expected[i] = x[i] + w_expected[i];
    }
    x_next.resize(m.rows);
    EXPECT_LT(max_relative_difference(w_step, w_expected), 1e-14) << "c_w " << c_w;
    EXPECT_LT(max_relative_difference(x_next, x_expected), 1e-14) << "c_w " << c_w;
  }

  const std::vector<double> d = K.diagonal();
  for (std::size_t i = 0; i < m.rows; ++i) {
    double expected = 0;
    for (std::size_t e = m.row_start[i]; e < m.row_start[i + 1]; ++e)
      if (std::size_t(m.column[e]) == i) expected = m.value[e];
    EXPECT_EQ(d[i], expected) << "row " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(DofsAndGhosts, NodeBlockKernels,
                         ::testing::Combine(::testing::Values(3, 6), ::testing::Values(0u, 3u)));

TEST(NodeBlockMatrix, RejectsANonSymmetricMatrix) {
  for (const int n : {3, 6}) {
    Csr m = chain(5, 0, 3, std::size_t(n));
    for (std::size_t e = m.row_start[7]; e < m.row_start[8]; ++e)
      if (m.column[e] == 1) m.value[e] *= 1.001;  // (7, 1) no longer mirrors (1, 7)
    EXPECT_THROW(NodeBlockMatrix(n, m.rows, m.row_start.data(), m.column.data(), m.value.data()),
                 std::invalid_argument)
        << n << " DOFs per node";
  }
}

TEST(NodeBlockMatrix, RejectsRowsThatAreNotWholeNodes) {
  // 9 rows: whole nodes of 3 DOFs, not of 6; and no kernels for 4 DOFs per node.
  std::vector<std::size_t> row_start{0};
  std::vector<int> column;
  for (int r = 0; r < 9; ++r) {
    column.push_back(r);
    row_start.push_back(column.size());
  }
  const std::vector<double> value(9, 1.0);
  EXPECT_NO_THROW(NodeBlockMatrix(3, 9, row_start.data(), column.data(), value.data()));
  EXPECT_THROW(NodeBlockMatrix(6, 9, row_start.data(), column.data(), value.data()),
               std::invalid_argument);
  EXPECT_THROW(NodeBlockMatrix(3, 4, row_start.data(), column.data(), value.data()),
               std::invalid_argument);
  EXPECT_THROW(NodeBlockMatrix(4, 8, row_start.data(), column.data(), value.data()),
               std::invalid_argument);
}

}  // namespace
