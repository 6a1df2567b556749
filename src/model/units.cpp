#include "model/units.h"

#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <system_error>

#include "forces/constants.h"

namespace shearer {
namespace {

const std::map<Quantity, std::vector<UnitInfo>>& unitTable() {
  static const std::map<Quantity, std::vector<UnitInfo>> table = {
      {Quantity::Dimensionless, {}},
      {Quantity::Angle, {{"rad", 1.0}, {"deg", kPi / 180.0}}},
      {Quantity::AngularSpeed,
       {{"rad/s", 1.0}, {"rpm", kRadPerSPerRpm}, {"r/min", kRadPerSPerRpm}}},
      {Quantity::AngularAcceleration,
       {{"rad/s^2", 1.0}, {"rpm/s", kRadPerSPerRpm}, {"r/min/s", kRadPerSPerRpm}}},
      {Quantity::LinearSpeed, {{"m/s", 1.0}, {"m/min", 1.0 / 60.0}}},
      {Quantity::Length, {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}}},
      {Quantity::Stress, {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}}},
      {Quantity::Time, {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}}},
      {Quantity::Frequency, {{"Hz", 1.0}, {"kHz", 1e3}}},
      {Quantity::Inductance, {{"H", 1.0}, {"mH", 1e-3}, {"uH", 1e-6}}},
      {Quantity::Resistance, {{"ohm", 1.0}}},
      {Quantity::Voltage, {{"V", 1.0}, {"kV", 1e3}}},
      {Quantity::Current, {{"A", 1.0}}},
      {Quantity::Power, {{"W", 1.0}, {"kW", 1e3}}},
      {Quantity::Flux, {{"Wb", 1.0}}},
      {Quantity::Torque, {{"N*m", 1.0}, {"kN*m", 1e3}}},
      {Quantity::TorsionalStiffness, {{"N*m/rad", 1.0}, {"kN*m/rad", 1e3}, {"MN*m/rad", 1e6}}},
      {Quantity::TorsionalDamping, {{"N*m*s/rad", 1.0}}},
      {Quantity::LinearStiffness, {{"N/m", 1.0}, {"N/mm", 1e3}, {"N/um", 1e6}, {"kN/mm", 1e6}}},
  };
  return table;
}

// Unit spelling that ignores spaces and multiplication signs: "N m/rad" == "N*m/rad".
std::string normalizeUnit(const std::string& u) {
  std::string out;
  for (char c : u)
    if (c != ' ' && c != '\t' && c != '*') out += c;
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

ParsedValue fail(std::string problem, std::string expected) {
  ParsedValue r;
  r.problem = std::move(problem);
  r.expected = std::move(expected);
  return r;
}

// Reads one number at the start of text (after white space); returns the index past it, or
// npos with *problem set.
std::size_t readNumber(const std::string& text, std::size_t pos, double* v, std::string* problem) {
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  const char* begin = text.data() + pos;
  const char* end = text.data() + text.size();
  if (pos < text.size() && text[pos] == '+') ++begin;  // from_chars rejects a leading '+'
  const auto res = std::from_chars(begin, end, *v);
  if (res.ec == std::errc::result_out_of_range) {
    *problem = "'" + text + "' is out of the range of a double";
    return std::string::npos;
  }
  if (res.ec != std::errc() || res.ptr == begin) {
    *problem = "'" + text + "' is not a number";
    return std::string::npos;
  }
  if (!std::isfinite(*v)) {
    *problem = "'" + text + "' is not a finite number";
    return std::string::npos;
  }
  // A subnormal number (below 2.2e-308) keeps only part of its digits, and any arithmetic
  // on it underflows to zero: no physical value of the model is that small.
  if (*v != 0 && !std::isnormal(*v)) {
    *problem = "'" + text + "' is below the smallest normal double (2.2e-308)";
    return std::string::npos;
  }
  return static_cast<std::size_t>(res.ptr - text.data());
}

// Factor of a unit for q, or false if the unit is not allowed.
bool unitFactor(const std::string& unit, Quantity q, double* factor) {
  const std::string key = normalizeUnit(unit);
  for (const auto& u : unitsOf(q)) {
    if (normalizeUnit(u.symbol) == key) {
      *factor = u.factor;
      return true;
    }
  }
  return false;
}

std::string numberExpected(Quantity q) {
  if (q == Quantity::Dimensionless) return "a finite number without a unit";
  return "a finite number, optionally followed by a unit (" + allowedUnitsText(q) +
         "; without a unit: " + siUnit(q) + ")";
}

std::string unitProblem(const std::string& unit, Quantity q) {
  if (q == Quantity::Dimensionless) return "unit '" + unit + "' given for a dimensionless value";
  return "unit '" + unit + "' is not allowed for " + quantityName(q);
}

std::string unitExpected(Quantity q) {
  if (q == Quantity::Dimensionless) return "a plain number";
  return "one of " + allowedUnitsText(q);
}

}  // namespace

const std::vector<UnitInfo>& unitsOf(Quantity q) {
  return unitTable().at(q);
}

std::string siUnit(Quantity q) {
  const auto& u = unitsOf(q);
  return u.empty() ? std::string() : u.front().symbol;
}

std::string quantityName(Quantity q) {
  switch (q) {
    case Quantity::Dimensionless:
      return "a dimensionless value";
    case Quantity::Angle:
      return "an angle";
    case Quantity::AngularSpeed:
      return "an angular speed";
    case Quantity::AngularAcceleration:
      return "an angular acceleration";
    case Quantity::LinearSpeed:
      return "a linear speed";
    case Quantity::Length:
      return "a length";
    case Quantity::Stress:
      return "a stress";
    case Quantity::Time:
      return "a time";
    case Quantity::Frequency:
      return "a frequency";
    case Quantity::Inductance:
      return "an inductance";
    case Quantity::Resistance:
      return "a resistance";
    case Quantity::Voltage:
      return "a voltage";
    case Quantity::Current:
      return "a current";
    case Quantity::Power:
      return "a power";
    case Quantity::Flux:
      return "a magnetic flux linkage";
    case Quantity::Torque:
      return "a torque";
    case Quantity::TorsionalStiffness:
      return "a torsional stiffness";
    case Quantity::TorsionalDamping:
      return "a torsional damping";
    case Quantity::LinearStiffness:
      return "a linear stiffness";
  }
  throw std::logic_error("quantityName: unknown quantity");
}

std::string allowedUnitsText(Quantity q) {
  const auto& units = unitsOf(q);
  if (units.empty()) return "none";
  std::string s;
  for (const auto& u : units) s += (s.empty() ? "" : ", ") + u.symbol;
  return s;
}

ParsedValue parseQuantity(const std::string& raw, Quantity q) {
  const std::string text = trim(raw);
  if (text.empty()) return fail("empty value", numberExpected(q));
  double v = 0;
  std::string problem;
  const std::size_t end = readNumber(text, 0, &v, &problem);
  if (end == std::string::npos) return fail(problem, numberExpected(q));
  const std::string unit = trim(text.substr(end));
  if (unit.size() > 1 && unit[0] == ',' && unit[1] >= '0' && unit[1] <= '9')
    return fail("'" + text + "' has a decimal comma",
                "a decimal point, e.g. '" + text.substr(0, end) + "." +
                    unit.substr(1, unit.find_first_not_of("0123456789", 1) - 1) + "'");
  double factor = 1.0;
  if (!unit.empty() && !unitFactor(unit, q, &factor))
    return fail(unitProblem(unit, q), unitExpected(q));
  const double si = v * factor;
  if (!std::isfinite(si) || (si != 0 && !std::isnormal(si)))
    return fail("'" + text + "' is out of the range of a double in SI units", numberExpected(q));
  ParsedValue r;
  r.ok = true;
  r.value = si;
  return r;
}

ParsedList parseQuantityList(const std::string& raw, Quantity q) {
  ParsedList out;
  std::string text = trim(raw);
  for (char& c : text)
    if (c == ',') c = ' ';
  const std::string expected =
      "numbers separated by spaces or commas, optionally followed by one unit (" +
      allowedUnitsText(q) + "; without a unit: " + siUnit(q) + ")";
  std::size_t pos = 0;
  std::vector<double> values;
  while (true) {
    while (pos < text.size() && text[pos] == ' ') ++pos;
    if (pos >= text.size()) break;
    const char c = text[pos];
    const bool numeric = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
    if (!numeric) break;  // the rest is the unit
    double v = 0;
    std::string problem;
    const std::size_t end = readNumber(text, pos, &v, &problem);
    if (end == std::string::npos) {
      out.problem = "in list '" + raw + "': " + problem;
      out.expected = expected;
      return out;
    }
    values.push_back(v);
    pos = end;
  }
  if (values.empty()) {
    out.problem = "'" + raw + "' is not a list of numbers";
    out.expected = expected;
    return out;
  }
  const std::string unit = trim(text.substr(pos));
  double factor = 1.0;
  if (!unit.empty() && !unitFactor(unit, q, &factor)) {
    out.problem = unitProblem(unit, q);
    out.expected = unitExpected(q);
    return out;
  }
  for (double& v : values) v *= factor;
  out.ok = true;
  out.values = std::move(values);
  return out;
}

ParsedValue parseInteger(const std::string& raw) {
  const std::string text = trim(raw);
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  const std::size_t digits = i;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
  if (text.empty() || i == digits || i != text.size())
    return fail("'" + raw + "' is not a whole number", "a whole number without a unit");
  long long v = 0;
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
  const auto res = std::from_chars(begin, text.data() + text.size(), v);
  if (res.ec != std::errc() || v > 1000000000LL || v < -1000000000LL)
    return fail("'" + raw + "' is too large", "a whole number of at most 1e9");
  ParsedValue r;
  r.ok = true;
  r.value = static_cast<double>(v);
  return r;
}

std::string formatNumber(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string formatSI(double v, Quantity q) {
  const std::string u = siUnit(q);
  return u.empty() ? formatNumber(v) : formatNumber(v) + " " + u;
}

}  // namespace shearer
