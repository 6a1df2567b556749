// The parameter checks of the force elements and laws: one message form for every parameter
// out of range, "<owner>: <name> must be > 0 <unit>, got <value>", thrown as
// std::invalid_argument (the model loader reports the file, line and element around it).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace shearer::checks {

/// A value with 6 significant digits, as every parameter message prints it.
inline std::string formatValue(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// Throws std::invalid_argument "<owner>: <what>, got <v>".
[[noreturn]] inline void reject(const std::string& owner, const std::string& what, double v) {
  throw std::invalid_argument(owner + ": " + what + ", got " + formatValue(v));
}

/// Requires a finite v > 0; `unit` is printed after the bound ("" for none).
inline void requirePositive(const std::string& owner, const std::string& name,
                            const std::string& unit, double v) {
  if (!(v > 0) || !std::isfinite(v))
    reject(owner, name + " must be > 0" + (unit.empty() ? "" : " " + unit), v);
}

/// Requires a finite v >= 0; `unit` is printed after the bound ("" for none).
inline void requireNonNegative(const std::string& owner, const std::string& name,
                               const std::string& unit, double v) {
  if (!(v >= 0) || !std::isfinite(v))
    reject(owner, name + " must be >= 0" + (unit.empty() ? "" : " " + unit), v);
}

/// Requires a finite v in [lo, hi]; `unit` is printed after the bounds ("" for none).
inline void requireInRange(const std::string& owner, const std::string& name,
                           const std::string& unit, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi) || !std::isfinite(v))
    reject(owner,
           name + " must be in [" + formatValue(lo) + ", " + formatValue(hi) + "]" +
               (unit.empty() ? "" : " " + unit),
           v);
}

}  // namespace shearer::checks
