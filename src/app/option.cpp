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

void CliRegistrar::extension() {
  if (!extension_) return;
  extension_->addFlags(app_);
  extended_ = true;
}

}  // namespace detail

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
