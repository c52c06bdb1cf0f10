#pragma once
// Coefficient checks shared by the contact laws: one message shape for every law,
// `<law>: "<coefficient>" = <value> <what was expected>`, thrown as forcechain::InputError.
#include <cmath>
#include <sstream>
#include <string>

#include "core/errors.h"

namespace forcechain::dem::detail {

inline std::string format_value(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

inline void check(bool condition, const std::string& law, const std::string& coefficient,
                  double value, const std::string& expected) {
  if (!condition)
    throw InputError(law + ": \"" + coefficient + "\" = " + format_value(value) + " " + expected);
}

inline void check_positive(const std::string& law, const std::string& coefficient, double value) {
  check(std::isfinite(value) && value > 0, law, coefficient, value, "must be positive and finite");
}

inline void check_non_negative(const std::string& law, const std::string& coefficient,
                               double value) {
  check(std::isfinite(value) && value >= 0, law, coefficient, value,
        "must be non-negative and finite");
}

/// Strengths and other thresholds: positive, +infinity meaning "never".
inline void check_threshold(const std::string& law, const std::string& coefficient, double value) {
  check(!std::isnan(value) && value > 0, law, coefficient, value,
        "must be positive (infinity: unbreakable)");
}

inline void check_restitution(const std::string& law, double value) {
  check(std::isfinite(value) && value > 0 && value <= 1, law, "restitution", value,
        "must lie in (0, 1]");
}

}  // namespace forcechain::dem::detail
