#include "dem/tangential_spring.h"

#include <cmath>

#include "dem/law_checks.h"

namespace forcechain::dem {

TangentialSpring::TangentialSpring(double stiffness, double shear_modulus, double friction,
                                   double damping)
    : stiffness_(stiffness), shear_modulus_(shear_modulus), friction_(friction), damping_(damping) {
  detail::check_non_negative("TangentialSpring", "friction", friction);
  detail::check_non_negative("TangentialSpring", "damping", damping);
}

TangentialSpring TangentialSpring::linear(double stiffness, double friction, double damping) {
  detail::check_positive("TangentialSpring", "stiffness", stiffness);
  return TangentialSpring(stiffness, 0, friction, damping);
}

TangentialSpring TangentialSpring::mindlin(double effective_shear_modulus, double friction,
                                           double damping) {
  detail::check_positive("TangentialSpring", "effective shear modulus", effective_shear_modulus);
  return TangentialSpring(0, effective_shear_modulus, friction, damping);
}

}  // namespace forcechain::dem
