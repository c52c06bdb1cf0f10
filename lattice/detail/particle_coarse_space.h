#pragma once
// The rigid-body motions of each particle as an exact coarse space of the LEM solve, for
// deflating CG's preconditioner (lattice/trilinos_solve.cpp). A particle held by one or two thin
// bridges turns or slides at almost no energy; such near-mechanisms are the small eigenvalues
// on which CG stalls, and a multigrid hierarchy whose coarse levels merge particles loses them.
// Here each particle's rigid motions (its nodes' rows of the near-nullspace, orthonormalised)
// span Z, and E = Zᵀ A Z is factored once: Q r = Z E⁻¹ Zᵀ r solves the system exactly on Z.
// Plain C++ (Eigen's sparse Cholesky); one rank.
#include <cstddef>
#include <memory>
#include <vector>

namespace forcechain::lattice {
class NodeBlockMatrix;
}

namespace forcechain::lattice::detail {

class ParticleCoarseSpace {
 public:
  /// `node_region`: the particle of each node (rows / dofs_per_node of them), or −1 for a node
  /// outside every particle (matrix, interface-free pore nodes), which Z leaves at zero.
  /// `modes`: the near-nullspace columns (rows entries each) of the operator's scaling.
  /// The operator: symmetric CSR (row_start has rows + 1 entries). Throws NumericalError if E
  /// is not positive definite.
  ParticleCoarseSpace(int dofs_per_node, const std::vector<int>& node_region,
                      const std::vector<std::vector<double>>& modes, std::size_t rows,
                      const std::size_t* row_start, const int* column, const double* value);
  /// The same from the operator's node blocks (one rank, no ghosts), so that the scalar CSR
  /// matrix can be freed before the coarse space is built: W = A Z is then never held together
  /// with both copies of A. Equal to the CSR form to rounding.
  ParticleCoarseSpace(const std::vector<int>& node_region,
                      const std::vector<std::vector<double>>& modes, const NodeBlockMatrix& A);
  ~ParticleCoarseSpace();
  ParticleCoarseSpace(const ParticleCoarseSpace&) = delete;
  ParticleCoarseSpace& operator=(const ParticleCoarseSpace&) = delete;

  /// The coarse space's dimension (rigid modes kept over all particles) and its particles.
  std::size_t dimension() const { return dimension_; }
  std::size_t regions() const { return regions_; }
  /// y = Z E⁻¹ Zᵀ r (rows entries each; y zero outside the particles).
  void apply(const double* r, double* y) const;
  /// y = Q r and a_y = A y, the latter by W = A Z (stored: a dozen entries a row against
  /// A's eighty in 3D), not by a product with A.
  void project(const double* r, double* y, double* a_y) const;
  /// out −= Q A z, as Z E⁻¹ Wᵀ z.
  void subtract_projected_product(const double* z, double* out) const;

 private:
  struct Factor;
  int modes_ = 0;
  int dofs_per_node_ = 0;
  std::size_t rows_ = 0, regions_ = 0, dimension_ = 0;
  std::vector<int> region_;           // per node
  std::vector<int> first_coarse_;     // per region: its first coarse index
  std::vector<double> z_;             // per row: modes_ coefficients (zero for a dropped mode)
  std::vector<std::size_t> w_start_;  // W = A Z by rows (CSR): rows + 1 entries
  std::vector<int> w_column_;         // coarse index
  std::vector<double> w_value_;
  /// z_, first_coarse_, dimension_ from the modes (each region's, orthonormalised).
  void set_modes(const std::vector<std::vector<double>>& modes);
  /// E = Zᵀ W from W's rows, then its factor (NumericalError if not positive definite).
  void factor_coarse_operator();
  void solve_coarse() const;                                // coarse_ ← E⁻¹ coarse_
  void add_z_times_coarse(double sign, double* out) const;  // out += sign Z coarse_
  std::unique_ptr<Factor> factor_;
  mutable std::vector<double> coarse_;  // scratch: Zᵀ r
};

}  // namespace forcechain::lattice::detail
