#include "app/cli.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>

#include "model/model_io.h"
#include "sim/format.h"

namespace shearer {
namespace {
// Edit distance of two names, case-insensitive (insertions, deletions, substitutions).
std::size_t editDistance(const std::string& a, const std::string& b) {
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                         prev[j - 1] + (lower(a[i - 1]) != lower(b[j - 1]) ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string stripDashes(const std::string& s) {
  const auto b = s.find_first_not_of('-');
  return b == std::string::npos ? std::string() : s.substr(b);
}
}  // namespace

bool isDecimalNumber(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto digits = [&] {
    const std::size_t from = i;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    return i - from;
  };
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < n && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

namespace {
/// Why `text` is not a finite decimal number, "" when it is one.
std::string notFiniteDecimal(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool whole = !text.empty() && end == text.c_str() + text.size();
  if (!isDecimalNumber(text))
    return whole && !std::isfinite(v) ? "'" + text + "' is not a finite number"
                                      : "'" + text + "' is not a number (decimal digits)";
  if (!std::isfinite(v)) return "'" + text + "' is out of the range of a double";
  return {};
}
}  // namespace

CLI::Validator finiteNumber() {
  return CLI::Validator([](std::string& text) { return notFiniteDecimal(text); }, "NUMBER",
                        "finite number");
}

namespace {
/// Drops the leading zeros of a string of digits ("007" -> "7", "000" -> "0").
void dropLeadingZeros(std::string& digits, std::size_t from) {
  const std::size_t nz = digits.find_first_not_of('0', from);
  digits.erase(from, (nz == std::string::npos ? digits.size() - 1 : nz) - from);
}
}  // namespace

CLI::Validator wholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "'" + text + "' is not a whole number >= 0";
        dropLeadingZeros(text, 0);
        return {};
      },
      "UINT", "whole number");
}

void requireDecimalNumbers(CLI::App& app) {
  // Floating point: the decimal form. Integers: digits with an optional sign, so that
  // CLI11's base-0 conversion reads them in decimal.
  const CLI::Validator decimal(
      [](std::string& text) -> std::string { return notFiniteDecimal(text); }, "");
  const CLI::Validator integer(
      [](std::string& text) -> std::string {
        const std::size_t from = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
        if (text.size() == from || text.find_first_not_of("0123456789", from) != std::string::npos)
          return "'" + text + "' is not a whole number (decimal digits)";
        dropLeadingZeros(text, from);
        return {};
      },
      "");
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag without a value
    const std::string type = opt->get_type_name();
    if (type.rfind("FLOAT", 0) == 0)
      opt->check(decimal);
    else if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0)
      opt->check(integer);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    requireDecimalNumbers(*sub);
}

namespace {
std::vector<std::string>& failureNotes() {
  static std::vector<std::string> notes;
  return notes;
}
}  // namespace

void noteOutputFailure(const std::string& what) {
  failureNotes().push_back(what);
}

const std::vector<std::string>& outputFailures() {
  return failureNotes();
}

std::string suggestFlag(const CLI::App& app, const std::string& arg) {
  const std::string name = stripDashes(arg.substr(0, arg.find('=')));
  if (name.empty()) return {};
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& l : opt->get_lnames()) {
      const std::size_t d = editDistance(name, l);
      if (d < best_d) {
        best_d = d;
        best = "--" + l;
      }
    }
    for (const std::string& sn : opt->get_snames()) {
      const std::size_t d = editDistance(name, sn);
      if (d < best_d) {
        best_d = d;
        best = "-" + sn;
      }
    }
  }
  // Close: at most a third of the name changes (two edits for short names).
  const std::size_t close = std::max<std::size_t>(2, name.size() / 3);
  return best_d <= close ? best : std::string();
}

std::string unknownFlagMessage(const CLI::App& app, const std::vector<std::string>& extras) {
  for (const std::string& a : extras) {
    if (a.size() < 2 || a[0] != '-') continue;
    const std::string flag = a.substr(0, a.find('='));
    const std::string nearest = suggestFlag(app, flag);
    return "unknown flag " + flag +
           (nearest.empty() ? std::string(" (see --help for the flags)")
                            : "; did you mean " + nearest + "?");
  }
  if (!extras.empty())
    return "unexpected argument '" + extras.front() + "' (a value without its flag?)";
  return "unexpected arguments";
}

int parseOrExplain(CLI::App& app, int argc, char** argv) {
  requireDecimalNumbers(app);
  bool check_only = false;
  app.add_flag(kCheckFlagsFlag, check_only, "check the flags and run nothing")->group("");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError&) {
    std::cerr << app.get_name() << ": " << unknownFlagMessage(app, app.remaining()) << "\n";
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" of CLI11 with exit code 0.
    const int cli = app.exit(e);
    return cli == 0 ? kExitCompleted : kExitBadInput;
  }
  return check_only ? kExitCompleted : -1;
}

int guardedMain(const std::string& name, const std::function<int()>& body) {
  try {
    const int rc = body();
    // An output asked for and not made: the run is not what the command line asked for.
    for (const std::string& what : outputFailures())
      std::cerr << name << ": internal error: " << oneLine(what) << "\n";
    return rc == kExitCompleted && !outputFailures().empty() ? kExitInternal : rc;
  } catch (const CLI::Error& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ModelError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": " << oneLine(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << oneLine(e.what()) << "\n";
    return kExitInternal;
  }
}

int exitCodeOf(const RecordedRun& rec) {
  return rec.result.completed ? kExitCompleted : kExitStopped;
}

bool refuseNotOffered(const std::string& name, int argc, char** argv,
                      const std::vector<NotOffered>& refused) {
  for (int i = 1; i < argc; ++i)
    for (const NotOffered& r : refused) {
      const std::string a = argv[i];
      if (a == r.flag || a.rfind(r.flag + "=", 0) == 0) {
        std::cerr << name << ": " << r.flag << " is not offered: " << r.why << "\n";
        return true;
      }
    }
  return false;
}

}  // namespace shearer
