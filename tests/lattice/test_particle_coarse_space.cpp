// The particles' coarse space Q = Z E⁻¹ Zᵀ, E = Zᵀ A Z (lattice/detail/particle_coarse_space.h):
// an A-orthogonal projection onto the span of each particle's modes. Checked on a random
// symmetric positive definite matrix of 6-DOF nodes against the identities that define it:
// Q A z = z for every z in the span (each particle's own mode columns), and Q A Q = Q.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "lattice/detail/particle_coarse_space.h"
#include "lattice/node_block_matrix.h"

namespace {

using forcechain::lattice::detail::ParticleCoarseSpace;

struct Csr {
  std::vector<std::size_t> row_start;
  std::vector<int> column;
  std::vector<double> value;
};

Csr to_csr(const Eigen::MatrixXd& A) {
  Csr c;
  c.row_start.push_back(0);
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = 0; j < A.cols(); ++j)
      if (A(i, j) != 0) {
        c.column.push_back(j);
        c.value.push_back(A(i, j));
      }
    c.row_start.push_back(c.column.size());
  }
  return c;
}

class ParticleCoarseSpaceTest : public ::testing::Test {
 protected:
  static constexpr int dofs = 6;
  // 9 nodes: particle 0 on three nodes, particle 1 on one (a full-rank 6 × 6 block), no
  // particle on the rest.
  std::vector<int> region{0, 0, -1, 0, 1, -1, -1, -1, -1};
  int rows = dofs * 9;
  Eigen::MatrixXd A;
  std::vector<std::vector<double>> mode_columns;
  std::vector<const double*> modes;  // the columns' data, as the solver passes them

  void SetUp() override {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::MatrixXd B(rows, rows);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < rows; ++j) B(i, j) = u(random);
    A = B * B.transpose() + rows * Eigen::MatrixXd::Identity(rows, rows);
    for (int i = 0; i < rows; ++i)  // sparse between nodes 0 and 8, as a lattice would be
      for (int j = 0; j < rows; ++j)
        if (std::abs(i / dofs - j / dofs) > 4) A(i, j) = 0;
    A += 2 * rows * Eigen::MatrixXd::Identity(rows, rows);  // still positive definite
    mode_columns.assign(dofs, std::vector<double>(std::size_t(rows)));
    for (auto& m : mode_columns)
      for (auto& v : m) v = u(random);
    for (const auto& m : mode_columns) modes.push_back(m.data());
  }
  Eigen::VectorXd random_vector(std::mt19937& random) const {
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd v(rows);
    for (int i = 0; i < rows; ++i) v[i] = u(random);
    return v;
  }
  Eigen::VectorXd q(const ParticleCoarseSpace& space, const Eigen::VectorXd& r) const {
    Eigen::VectorXd y(rows);
    space.apply(r.data(), y.data());
    return y;
  }
};

TEST_F(ParticleCoarseSpaceTest, IsExactOnEachParticlesModesAndAProjection) {
  const Csr c = to_csr(A);
  const std::vector<int>& regions = region;
  const ParticleCoarseSpace space(dofs, regions, modes, std::size_t(rows), c.row_start.data(),
                                  c.column.data(), c.value.data());
  EXPECT_EQ(space.dimension(), 12u);  // six modes on each of the two particles with nodes
  // Q A z = z for z a mode column restricted to one particle (zero elsewhere): to round-off of
  // the 12 × 12 solve (condition of A ~ 10, of the orthonormalised modes ~ 1).
  for (int particle = 0; particle < 2; ++particle)
    for (int k = 0; k < dofs; ++k) {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(rows);
      for (int i = 0; i < rows; ++i)
        if (regions[std::size_t(i / dofs)] == particle)
          z[i] = mode_columns[std::size_t(k)][std::size_t(i)];
      const Eigen::VectorXd back = q(space, A * z);
      EXPECT_LT((back - z).norm(), 1e-10 * z.norm()) << "particle " << particle << " mode " << k;
    }
  // Q A Q r = Q r, and Q r vanishes off the particles.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd r(rows);
  for (int i = 0; i < rows; ++i) r[i] = u(random);
  const Eigen::VectorXd y = q(space, r);
  EXPECT_LT((q(space, A * y) - y).norm(), 1e-10 * y.norm());
  for (int i = 0; i < rows; ++i)
    if (regions[std::size_t(i / dofs)] < 0) EXPECT_EQ(y[i], 0.0);
  EXPECT_GT(y.norm(), 0.0);
}

TEST_F(ParticleCoarseSpaceTest, DropsTheModesOfAParticleWithoutNodes) {
  const Csr c = to_csr(A);
  const std::vector<int> regions{0, 0, 4, 0, 1, 2, -1, -1, -1};  // particle 3 on no node
  const ParticleCoarseSpace space(dofs, regions, modes, std::size_t(rows), c.row_start.data(),
                                  c.column.data(), c.value.data());
  EXPECT_EQ(space.regions(), 5u);
  EXPECT_EQ(space.dimension(), 4u * 6u);
}

TEST_F(ParticleCoarseSpaceTest, ProductsThroughAZAreThoseOfA) {
  // project gives A y through W = A Z, subtract_projected_product Q A z through Wᵀ: both
  // against the dense products, to round-off.
  const Csr c = to_csr(A);
  const ParticleCoarseSpace space(dofs, region, modes, std::size_t(rows), c.row_start.data(),
                                  c.column.data(), c.value.data());
  std::mt19937 random(5);
  const Eigen::VectorXd r = random_vector(random), z = random_vector(random);
  Eigen::VectorXd y(rows), a_y(rows);
  space.project(r.data(), y.data(), a_y.data());
  EXPECT_LT((y - q(space, r)).norm(), 1e-14 * y.norm());
  EXPECT_LT((a_y - A * y).norm(), 1e-12 * a_y.norm());
  Eigen::VectorXd out = r;
  space.subtract_projected_product(z.data(), out.data());
  const Eigen::VectorXd expected = r - q(space, A * z);
  EXPECT_LT((out - expected).norm(), 1e-12 * expected.norm());
}

TEST_F(ParticleCoarseSpaceTest, FromNodeBlocksEqualsFromTheScalarRows) {
  // The solve builds the space from the node blocks once the scalar matrix is freed: the same
  // Q, A y and Q A z as from the CSR rows, to round-off (sums in another order).
  const Csr c = to_csr(A);
  const ParticleCoarseSpace rows_space(dofs, region, modes, std::size_t(rows), c.row_start.data(),
                                       c.column.data(), c.value.data());
  const forcechain::lattice::NodeBlockMatrix blocks(dofs, std::size_t(rows), c.row_start.data(),
                                                    c.column.data(), c.value.data());
  const ParticleCoarseSpace blocks_space(region, modes, blocks);
  ASSERT_EQ(blocks_space.dimension(), rows_space.dimension());
  std::mt19937 random(3);
  const Eigen::VectorXd r = random_vector(random), z = random_vector(random);
  Eigen::VectorXd y1(rows), a1(rows), y2(rows), a2(rows);
  rows_space.project(r.data(), y1.data(), a1.data());
  blocks_space.project(r.data(), y2.data(), a2.data());
  EXPECT_LT((y2 - y1).norm(), 1e-12 * y1.norm());
  EXPECT_LT((a2 - a1).norm(), 1e-12 * a1.norm());
  Eigen::VectorXd out1 = r, out2 = r;
  rows_space.subtract_projected_product(z.data(), out1.data());
  blocks_space.subtract_projected_product(z.data(), out2.data());
  EXPECT_LT((out2 - out1).norm(), 1e-12 * out1.norm());
}

}  // namespace
