#include "app/option.h"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace shearer {

OptionSpec& OptionSpec::range(double low, double high) {
  has_range = true;
  lo = low;
  hi = high;
  return *this;
}

OptionSpec& OptionSpec::oneOf(std::vector<std::string> values) {
  choices = std::move(values);
  return *this;
}

OptionSpec& OptionSpec::separatedBy(char c) {
  delimiter = c;
  return *this;
}

OptionSpec& OptionSpec::check(std::function<std::string(const std::string&)> why) {
  extra_check = std::move(why);
  return *this;
}

OptionSpec option(std::string flag, std::string unit, std::string help) {
  OptionSpec s;
  s.flag = std::move(flag);
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}

std::string keywordOf(const std::string& flag) {
  std::string k = flag.substr(std::min(flag.find_first_not_of('-'), flag.size()));
  for (char& c : k)
    if (c == '-') c = '_';
  return k;
}

namespace detail {

/// The checks of an option of field type T, in the order CLI11 applies them.
template <class T>
std::vector<CLI::Validator> optionChecks(const OptionSpec& s) {
  using E = std::conditional_t<
      std::is_same_v<T, std::vector<double>>, double,
      std::conditional_t<std::is_same_v<T, std::vector<std::string>>, std::string, T>>;
  std::vector<CLI::Validator> c;
  if (s.existing_file) c.push_back(CLI::ExistingFile);
  if (s.decimal_only) c.push_back(finiteNumber());
  if (s.whole_only) c.push_back(wholeNumber());
  if constexpr (std::is_same_v<E, int>) {
    if (s.has_range) c.push_back(CLI::Range(static_cast<int>(s.lo), static_cast<int>(s.hi)));
    if (!s.choices.empty()) {
      std::vector<int> values;
      for (const std::string& v : s.choices) values.push_back(std::stoi(v));
      c.push_back(CLI::IsMember(values));
    }
  } else {
    if constexpr (std::is_same_v<E, double>)
      if (s.has_range) c.push_back(CLI::Range(s.lo, s.hi));
    if (!s.choices.empty()) c.push_back(CLI::IsMember(s.choices));
  }
  if (s.extra_check)
    c.push_back(CLI::Validator([f = s.extra_check](std::string& v) { return f(v); }, ""));
  return c;
}

/// Registers each visited option on a CLI11 app, bound to its field.
class CliRegistrar : public EachOptionVisitor<CliRegistrar> {
 public:
  /// Registers on `app`; `extension` (may be null) adds its flags at extension().
  CliRegistrar(CLI::App& app, FlagExtension* extension) : app_(app), extension_(extension) {}
  /// Registers one option.
  template <class T>
  void each(T& v, const OptionSpec& s) {
    if constexpr (std::is_same_v<T, bool>) {
      app_.add_flag((v ? "!" : "") + s.flag, v, s.help);
    } else {
      CLI::Option* o = app_.add_option(s.flag, v, s.help);
      for (const CLI::Validator& c : optionChecks<T>(s)) o->check(c);
      if (s.required) o->required();
      if (s.delimiter != '\0') o->delimiter(s.delimiter);
      if (s.show_default) o->capture_default_str();
    }
  }
  /// Registers the extension's flags, if there is an extension.
  void extension() override;
  /// Whether the declaration had a place for the extension's flags and they were added.
  bool extended() const { return extended_; }

 private:
  CLI::App& app_;
  FlagExtension* extension_;
  bool extended_ = false;
};

void CliRegistrar::extension() {
  if (!extension_) return;
  extension_->addFlags(app_);
  extended_ = true;
}

}  // namespace detail

void addOptions(CLI::App& app, const std::function<void(OptionVisitor&)>& declare,
                std::function<void()> check, FlagExtension* extension) {
  detail::CliRegistrar r(app, extension);
  declare(r);
  FlagExtension* const used = r.extended() ? extension : nullptr;
  app.parse_complete_callback([check = std::move(check), used] {
    check();
    if (used) used->check();
  });
}

int optionsMain(const std::string& title, const std::string& name, int argc, char** argv,
                const std::function<void(OptionVisitor&)>& declare, std::function<void()> check,
                const std::vector<NotOffered>& not_offered,
                const std::function<void(const CLI::App&)>& after_parse, FlagExtension* extension,
                const std::function<int()>& program) {
  CLI::App app{title};
  addOptions(app, declare, std::move(check), extension);
  if (refuseNotOffered(name, argc, argv, not_offered)) return kExitBadInput;
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  after_parse(app);
  return guardedMain(name, program);
}

namespace {

/// A value as its flag's text: numbers in their shortest exact decimal form ("700",
/// "2e-05"), which reads back as the same double.
std::string textOf(double v) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string textOf(int v) {
  return std::to_string(v);
}
std::string textOf(unsigned long long v) {
  return std::to_string(v);
}
std::string textOf(const std::string& v) {
  return v;
}

/// The default as --help shows it (CLI11's capture_default_str()).
template <class T>
std::string defaultText(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_arithmetic_v<T>) {
    std::ostringstream os;
    os << v;
    return os.str();
  } else {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ",") + defaultText(e);
    return s;
  }
}

/// The Python type name of a field type.
template <class T>
const char* typeOf() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  if constexpr (std::is_same_v<T, int>) return "int";
  if constexpr (std::is_same_v<T, unsigned long long>) return "uint";
  if constexpr (std::is_same_v<T, double>) return "float";
  if constexpr (std::is_same_v<T, std::string>) return "str";
  if constexpr (std::is_same_v<T, std::vector<double>>) return "list[float]";
  return "list[str]";
}

/// Collects the visited options as OptionInfo rows.
class TableBuilder : public EachOptionVisitor<TableBuilder> {
 public:
  std::vector<OptionInfo> table;
  template <class T>
  void each(T& v, const OptionSpec& s) {
    OptionInfo i;
    i.spec = s;
    i.keyword = keywordOf(s.flag);
    i.type = typeOf<T>();
    if constexpr (std::is_same_v<T, bool>)
      i.default_value = false;
    else
      i.default_value = v;
    if (s.show_default) i.default_text = defaultText(v);
    table.push_back(std::move(i));
  }
};

/// Sets the visited fields named in a map of keyword values, each value checked first.
class Assigner : public EachOptionVisitor<Assigner> {
 public:
  explicit Assigner(const std::map<std::string, OptionValue>& values) : values_(values) {}
  std::size_t used = 0;
  template <class T>
  void each(T& v, const OptionSpec& s) {
    const auto at = values_.find(keywordOf(s.flag));
    if (at == values_.end()) return;
    ++used;
    const T* given = std::get_if<T>(&at->second);
    if (!given)
      throw InputError(at->first + ": expected a value of type " + typeOf<T>() + " (" + s.flag +
                       ")");
    if constexpr (std::is_same_v<T, bool>) {
      if (*given) v = !v;
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      checked(at->first, s, textOf(*given), detail::optionChecks<T>(s));
      v = *given;
    } else {
      for (const auto& e : *given) checked(at->first, s, textOf(e), detail::optionChecks<T>(s));
      v = *given;
    }
  }

 private:
  static void checked(const std::string& keyword, const OptionSpec& s, std::string text,
                      const std::vector<CLI::Validator>& checks) {
    const std::string as_given = text;
    for (const CLI::Validator& c : checks)
      if (const std::string why = c(text); !why.empty())
        throw InputError(keyword + "=" + as_given + " (" + s.flag + "): " + why);
  }
  const std::map<std::string, OptionValue>& values_;
};

}  // namespace

std::vector<OptionInfo> optionTable(const std::function<void(OptionVisitor&)>& declare) {
  TableBuilder b;
  declare(b);
  return std::move(b.table);
}

void assignOptions(const std::function<void(OptionVisitor&)>& declare,
                   const std::map<std::string, OptionValue>& values) {
  std::vector<std::string> known;
  for (const OptionInfo& i : optionTable(declare)) known.push_back(i.keyword);
  for (const auto& [k, v] : values)
    if (std::find(known.begin(), known.end(), k) == known.end())
      throw InputError(k + ": no such option");
  Assigner a(values);
  declare(a);
}

}  // namespace shearer
