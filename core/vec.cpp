#include "core/vec.h"

#include <cmath>

namespace forcechain {

template <>
double ball_volume<2>(double radius) {
  return M_PI * radius * radius;
}
template <>
double ball_volume<3>(double radius) {
  return 4.0 / 3.0 * M_PI * radius * radius * radius;
}

}  // namespace forcechain
