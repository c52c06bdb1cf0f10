#include "lattice/frame_beam.h"

#include <stdexcept>

namespace forcechain::lattice {

double timoshenko_shear_parameter(const BeamSection& section, double length, double shear_modulus,
                                  double shear_coefficient) {
  return 12 * section.youngs_modulus * section.inertia /
         (shear_coefficient * shear_modulus * section.area * length * length);
}

template <int dim>
BondMatrix<dim> frame_beam_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                     const BeamSection& section) {
  if constexpr (dim != 2) {
    throw std::logic_error("frame_beam_stiffness: the 3D frame beam is not yet implemented");
  } else {
    const Vec<2> d = b - a;
    const double L = d.norm();
    if (!(L > 0)) throw std::invalid_argument("frame_beam_stiffness: zero-length bond");
    const double E = section.youngs_modulus, phi = section.shear_parameter;
    const double ka = E * section.area / L;
    const double c = E * section.inertia / (L * L * L * (1 + phi));

    BondMatrix<2> k = BondMatrix<2>::Zero();  // local frame
    k(0, 0) = k(3, 3) = ka;
    k(0, 3) = k(3, 0) = -ka;
    const int bend[4] = {1, 2, 4, 5};
    const double kb[4][4] = {{12, 6 * L, -12, 6 * L},
                             {6 * L, (4 + phi) * L * L, -6 * L, (2 - phi) * L * L},
                             {-12, -6 * L, 12, -6 * L},
                             {6 * L, (2 - phi) * L * L, -6 * L, (4 + phi) * L * L}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) k(bend[i], bend[j]) = c * kb[i][j];

    // u_local = T u_global, node by node: [cos sin 0; −sin cos 0; 0 0 1].
    const double cs = d.x() / L, sn = d.y() / L;
    BondMatrix<2> T = BondMatrix<2>::Zero();
    for (int n = 0; n < 2; ++n) {
      T.block<3, 3>(3 * n, 3 * n) << cs, sn, 0, -sn, cs, 0, 0, 0, 1;
    }
    return T.transpose() * k * T;
  }
}

template BondMatrix<2> frame_beam_stiffness<2>(const Vec<2>&, const Vec<2>&, const BeamSection&);
template BondMatrix<3> frame_beam_stiffness<3>(const Vec<3>&, const Vec<3>&, const BeamSection&);

}  // namespace forcechain::lattice
