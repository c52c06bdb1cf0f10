#pragma once
// Shared geometric value types: fixed-size vectors, rotation vectors and axis-aligned boxes.
#include <Eigen/Core>
#include <array>

namespace forcechain {

template <int dim>
using Vec = Eigen::Matrix<double, dim, 1>;

template <int dim>
using Mat = Eigen::Matrix<double, dim, dim>;

/// Components of a rotation, angular velocity, torque or moment: 1 in 2D (about the
/// out-of-plane z axis), 3 in 3D.
template <int dim>
constexpr int angular_dim = dim == 2 ? 1 : 3;

template <int dim>
using AngularVec = Eigen::Matrix<double, angular_dim<dim>, 1>;

/// Axis-aligned domain [min, max] with optional periodicity per axis.
template <int dim>
struct Box {
  Vec<dim> min = Vec<dim>::Zero();
  Vec<dim> max = Vec<dim>::Ones();
  std::array<bool, dim> periodic{};

  Vec<dim> extent() const { return max - min; }
  /// Area in 2D (per unit thickness), volume in 3D.
  double volume() const { return extent().prod(); }
  bool contains(const Vec<dim>& x, double tolerance = 0) const {
    return ((x.array() >= min.array() - tolerance) && (x.array() <= max.array() + tolerance)).all();
  }
};

/// Volume of a dim-ball: π r² (disk per unit thickness) or 4/3 π r³.
template <int dim>
double ball_volume(double radius);

}  // namespace forcechain
