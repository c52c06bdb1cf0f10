#include "lattice/detail/particle_coarse_space.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "lattice/node_block_matrix.h"

namespace forcechain::lattice::detail {

struct ParticleCoarseSpace::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

ParticleCoarseSpace::~ParticleCoarseSpace() = default;

ParticleCoarseSpace::ParticleCoarseSpace(int dofs_per_node, const std::vector<int>& node_region,
                                         const std::vector<std::vector<double>>& modes,
                                         std::size_t rows, const std::size_t* row_start,
                                         const int* column, const double* value)
    : modes_(static_cast<int>(modes.size())),
      dofs_per_node_(dofs_per_node),
      rows_(rows),
      region_(node_region),
      factor_(std::make_unique<Factor>()) {
  set_modes(modes);
  // W = A Z by rows: per row, t_q(R') = Σ_j a_ij z_jq over the row's columns in region R' (the
  // rows' few neighbouring regions keep it to about m flops per nonzero).
  const std::size_t m = std::size_t(modes_);
  std::vector<std::pair<int, std::vector<double>>> sums;
  w_start_.assign(rows + 1, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    sums.clear();
    for (std::size_t e = row_start[row]; e < row_start[row + 1]; ++e) {
      const std::size_t col = std::size_t(column[e]);
      const int rj = region_[col / std::size_t(dofs_per_node)];
      if (rj < 0) continue;
      auto it =
          std::find_if(sums.begin(), sums.end(), [rj](const auto& s) { return s.first == rj; });
      if (it == sums.end()) {
        sums.emplace_back(rj, std::vector<double>(m, 0.0));
        it = sums.end() - 1;
      }
      const double* zj = &z_[col * m];
      for (std::size_t q = 0; q < m; ++q) it->second[q] += value[e] * zj[q];
    }
    // Row `row` of W: the sums over each neighbouring particle's kept modes.
    for (const auto& [rj, t] : sums) {
      const int first = first_coarse_[std::size_t(rj)];
      for (int q = 0; q < first_coarse_[std::size_t(rj) + 1] - first; ++q) {
        w_column_.push_back(first + q);
        w_value_.push_back(t[std::size_t(q)]);
      }
    }
    w_start_[row + 1] = w_column_.size();
  }
  factor_coarse_operator();
}

ParticleCoarseSpace::ParticleCoarseSpace(const std::vector<int>& node_region,
                                         const std::vector<std::vector<double>>& modes,
                                         const NodeBlockMatrix& A)
    : modes_(static_cast<int>(modes.size())),
      dofs_per_node_(A.dofs_per_node()),
      rows_(A.rows()),
      region_(node_region),
      factor_(std::make_unique<Factor>()) {
  if (A.has_ghosts())
    throw std::invalid_argument("ParticleCoarseSpace: node blocks with ghosts (one rank only)");
  set_modes(modes);
  const std::size_t n = std::size_t(dofs_per_node_), m = std::size_t(modes_);
  const std::size_t nodes = rows_ / n;
  // The regions each node's rows of W reach: its own and its block neighbours' (both ways).
  std::vector<std::vector<int>> reach(nodes);
  A.for_each_block([&](std::size_t a, std::size_t b, const double*) {
    if (region_[b] >= 0) reach[a].push_back(region_[b]);
    if (b != a && region_[a] >= 0) reach[b].push_back(region_[a]);
  });
  // W's pattern: each row of node a, the kept modes of its regions in ascending order.
  w_start_.assign(rows_ + 1, 0);
  for (std::size_t a = 0; a < nodes; ++a) {
    auto& r = reach[a];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    std::size_t width = 0;
    for (int region : r)
      width +=
          std::size_t(first_coarse_[std::size_t(region) + 1] - first_coarse_[std::size_t(region)]);
    for (std::size_t c = 0; c < n; ++c) w_start_[a * n + c + 1] = width;
  }
  for (std::size_t row = 0; row < rows_; ++row) w_start_[row + 1] += w_start_[row];
  w_column_.resize(w_start_[rows_]);
  w_value_.assign(w_start_[rows_], 0.0);
  for (std::size_t a = 0; a < nodes; ++a)
    for (std::size_t c = 0; c < n; ++c) {
      std::size_t e = w_start_[a * n + c];
      for (int region : reach[a])
        for (int k = first_coarse_[std::size_t(region)]; k < first_coarse_[std::size_t(region) + 1];
             ++k)
          w_column_[e++] = k;
    }
  // W_row(region of b) += K_ab Z_b, and for b ≠ a W_row'(region of a) += K_abᵀ Z_a.
  // Row `row` of W += Σ_j k_j z_node,j over the kept modes of `region`, k_j = k[j·stride].
  const auto add = [&](std::size_t row, int region, const double* z_node, const double* k,
                       std::size_t stride) {
    const int first = first_coarse_[std::size_t(region)];
    const int kept = first_coarse_[std::size_t(region) + 1] - first;
    std::size_t e = w_start_[row];
    while (w_column_[e] != first) ++e;  // the region's first mode in this row
    for (int q = 0; q < kept; ++q) {
      double sum = 0;
      for (std::size_t j = 0; j < n; ++j) sum += k[j * stride] * z_node[j * m + std::size_t(q)];
      w_value_[e + std::size_t(q)] += sum;
    }
  };
  A.for_each_block([&](std::size_t a, std::size_t b, const double* block) {
    if (region_[b] >= 0)
      for (std::size_t i = 0; i < n; ++i)
        add(a * n + i, region_[b], &z_[b * n * m], block + i * n, 1);
    if (b != a && region_[a] >= 0)
      for (std::size_t j = 0; j < n; ++j) add(b * n + j, region_[a], &z_[a * n * m], block + j, n);
  });
  factor_coarse_operator();
}

void ParticleCoarseSpace::set_modes(const std::vector<std::vector<double>>& modes) {
  const std::size_t rows = rows_;
  const int dofs_per_node = dofs_per_node_;
  if (dofs_per_node <= 0 || rows % std::size_t(dofs_per_node) != 0 ||
      region_.size() != rows / std::size_t(dofs_per_node))
    throw std::invalid_argument("ParticleCoarseSpace: regions do not match the rows");
  for (const auto& mode : modes)
    if (mode.size() != rows) throw std::invalid_argument("ParticleCoarseSpace: a mode's size");
  const int m = modes_;
  for (int r : region_) regions_ = std::max<std::size_t>(regions_, std::size_t(r + 1));

  // Each region's modes orthonormalised on its rows (Z_R V Λ^{-1/2} from the eigenpairs of
  // G = Z_Rᵀ Z_R): rotations about a far centroid are nearly translations on a small particle,
  // and a particle of one or two nodes has fewer independent modes (λ ≤ 1e-10 λ_max dropped).
  std::vector<std::vector<std::size_t>> rows_of(regions_);
  for (std::size_t row = 0; row < rows; ++row) {
    const int r = region_[row / std::size_t(dofs_per_node)];
    if (r >= 0) rows_of[std::size_t(r)].push_back(row);
  }
  z_.assign(rows * std::size_t(m), 0.0);
  first_coarse_.assign(regions_ + 1, 0);
  for (std::size_t r = 0; r < regions_; ++r) {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(m, m);
    for (std::size_t row : rows_of[r])
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b) gram(a, b) += modes[a][row] * modes[b][row];
    int kept = 0;
    if (!rows_of[r].empty()) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
      const Eigen::VectorXd& lambda = eigen.eigenvalues();
      Eigen::MatrixXd transform = Eigen::MatrixXd::Zero(m, m);
      for (int k = m - 1; k >= 0; --k)
        if (lambda[k] > 1e-10 * lambda[m - 1])
          transform.col(kept++) = eigen.eigenvectors().col(k) / std::sqrt(lambda[k]);
      for (std::size_t row : rows_of[r])
        for (int k = 0; k < kept; ++k) {
          double sum = 0;
          for (int a = 0; a < m; ++a) sum += modes[a][row] * transform(a, k);
          z_[row * std::size_t(m) + std::size_t(k)] = sum;
        }
    }
    first_coarse_[r + 1] = first_coarse_[r] + kept;
  }
  dimension_ = std::size_t(first_coarse_[regions_]);
  coarse_.assign(dimension_, 0.0);
}

void ParticleCoarseSpace::factor_coarse_operator() {
  // E = Zᵀ W: each row i of a particle adds z_i ⊗ (its W row) to E's rows of that particle's
  // modes (summed by region pairs, m × m each, before the sparse factorisation).
  const int m = modes_;
  const auto key = [](int a, int b) {
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
  };
  std::vector<int> region_of_coarse(dimension_);
  for (std::size_t r = 0; r < regions_; ++r)
    for (int k = first_coarse_[r]; k < first_coarse_[r + 1]; ++k)
      region_of_coarse[std::size_t(k)] = int(r);
  std::unordered_map<std::uint64_t, std::size_t> block_of;
  std::vector<double> blocks;  // m × m per region pair, row-major
  for (std::size_t row = 0; row < rows_; ++row) {
    const int ri = region_[row / std::size_t(dofs_per_node_)];
    if (ri < 0) continue;
    const double* zi = &z_[row * std::size_t(m)];
    for (std::size_t e = w_start_[row]; e < w_start_[row + 1]; ++e) {
      const int column = w_column_[e];
      const int rj = region_of_coarse[std::size_t(column)];
      auto [it, fresh] = block_of.try_emplace(key(ri, rj), blocks.size());
      if (fresh) blocks.resize(blocks.size() + std::size_t(m * m), 0.0);
      double* block = &blocks[it->second];
      const int q = column - first_coarse_[std::size_t(rj)];
      for (int p = 0; p < m; ++p) block[p * m + q] += zi[p] * w_value_[e];
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(blocks.size());
  for (const auto& [k, offset] : block_of) {
    const int ri = int(k >> 32), rj = int(k & 0xffffffffu);
    const int ni = first_coarse_[std::size_t(ri) + 1] - first_coarse_[std::size_t(ri)];
    const int nj = first_coarse_[std::size_t(rj) + 1] - first_coarse_[std::size_t(rj)];
    for (int p = 0; p < ni; ++p)
      for (int q = 0; q < nj; ++q)
        triplets.emplace_back(first_coarse_[std::size_t(ri)] + p,
                              first_coarse_[std::size_t(rj)] + q,
                              blocks[offset + std::size_t(p * m + q)]);
  }
  const auto n = static_cast<Eigen::Index>(dimension_);
  Eigen::SparseMatrix<double> E(n, n);
  E.setFromTriplets(triplets.begin(), triplets.end());
  factor_->ldlt.compute(E);
  bool positive = factor_->ldlt.info() == Eigen::Success;
  if (positive)
    for (Eigen::Index i = 0; i < factor_->ldlt.vectorD().size(); ++i)
      positive = positive && factor_->ldlt.vectorD()[i] > 0;
  if (!positive)
    throw NumericalError("lem: the particles' coarse space Zᵀ A Z (" + std::to_string(dimension_) +
                         " rigid modes of " + std::to_string(regions_) +
                         " particles) is not positive definite: a particle is free (no support)");
}

void ParticleCoarseSpace::solve_coarse() const {
  Eigen::Map<Eigen::VectorXd> c(coarse_.data(), Eigen::Index(dimension_));
  c = factor_->ldlt.solve(c).eval();
}

void ParticleCoarseSpace::add_z_times_coarse(double sign, double* out) const {
  const std::size_t m = std::size_t(modes_);
  for (std::size_t row = 0; row < rows_; ++row) {
    const int region = region_[row / std::size_t(dofs_per_node_)];
    if (region < 0) continue;
    const std::size_t first = std::size_t(first_coarse_[std::size_t(region)]);
    const std::size_t kept = std::size_t(first_coarse_[std::size_t(region) + 1]) - first;
    double sum = 0;
    for (std::size_t k = 0; k < kept; ++k) sum += z_[row * m + k] * coarse_[first + k];
    out[row] += sign * sum;
  }
}

void ParticleCoarseSpace::apply(const double* r, double* y) const {
  const std::size_t m = std::size_t(modes_);
  std::fill(coarse_.begin(), coarse_.end(), 0.0);
  for (std::size_t row = 0; row < rows_; ++row) {
    const int region = region_[row / std::size_t(dofs_per_node_)];
    if (region < 0) continue;
    const std::size_t first = std::size_t(first_coarse_[std::size_t(region)]);
    const std::size_t kept = std::size_t(first_coarse_[std::size_t(region) + 1]) - first;
    for (std::size_t k = 0; k < kept; ++k) coarse_[first + k] += z_[row * m + k] * r[row];
  }
  solve_coarse();
  std::fill(y, y + rows_, 0.0);
  add_z_times_coarse(1.0, y);
}

void ParticleCoarseSpace::project(const double* r, double* y, double* a_y) const {
  apply(r, y);
  for (std::size_t row = 0; row < rows_; ++row) {
    double sum = 0;
    for (std::size_t e = w_start_[row]; e < w_start_[row + 1]; ++e)
      sum += w_value_[e] * coarse_[std::size_t(w_column_[e])];
    a_y[row] = sum;
  }
}

void ParticleCoarseSpace::subtract_projected_product(const double* z, double* out) const {
  std::fill(coarse_.begin(), coarse_.end(), 0.0);
  for (std::size_t row = 0; row < rows_; ++row)
    for (std::size_t e = w_start_[row]; e < w_start_[row + 1]; ++e)
      coarse_[std::size_t(w_column_[e])] += w_value_[e] * z[row];
  solve_coarse();
  add_z_times_coarse(-1.0, out);
}

}  // namespace forcechain::lattice::detail
