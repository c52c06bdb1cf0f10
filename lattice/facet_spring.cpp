#include "lattice/facet_spring.h"

#include <stdexcept>

namespace forcechain::lattice {

template <int dim>
BondMatrix<dim> facet_spring_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                       const FacetSpring<dim>& facet) {
  if constexpr (dim != 2) {
    throw std::logic_error("facet_spring_stiffness: the 3D facet spring is not yet implemented");
  } else {
    const Vec<2> d = b - a;
    const double L = d.norm();
    if (!(L > 0)) throw std::invalid_argument("facet_spring_stiffness: zero-length bond");
    const Vec<2> n = d / L, s(-n.y(), n.x());
    const double ell = facet.facet_length, t = facet.thickness, E = facet.youngs_modulus;
    const double kn = E * ell * t / L;
    const Eigen::Vector3d D(kn, facet.shear_ratio * kn, E * (t * ell * ell * ell / 12) / L);

    // Motion of node x's rigid body at c: u + θ ẑ×(c − x), ẑ×r = (−r_y, r_x).
    auto arm = [&](const Vec<2>& x) {
      const Vec<2> r = facet.facet_center - x;
      return Vec<2>(-r.y(), r.x());
    };
    const Vec<2> arm_a = arm(a), arm_b = arm(b);
    Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
    const Vec<2> dir[2] = {n, s};
    for (int row = 0; row < 2; ++row) {
      const Vec<2>& e = dir[row];
      B.block<1, 2>(row, 0) = -e.transpose();
      B(row, 2) = -e.dot(arm_a);
      B.block<1, 2>(row, 3) = e.transpose();
      B(row, 5) = e.dot(arm_b);
    }
    B(2, 2) = -1;
    B(2, 5) = 1;
    return B.transpose() * D.asDiagonal() * B;
  }
}

template BondMatrix<2> facet_spring_stiffness<2>(const Vec<2>&, const Vec<2>&,
                                                 const FacetSpring<2>&);
template BondMatrix<3> facet_spring_stiffness<3>(const Vec<3>&, const Vec<3>&,
                                                 const FacetSpring<3>&);

}  // namespace forcechain::lattice
