#pragma once
// The fine-level LEM stiffness stored by node blocks, for the kernels that dominate the solve:
// the matrix-vector product of CG and the Chebyshev sweeps of the finest multigrid level.
// Plain C++ (no Trilinos): lattice/fine_level.cpp wraps it as Tpetra operators.
#include <cstddef>
#include <vector>

namespace forcechain::lattice {

/// A symmetric sparse matrix whose rows come in nodes of dofs_per_node DOFs, node-major
/// (DOF n·a + c for n DOFs per node): 3 in 2D (u_x, u_y, θ), 6 in 3D (u_x, u_y, u_z, θ_x, θ_y,
/// θ_z). Two coupled nodes are one dense n × n block under one column index, and only the
/// diagonal and upper blocks are stored: in 2D a coupling costs 76 bytes where Tpetra's scalar
/// CSR takes 216 (both triangles, an index per value), in 3D 292 against 864. The solve's
/// products are bound by memory traffic (bench/README.md, "LEM size series").
///
/// Built from the local CSR rows of one rank: rows 0…rows−1 are owned; a column below `rows`
/// is an owned DOF, one at or above it a ghost (another rank's DOF, in the order of the
/// caller's column vector), kept as a scalar entry of its row. Every x passed in has
/// rows + ghosts entries (owned first); every y, b, w has `rows`. The products share a scratch
/// row (the transposed contributions in flight): one product at a time per matrix.
class NodeBlockMatrix {
 public:
  /// The DOFs per node the kernels are compiled for: 3 (2D) and 6 (3D).
  static bool supports(int dofs_per_node) { return dofs_per_node == 3 || dofs_per_node == 6; }

  /// `row_start` has rows + 1 entries; columns within a row may come in any order. Throws
  /// std::invalid_argument if dofs_per_node is not supported, if `rows` is not a multiple of it
  /// or if the owned part is not symmetric (to 1e-12 relative to the larger of an entry and its
  /// mirror).
  NodeBlockMatrix(int dofs_per_node, std::size_t rows, const std::size_t* row_start,
                  const int* column, const double* value);

  int dofs_per_node() const { return dofs_per_node_; }
  std::size_t rows() const { return rows_; }
  std::size_t blocks() const { return block_column_.size(); }
  bool has_ghosts() const { return !ghost_column_.empty(); }

  /// y = A x.
  void multiply(const double* x, double* y) const;
  /// r = b − A x.
  void residual(const double* x, const double* b, double* r) const;
  /// One step of the Chebyshev smoother (Ifpack2's recurrence), fused in one pass:
  /// w ← c_r D⁻¹ (b − A x) + c_w w and x_next = x + w. With c_w = 0, w is not read (it may
  /// hold anything). x and x_next must not alias (neighbours still read x).
  void chebyshev_step(const double* x, const double* b, const double* d_inv, double c_r, double c_w,
                      double* w, double* x_next) const;

  /// The diagonal of A (rows entries): for D⁻¹ of the smoother.
  std::vector<double> diagonal() const;

  /// Calls f(a, b, block) for every stored block: node a's diagonal block (b = a) and each
  /// coupling to a node b > a, `block` its dofs_per_node² values, row-major (rows of node a,
  /// columns of node b; the block (b, a) is its transpose). Owned nodes only: the ghost
  /// columns are not blocks.
  template <class F>
  void for_each_block(F&& f) const {
    const std::size_t n2 = std::size_t(dofs_per_node_) * std::size_t(dofs_per_node_);
    const std::size_t nodes = block_start_.empty() ? 0 : block_start_.size() - 1;
    for (std::size_t a = 0; a < nodes; ++a)
      for (std::size_t k = block_start_[a]; k < block_start_[a + 1]; ++k)
        f(a, std::size_t(block_column_[k]), &block_value_[k * n2]);
  }

 private:
  template <int n>
  void build(const std::size_t* row_start, const int* column, const double* value,
             std::size_t ghosts);
  // The kernels for n = dofs_per_node_ DOFs per node, a compile-time constant (the loops over
  // a node's DOFs unrolled, its sums in registers); the public functions pick one.
  template <int n, class Finish>
  void for_each_row_product(const double* x, Finish&& finish) const;
  template <int n>
  void multiply_nodes(const double* x, double* y) const;
  template <int n>
  void residual_nodes(const double* x, const double* b, double* r) const;
  template <int n>
  void chebyshev_nodes(const double* x, const double* b, const double* d_inv, double c_r,
                       double c_w, double* w, double* x_next) const;
  double ghost_product(std::size_t row, const double* x) const;

  int dofs_per_node_ = 0;
  std::size_t rows_ = 0;
  std::vector<std::size_t> block_start_;  // per node, into block_column_: diagonal, then b > a
  std::vector<int> block_column_;         // the column node of each block
  std::vector<double> block_value_;       // n² per block, row-major
  std::vector<std::size_t> ghost_start_;  // per row, into ghost_column_ (empty: no ghosts)
  std::vector<int> ghost_column_;
  std::vector<double> ghost_value_;
  mutable std::vector<double> carry_;  // Bᵀ x_a for the nodes b > a not yet reached; zero between
};

}  // namespace forcechain::lattice
