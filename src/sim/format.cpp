#include "sim/format.h"

#include <cstdio>
#include <sstream>

namespace shearer {

std::string formatFixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string shortNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string oneLine(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    out += (out.empty() ? "" : " ") + line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
  }
  return out;
}

}  // namespace shearer
