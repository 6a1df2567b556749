// One declaration per run option. An option is declared once, in a function that visits the
// fields of a typed options struct (its flag, unit, help, range or choices, whether it
// changes results; the field's initial value is the default). The command line (CLI11, by
// addOptions()) and the Python keyword arguments (optionTable(), assignOptions()) are both
// made from that declaration, with the same checks.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "app/cli.h"

namespace shearer {

/// Flags that a layer above src/ adds to a command line (the video flags of viz/, which
/// src/ may not see): registered where a declaration calls OptionVisitor::extension().
class FlagExtension {
 public:
  virtual ~FlagExtension() = default;
  /// Registers the flags on `app`, bound to the extension's own options.
  virtual void addFlags(CLI::App& app) = 0;
  /// Checks their values once every flag is parsed; throws CLI::ValidationError.
  virtual void check() const = 0;
};

/// How one option is declared: everything but its value, which is a field of the options
/// struct. Made by option() and its setters: option("--duration", "s", "simulated time, s")
/// .decimal().range(1e-4, 600).
struct OptionSpec {
  /// "--duration"; a switch that turns something off starts "--no-" ("--no-figures"); a
  /// name without dashes is a positional argument ("args").
  std::string flag;
  std::string unit;            ///< unit of the value ("s", "Hz", "r/min", "A", ...); "" for none
  std::string help;            ///< the --help text
  bool has_range = false;      ///< lo and hi hold
  double lo = 0, hi = 0;       ///< inclusive range of the value, in `unit`
  bool decimal_only = false;   ///< finiteNumber() before the range
  bool whole_only = false;     ///< wholeNumber(): a whole number >= 0 in decimal digits
  bool existing_file = false;  ///< the value names a file that exists
  std::vector<std::string> choices;  ///< the values allowed (empty: any)
  bool show_default = true;          ///< --help shows the default
  bool required = false;             ///< the option must be given
  char delimiter = '\0';             ///< a list option's separator ('\0': one value a time)
  /// Whether a changed value changes the results (false: documented as leaving them alone,
  /// tests/contract/flag_contract.py checks both).
  bool changes_results = true;
  /// A further check of the value as given (text): "" when it passes, else why not.
  std::function<std::string(const std::string&)> extra_check;

  /// Limits the value to [lo, hi] (in `unit`).
  OptionSpec& range(double low, double high);
  /// Accepts finite decimal numbers only (finiteNumber(); CLI::Range lets "nan" through).
  OptionSpec& decimal() { return set(decimal_only); }
  /// Accepts whole numbers >= 0 in decimal digits (wholeNumber()).
  OptionSpec& whole() { return set(whole_only); }
  /// Accepts the name of an existing file only.
  OptionSpec& existingFile() { return set(existing_file); }
  /// Accepts these values only.
  OptionSpec& oneOf(std::vector<std::string> values);
  /// --help shows no default (the default is a rule the help text states).
  OptionSpec& noDefault() { return set(show_default, false); }
  /// The option must be given.
  OptionSpec& mandatory() { return set(required); }
  /// A list option: the values given once, separated by `c`.
  OptionSpec& separatedBy(char c);
  /// The results do not depend on the value (progress lines, parallel jobs, a recorded seed).
  OptionSpec& resultsUnchanged() { return set(changes_results, false); }
  /// Adds a check of the value as text: `why(text)` returns "" when it passes.
  OptionSpec& check(std::function<std::string(const std::string&)> why);

 private:
  /// Sets `field` to `value` and returns the spec (the setters above).
  OptionSpec& set(bool& field, bool value = true) {
    field = value;
    return *this;
  }
};

/// Declares the option `flag` with its unit ("" for none) and help text.
OptionSpec option(std::string flag, std::string unit, std::string help);

/// Visits the options of an options struct, one call per option with its field and spec. A
/// declaration function (e.g. declare(OptionVisitor&, SteadyCutOptions&)) calls it in --help
/// order.
class OptionVisitor {
 public:
  virtual ~OptionVisitor() = default;
  /// A number.
  virtual void visit(double& value, const OptionSpec& spec) = 0;
  /// A whole number.
  virtual void visit(int& value, const OptionSpec& spec) = 0;
  /// A whole number >= 0 (a seed).
  virtual void visit(unsigned long long& value, const OptionSpec& spec) = 0;
  /// A text, a choice or a path.
  virtual void visit(std::string& value, const OptionSpec& spec) = 0;
  /// A switch: given, it sets the field to the opposite of its default.
  virtual void visit(bool& value, const OptionSpec& spec) = 0;
  /// A list of numbers.
  virtual void visit(std::vector<double>& value, const OptionSpec& spec) = 0;
  /// A list of texts.
  virtual void visit(std::vector<std::string>& value, const OptionSpec& spec) = 0;
  /// The place, in --help order, of the flags a RunExtension adds (the video flags).
  virtual void extension() {}
};

/// An OptionVisitor whose calls all go to Derived::each(field, spec), a template.
template <class Derived>
class EachOptionVisitor : public OptionVisitor {
 public:
  /// Forwards to Derived::each.
  void visit(double& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(int& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(unsigned long long& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(std::string& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(bool& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(std::vector<double>& v, const OptionSpec& s) override { self().each(v, s); }
  /// Forwards to Derived::each.
  void visit(std::vector<std::string>& v, const OptionSpec& s) override { self().each(v, s); }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

/// The value of one option outside its struct (a Python keyword argument, a default).
using OptionValue = std::variant<bool, int, unsigned long long, double, std::string,
                                 std::vector<double>, std::vector<std::string>>;

/// One option as the Python keyword arguments see it.
struct OptionInfo {
  OptionSpec spec;
  std::string keyword;        ///< the flag without its dashes, '-' as '_' ("no_figures")
  std::string type;           ///< bool, int, uint, float, str, list[float] or list[str]
  OptionValue default_value;  ///< a switch: false (not given)
  std::string default_text;   ///< the default as --help shows it ("" when it shows none)
};

/// The Python keyword of `flag`: no dashes, '-' as '_' ("--t-change" -> "t_change").
std::string keywordOf(const std::string& flag);

/// Registers the options `declare` visits on `app`, and, where the declaration places them,
/// the flags of `extension` (may be null). Once parsing is complete, `check` and the
/// extension's check() test the combination (the app's parse-complete callback: a caller
/// must not set its own). The fields `declare` binds must outlive parsing. The CLI11 work is
/// compiled once, in option.cpp, not in every executable that declares options.
void addOptions(CLI::App& app, const std::function<void(OptionVisitor&)>& declare,
                std::function<void()> check, FlagExtension* extension);

/// Registers the options of `o` (declare(OptionVisitor&, Options&)) on `app`, and, where the
/// declaration places them, the flags of `extension` (may be null); checkOptions(o) and the
/// extension's check() run once parsing is complete. `o` must outlive parsing.
template <class Options>
void addOptions(CLI::App& app, Options& o, FlagExtension* extension = nullptr) {
  addOptions(
      app, [&o](OptionVisitor& v) { declare(v, o); }, [&o] { checkOptions(o); }, extension);
}

/// The flags an Options refuses with a reason before parsing (refuseNotOffered()): none,
/// unless an overload for the Options says otherwise.
template <class Options>
std::vector<NotOffered> notOffered(const Options&) {
  return {};
}
/// Called once the command line is parsed: nothing, unless an overload for the Options reads
/// something of `app` (e.g. which flags were given).
template <class Options>
void afterParse(Options&, const CLI::App&) {}

/// The main() of an executable titled `title` and named `name`: registers the options
/// `declare` visits (addOptions(), with `check` and `extension`, may be null), refuses the
/// flags `not_offered` names, parses (parseOrExplain()), calls `after_parse` and runs
/// `program` under guardedMain(). Returns the exit code.
int optionsMain(const std::string& title, const std::string& name, int argc, char** argv,
                const std::function<void(OptionVisitor&)>& declare, std::function<void()> check,
                const std::vector<NotOffered>& not_offered,
                const std::function<void(const CLI::App&)>& after_parse, FlagExtension* extension,
                const std::function<int()>& program);

/// The main() of an executable with options `o`: registers them (addOptions(), with
/// `extension`, may be null), refuses the flags notOffered(o) names, parses
/// (parseOrExplain()), and runs `program` under guardedMain(). Returns the exit code.
template <class Options>
int optionsMain(int argc, char** argv, Options& o, FlagExtension* extension,
                const std::function<int()>& program) {
  return optionsMain(
      Options::kTitle, Options::kName, argc, argv, [&o](OptionVisitor& v) { declare(v, o); },
      [&o] { checkOptions(o); }, notOffered(o), [&o](const CLI::App& app) { afterParse(o, app); },
      extension, program);
}

/// The options `declare` visits, in order, as the Python keywords see them.
std::vector<OptionInfo> optionTable(const std::function<void(OptionVisitor&)>& declare);

/// The options of Options (its default-constructed value), as the Python keywords see them.
template <class Options>
std::vector<OptionInfo> optionTable() {
  Options o;
  return optionTable([&o](OptionVisitor& v) { declare(v, o); });
}

/// Sets the fields `declare` visits from `values` (by keyword): each value is checked as the
/// flag's value is on the command line (the same validators, applied to its decimal text), a
/// switch given true takes the opposite of its default. Throws InputError naming the keyword
/// and the value ("duration=700: ..."); a keyword that names no option is an InputError too.
void assignOptions(const std::function<void(OptionVisitor&)>& declare,
                   const std::map<std::string, OptionValue>& values);

/// assignOptions() on the options of `o`, then checkOptions(o).
template <class Options>
void assignOptions(Options& o, const std::map<std::string, OptionValue>& values) {
  assignOptions([&o](OptionVisitor& v) { declare(v, o); }, values);
  checkOptions(o);
}

}  // namespace shearer
