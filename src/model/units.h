// Units a model file may use, per quantity, and the parser that turns "8 mm" into 0.008.
// Conversion to SI happens once, here, at load time (docs/theory.md: SI everywhere in the code).
#pragma once

#include <string>
#include <vector>

namespace shearer {

/// Physical kind of an attribute value; each has an SI unit and a list of allowed units.
enum class Quantity {
  Dimensionless,        ///< a plain number, no unit allowed
  Angle,                ///< rad, deg
  AngularSpeed,         ///< rad/s, rpm (r/min)
  AngularAcceleration,  ///< rad/s^2, rpm/s (r/min/s)
  LinearSpeed,          ///< m/s, m/min
  Length,               ///< m, mm, um
  Stress,               ///< Pa, kPa, MPa, GPa
  Time,                 ///< s, ms, us
  Frequency,            ///< Hz, kHz
  Inductance,           ///< H, mH, uH
  Resistance,           ///< ohm
  Voltage,              ///< V, kV
  Current,              ///< A
  Power,                ///< W, kW
  Flux,                 ///< Wb
  Torque,               ///< N*m, kN*m
  TorsionalStiffness,   ///< N*m/rad, kN*m/rad, MN*m/rad
  TorsionalDamping,     ///< N*m*s/rad
  LinearStiffness,      ///< N/m, N/mm, N/um, kN/mm
};

/// One unit symbol a file may write and its factor to the SI unit (value_SI = value * factor).
struct UnitInfo {
  std::string symbol;  ///< as documented, e.g. "N*m/rad"
  double factor = 1;   ///< multiplier to SI
};

/// The units allowed for a quantity, SI unit first; empty for Dimensionless.
const std::vector<UnitInfo>& unitsOf(Quantity q);

/// The SI unit symbol of a quantity ("" for Dimensionless), as the writer writes it.
std::string siUnit(Quantity q);

/// Human name of a quantity, e.g. "angular speed", for messages and the tag reference.
std::string quantityName(Quantity q);

/// "rad, deg" style list of the allowed unit symbols of a quantity ("none" if dimensionless).
std::string allowedUnitsText(Quantity q);

/// Result of parsing one value: ok, or an error with what was wrong and what was expected.
struct ParsedValue {
  bool ok = false;
  double value = 0;      ///< SI value when ok
  std::string problem;   ///< what is wrong with the text, when !ok
  std::string expected;  ///< what would have been right, when !ok
};

/// Parses "NUMBER" or "NUMBER UNIT" (unit after optional white space). A number without a unit
/// is in the SI unit of q. Rejects non-numbers, non-finite values and units not allowed for q.
/// Unit matching ignores spaces and '*' inside the unit ("N m/rad" == "N*m/rad").
ParsedValue parseQuantity(const std::string& text, Quantity q);

/// Parses a list "N1 N2 ... [UNIT]" (white space or commas between numbers, one optional unit
/// at the end for all of them). Returns ok with the values in SI, or the first problem.
struct ParsedList {
  bool ok = false;
  std::vector<double> values;
  std::string problem;
  std::string expected;
};
ParsedList parseQuantityList(const std::string& text, Quantity q);

/// Parses a whole number (optional sign, digits only). ok = false if the text is anything else.
ParsedValue parseInteger(const std::string& text);

/// Shortest text that reads back to exactly the same double ("0.1", "1.6e+09").
std::string formatNumber(double v);

/// formatNumber(v) followed by a space and the SI unit of q (no unit for Dimensionless).
std::string formatSI(double v, Quantity q);

}  // namespace shearer
