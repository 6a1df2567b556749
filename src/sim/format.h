// Number and message formatting shared by the run glue, the analyses and the scenarios.
#pragma once

#include <string>

namespace shearer {

/// `v` with exactly `digits` decimals ("%.*f"), e.g. formatFixed(2.0, 2) == "2.00".
std::string formatFixed(double v, int digits);

/// `v` as the default ostream writes it (6 significant digits), for messages.
std::string shortNumber(double v);

/// A multi-line message (SimTK exceptions) as one line: lines trimmed, empty lines dropped,
/// the rest joined by single spaces.
std::string oneLine(const std::string& text);

}  // namespace shearer
