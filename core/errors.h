#pragma once
// The error kinds that map to the command's exit codes (design.md): bad input → 2,
// numerical failure → 3, anything else → 1.
#include <sstream>
#include <stdexcept>
#include <string>

namespace forcechain {

/// Bad input: usage, scene, packing file, parameter out of range. The message names what
/// (entry or file), the value found and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Numerical failure: no convergence, NaN/Inf, singular system. The message carries the
/// figures that show it.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError(message) unless condition holds: for user input.
inline void require_input(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

/// A number for a message, with `precision` significant digits ("1.5e-08", "0.4").
inline std::string figure(double value, int precision = 6) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

}  // namespace forcechain
