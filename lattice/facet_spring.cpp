#include "lattice/facet_spring.h"

#include <stdexcept>

namespace forcechain::lattice {

namespace {

// [r]×, so that [r]× θ = r × θ.
Mat<3> cross_matrix(const Vec<3>& r) {
  Mat<3> m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

}  // namespace

template <int dim>
BondMatrix<dim> facet_spring_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                       const FacetSpring<dim>& facet) {
  const Vec<dim> d = b - a;
  const double L = d.norm();
  if (!(L > 0)) throw std::invalid_argument("facet_spring_stiffness: zero-length bond");
  if constexpr (dim == 2) {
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
  } else {
    const Vec<3> n = d / L;
    const Mat<3> nn = n * n.transpose(), P = Mat<3>::Identity() - nn;
    const Mat<3> S = P * facet.facet_second_moment * P;
    const double E = facet.youngs_modulus, alpha = facet.shear_ratio, J = S.trace();
    Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
    D.topLeftCorner<3, 3>() = E * facet.facet_area / L * (nn + alpha * P);
    D.bottomRightCorner<3, 3>() = E / L * ((J * P - S) + alpha * J * nn);

    // θ×(c − x) = −[c − x]× θ: B = [−I, [r_a]×, I, −[r_b]×; 0, −I, 0, I], r = c − x.
    const Mat<3> I3 = Mat<3>::Identity();
    Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
    B.block<3, 3>(0, 0) = -I3;
    B.block<3, 3>(0, 3) = cross_matrix(facet.facet_center - a);
    B.block<3, 3>(0, 6) = I3;
    B.block<3, 3>(0, 9) = -cross_matrix(facet.facet_center - b);
    B.block<3, 3>(3, 3) = -I3;
    B.block<3, 3>(3, 9) = I3;
    return B.transpose() * D * B;
  }
}

template BondMatrix<2> facet_spring_stiffness<2>(const Vec<2>&, const Vec<2>&,
                                                 const FacetSpring<2>&);
template BondMatrix<3> facet_spring_stiffness<3>(const Vec<3>&, const Vec<3>&,
                                                 const FacetSpring<3>&);

}  // namespace forcechain::lattice
