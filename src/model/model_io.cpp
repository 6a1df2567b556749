// Loader and writer of model files. The URDF part (links, inertias, joints) is read with
// urdfdom, the shearer: extension elements with tinyxml2 from the same text, so every message
// can name the file, line, element and attribute. The schema (schema.h) drives both the
// reading and the writing, so the two cannot drift apart.
#include "model/model_io.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "forces/constants.h"
#include "model/gear_geometry.h"
#include "model/model_checks.h"
#include "model/schema.h"
#include "model/units.h"

namespace shearer {

namespace {

constexpr double kAxisTol = 1e-9;  // -: a joint axis counts as +z if within this of (0, 0, 1)
// -: the triangle inequality I1 + I2 >= I3 of the principal moments may miss by this fraction
// of I3. A thin disc has I1 + I2 = I3 exactly, but a file (a CAD export) writes ixx, iyy and
// izz rounded to d significant digits, each off by up to half a unit in its last digit: the
// sum falls short by at most 0.75 10^(1-d) of izz, 7.5e-7 for d = 7. Only izz enters the
// dynamics, so the check only has to catch a typo, which misses by far more.
constexpr double kTriangleRel = 1e-6;
// kg m^2: the least polar inertia of a body, about that of a steel disc 1 mm across and 1 mm
// thick (8e-13 kg m^2); the lightest body of the shipped models has 3e-3. A value below is
// no body of a drive train but a typo or an underflow, and the bound keeps the moments
// normal doubles: izz / 2 (the resolved file's ixx = iyy) is exact and nonzero, so every
// model that loads writes out and reads back the same.
constexpr double kMinPolarInertia = 1e-12;

std::string whatText(const SourceRef& where, const std::string& attribute,
                     const std::string& problem, const std::string& expected) {
  std::string s = where.file;
  if (where.line > 0) s += ":" + std::to_string(where.line);
  s += ": <" + where.element + ">";
  if (!attribute.empty()) s += " " + attribute;
  s += ": " + problem;
  if (!expected.empty()) s += ", expected " + expected;
  return s;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

// A number for messages: 4 significant digits, round-off below 1e-12 shown as 0.
std::string shortNumber(double v) {
  std::ostringstream s;
  s.precision(4);
  s << (std::fabs(v) < 1e-12 ? 0.0 : v);
  return s.str();
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Names (links, joints, stages) are letters, digits, '_', '-' and '.': urdfdom reads the URDF
// with TinyXML 1, which decodes entities and stray '&' differently from tinyxml2, so any
// other character could make the two parsers see different names (fuzzing found "motor&&").
bool isSafeName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}
const char* const kNameExpected = "a non-empty name of letters, digits, '_', '-' and '.'";

// Text for an XML attribute value.
std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const std::string kPrefix = "shearer:";

// ---- the source text, for attribute line numbers ---------------------------------------------

class Source {
 public:
  Source(std::string file, std::string text) : file_(std::move(file)), text_(std::move(text)) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\n') starts_.push_back(i + 1);
  }

  const std::string& file() const { return file_; }
  const std::string& text() const { return text_; }

  SourceRef ref(int line, const std::string& element) const { return {file_, line, element}; }

  /// Line of attribute `attr` of the element <element ...> that starts on elementLine; the
  /// element's line if not found (tinyxml2 gives element lines only).
  int attributeLine(int elementLine, const std::string& element, const std::string& attr) const {
    if (elementLine <= 0 || attr.empty() || elementLine > static_cast<int>(starts_.size()))
      return elementLine;
    const std::size_t begin = starts_[elementLine - 1];
    const std::size_t end =
        elementLine < static_cast<int>(starts_.size()) ? starts_[elementLine] : text_.size();
    const std::string open = "<" + element;
    std::size_t p = text_.find(open, begin);
    while (p != std::string::npos && p < end && !isBoundary(p + open.size()))
      p = text_.find(open, p + 1);
    if (p == std::string::npos || p >= end) return elementLine;
    int found = elementLine;
    forEachAttribute(p + open.size(), elementLine, false, [&](const std::string& name, int line) {
      if (name != attr) return false;
      found = line;
      return true;
    });
    return found;
  }

  /// Looks for an element whose start tag begins on or before `line` (and ends on or after
  /// it) naming one attribute twice; returns the line of the repeated attribute and sets
  /// *element and *attribute, or returns 0. tinyxml2 rejects such a tag as a generic attribute
  /// error, so this names the attribute.
  int duplicateAttribute(int line, std::string* element, std::string* attribute) const {
    if (line <= 0 || line > static_cast<int>(starts_.size())) return 0;
    const std::size_t end_of_line =
        line < static_cast<int>(starts_.size()) ? starts_[line] : text_.size();
    // The last '<' at or before the end of the error line opens the offending tag.
    std::size_t open = text_.rfind('<', end_of_line == 0 ? 0 : end_of_line - 1);
    while (open != std::string::npos) {
      std::size_t i = open + 1;
      std::size_t j = i;
      while (j < text_.size() && isNameChar(text_[j])) ++j;
      if (j > i) {
        *element = text_.substr(i, j - i);
        std::set<std::string> seen;
        int repeated = 0;
        forEachAttribute(j, lineOf(open), true, [&](const std::string& name, int l) {
          if (seen.insert(name).second) return false;
          *attribute = name;
          repeated = l;
          return true;
        });
        return repeated;
      }
      if (open == 0) break;
      open = text_.rfind('<', open - 1);
    }
    return 0;
  }

 private:
  /// Calls f(name, line) for each attribute name of the start tag from text position `pos`
  /// (on line `line`) until f returns true or the tag ends at '>' (or at '<' with
  /// `stop_at_open`); quoted values are skipped.
  template <class F>
  void forEachAttribute(std::size_t pos, int line, bool stop_at_open, F&& f) const {
    char quote = 0;
    for (std::size_t i = pos; i < text_.size(); ++i) {
      const char ch = text_[i];
      if (ch == '\n') ++line;
      if (quote) {
        if (ch == quote) quote = 0;
        continue;
      }
      if (ch == '"' || ch == '\'') {
        quote = ch;
        continue;
      }
      if (ch == '>' || (stop_at_open && ch == '<')) break;
      if (isNameChar(ch) && !isNameChar(text_[i - 1])) {
        std::size_t j = i;
        while (j < text_.size() && isNameChar(text_[j])) ++j;
        if (f(text_.substr(i, j - i), line)) return;
        i = j - 1;
      }
    }
  }

  int lineOf(std::size_t pos) const {
    return static_cast<int>(std::upper_bound(starts_.begin(), starts_.end(), pos) -
                            starts_.begin());
  }
  static bool isNameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' ||
           c == '.';
  }
  bool isBoundary(std::size_t i) const { return i >= text_.size() || !isNameChar(text_[i]); }

  std::string file_;
  std::string text_;
  std::vector<std::size_t> starts_;
};

// ---- reading one extension element through its schema ----------------------------------------

std::string rangeExpected(const Range& r, Quantity q) {
  std::string t = r.text;
  if (!t.empty() && (t[0] == '>' || t[0] == '<' || startsWith(t, "in "))) t = "a value " + t;
  if (q != Quantity::Dimensionless && r.text.find("deg") == std::string::npos)
    t += " (" + siUnit(q) + ")";
  return t;
}

class ElementReader {
 public:
  ElementReader(const Source& src, const tinyxml2::XMLElement* e, const ElementSpec& spec)
      : src_(src), e_(e), spec_(spec) {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      if (startsWith(name, "xmlns")) continue;
      if (!spec.find(name))
        fail(name, "unknown attribute " + quoted(name),
             quoted(nearestName(name, spec.attributeNames())) + " (the nearest valid name; " +
                 spec.name + " takes " + joinNames(spec.attributeNames()) + ")");
    }
  }

  SourceRef where() const { return src_.ref(e_->GetLineNum(), spec_.name); }
  const tinyxml2::XMLElement* element() const { return e_; }

  bool has(const std::string& name) const { return e_->Attribute(attrSpec(name).name.c_str()); }

  [[noreturn]] void fail(const std::string& attribute, const std::string& problem,
                         const std::string& expected) const {
    SourceRef r = where();
    r.line = src_.attributeLine(r.line, spec_.name, attribute);
    throw ModelError(r, attribute, problem, expected);
  }

  [[noreturn]] void missing(const std::string& name, const std::string& why = "") const {
    const AttributeSpec& a = attrSpec(name);
    std::string expected = name + "=\"...\": " + a.meaning;
    if (a.kind == AttrKind::Number || a.kind == AttrKind::NumberList) {
      if (a.quantity != Quantity::Dimensionless)
        expected += ", " + quantityName(a.quantity) + " in " + allowedUnitsText(a.quantity);
    } else if (a.kind == AttrKind::Choice) {
      expected += ", one of " + joinNames(a.choices);
    }
    if (!why.empty()) expected += " (" + why + ")";
    SourceRef r = where();
    throw ModelError(r, name, "missing required attribute " + quoted(name), expected);
  }

  /// A number in SI; the schema default if absent; `fallback` for a derived default.
  double number(const std::string& name, double fallback = std::nan("")) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Number);
    std::string text;
    if (!raw(a, &text)) {
      if (std::isnan(fallback))
        throw std::logic_error(spec_.name + " " + name + ": derived default not supplied");
      return fallback;
    }
    const ParsedValue v = parseQuantity(text, a.quantity);
    if (!v.ok) fail(name, v.problem, v.expected);
    if (!a.range.contains(v.value))
      fail(name, quoted(text) + " is out of range", rangeExpected(a.range, a.quantity));
    return v.value;
  }

  int integer(const std::string& name) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Integer);
    std::string text;
    if (!raw(a, &text)) throw std::logic_error(spec_.name + " " + name + ": no default");
    const ParsedValue v = parseInteger(text);
    if (!v.ok) fail(name, v.problem, v.expected);
    if (!a.range.contains(v.value))
      fail(name, quoted(text) + " is out of range", "a whole number " + a.range.text);
    return static_cast<int>(v.value);
  }

  std::string text(const std::string& name, const std::string& fallback = "") const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Text);
    const char* t = e_->Attribute(name.c_str());
    if (!t) {
      if (a.required) missing(name);
      return a.default_value.empty() ? fallback : a.default_value;
    }
    const std::string s = t;
    if (!isSafeName(s))
      fail(name,
           "name " + quoted(s) +
               " is empty or has other characters than letters, digits, "
               "'_', '-' and '.'",
           kNameExpected);
    return s;
  }

  std::string choice(const std::string& name) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Choice);
    const char* t = e_->Attribute(name.c_str());
    if (!t) {
      if (a.required) missing(name);
      return a.default_value;
    }
    const std::string s = t;
    for (const auto& c : a.choices)
      if (c == s) return s;
    fail(name, quoted(s) + " is not a valid value",
         "one of " + joinNames(a.choices) + " (nearest: " + nearestName(s, a.choices) + ")");
  }

  /// A dimensionless number written as "0.3" or as a percentage "30 %"; `fallback` when absent
  /// (a derived default).
  double fraction(const std::string& name, double fallback) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Number);
    std::string text;
    if (!raw(a, &text)) return fallback;
    std::string number = text;
    double scale = 1;
    const std::size_t pct = number.find_last_not_of(" \t");
    if (pct != std::string::npos && number[pct] == '%') {
      number.erase(pct);
      scale = 0.01;
    }
    const ParsedValue v = parseQuantity(number, Quantity::Dimensionless);
    if (!v.ok)
      fail(name, quoted(text) + " is not a number or a percentage",
           "a plain number or a number followed by %, e.g. 0.3 or 30 %");
    const double x = v.value * scale;
    if (!a.range.contains(x))
      fail(name, quoted(text) + " is out of range", rangeExpected(a.range, a.quantity));
    return x;
  }

  /// The list in SI, or empty if absent.
  std::vector<double> list(const std::string& name) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::NumberList);
    const char* t = e_->Attribute(name.c_str());
    if (!t) return {};
    const ParsedList v = parseQuantityList(t, a.quantity);
    if (!v.ok) fail(name, v.problem, v.expected);
    return v.values;
  }

 private:
  const AttributeSpec& attrSpec(const std::string& name) const {
    const AttributeSpec* a = spec_.find(name);
    if (!a) throw std::logic_error("schema of " + spec_.name + " has no attribute " + name);
    return *a;
  }
  const AttributeSpec& attrSpec(const std::string& name, AttrKind kind) const {
    const AttributeSpec& a = attrSpec(name);
    if (a.kind != kind) throw std::logic_error(spec_.name + " " + name + ": wrong kind");
    return a;
  }
  // Text to parse: the attribute, else the schema default; false if neither (derived default).
  bool raw(const AttributeSpec& a, std::string* text) const {
    if (const char* t = e_->Attribute(a.name.c_str())) {
      *text = t;
      return true;
    }
    if (a.required) missing(a.name);
    *text = a.default_value;
    return !a.default_value.empty();
  }

  const Source& src_;
  const tinyxml2::XMLElement* e_;
  const ElementSpec& spec_;
};

// ---- urdfdom with its console_bridge messages captured ---------------------------------------

class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& text,
                                        std::vector<std::string>* messages) {
  static std::mutex mutex;  // console_bridge's handler is global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    handler.messages.push_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  *messages = handler.messages;
  return model;
}

// ---- small vector helpers on urdfdom's types -------------------------------------------------

bool isIdentity(const urdf::Rotation& r) {
  return r.x == 0 && r.y == 0 && r.z == 0 && r.w == 1;
}

urdf::Vector3 rotate(const urdf::Rotation& r, const urdf::Vector3& v) {
  return isIdentity(r) ? v : r * v;
}

urdf::Rotation compose(const urdf::Rotation& a, const urdf::Rotation& b) {
  if (isIdentity(a)) return b;
  if (isIdentity(b)) return a;
  return a * b;
}

// ---- the loader ------------------------------------------------------------------------------

struct Found {
  const tinyxml2::XMLElement* element = nullptr;
  const ElementSpec* spec = nullptr;
};

class Loader {
 public:
  Loader(std::string file, std::string text, std::vector<std::string>* warnings)
      : src_(std::move(file), std::move(text)), warnings_(warnings) {}

  Model load() {
    parseXml();
    scanRobot();
    parseUrdfPart();
    Model m;
    m.name = robot_->Attribute("name") ? robot_->Attribute("name") : "";
    m.source_file = src_.file();
    for (const ElementSpec& e : modelSchema())
      if (e.isBound()) readBound(m, e);
    readDrive(m.drive, m.motor);
    readPlanetary(m.planetary);
    readStages(m);
    readDrum(m.drum);
    readCoal(m.coal);
    readShafts(m);
    readBodies(m);
    checkModel(
        m,
        [this](const SourceRef& w, const std::string& a) {
          return src_.attributeLine(w.line, w.element, a);
        },
        warnings_);
    checkUnusedLinks();
    return m;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& element, const std::string& attribute,
                         const std::string& problem, const std::string& expected) const {
    throw ModelError(src_.ref(src_.attributeLine(line, element, attribute), element), attribute,
                     problem, expected);
  }

  void warn(int line, const std::string& element, const std::string& attribute,
            const std::string& message) {
    if (warnings_)
      warnings_->push_back(formatWarning(
          src_.ref(src_.attributeLine(line, element, attribute), element), attribute, message));
  }

  void parseXml() {
    doc_.Parse(src_.text().c_str(), src_.text().size());
    if (doc_.Error()) {
      if (doc_.ErrorID() == tinyxml2::XML_ERROR_PARSING_ATTRIBUTE) {
        std::string element, attribute;
        const int line = src_.duplicateAttribute(doc_.ErrorLineNum(), &element, &attribute);
        if (line > 0)
          fail(line, element, attribute, "attribute " + quoted(attribute) + " given twice",
               "each attribute once per element");
      }
      std::string detail = doc_.ErrorStr() ? doc_.ErrorStr() : "";
      std::string element = "xml";
      const auto name_at = detail.find("name=");
      if (name_at != std::string::npos) element = detail.substr(name_at + 5);
      const auto colon = detail.find(": ");
      std::string rest = colon == std::string::npos ? "" : detail.substr(colon + 2);
      fail(doc_.ErrorLineNum(), element, "",
           std::string("malformed XML (") + doc_.ErrorName() + (rest.empty() ? "" : ": ") + rest +
               ")",
           "well-formed XML: every element closed, every attribute value quoted");
    }
    robot_ = doc_.RootElement();
    if (!robot_ || std::string(robot_->Name()) != "robot")
      fail(robot_ ? robot_->GetLineNum() : 1, robot_ ? robot_->Name() : "xml", "",
           "the root element is not <robot>", "a URDF file with <robot> as its root element");
    const char* ns = robot_->Attribute("xmlns:shearer");
    if (!ns)
      fail(robot_->GetLineNum(), "robot", "xmlns:shearer", "the shearer: namespace is not declared",
           std::string("xmlns:shearer=\"") + kShearerNamespace + "\" on <robot>");
    if (std::string(ns) != kShearerNamespace)
      fail(robot_->GetLineNum(), "robot", "xmlns:shearer",
           "the shearer: prefix is bound to " + quoted(ns), quoted(kShearerNamespace));
  }

  // Finds every extension element, checks its name and place, and records the URDF elements'
  // lines.
  void scanRobot() {
    static const std::set<std::string> urdf_tags = {"link", "joint", "material", "transmission",
                                                    "gazebo"};
    for (const tinyxml2::XMLAttribute* a = robot_->FirstAttribute(); a; a = a->Next())
      if (startsWith(a->Name(), kPrefix))
        fail(robot_->GetLineNum(), "robot", a->Name(),
             "attribute " + quoted(a->Name()) + " of the shearer: namespace on <robot>",
             "no shearer: attributes on URDF elements (the extension values go in the "
             "shearer: elements, models/README.md)");
    for (const auto* e = robot_->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      if (startsWith(name, kPrefix)) {
        const ElementSpec* spec = specFor(e, "robot");
        top_.push_back({e, spec});
        checkChildren(e, spec);
      } else {
        if ((name == "link" || name == "joint") && e->Attribute("name") &&
            !isSafeName(e->Attribute("name")))
          fail(e->GetLineNum(), name, "name",
               name + " name " + quoted(e->Attribute("name")) +
                   " is empty or has other characters than letters, digits, '_', '-' and '.'",
               kNameExpected);
        if (name == "link" && e->Attribute("name")) {
          const std::string link = e->Attribute("name");
          if (link_elements_.count(link))
            fail(e->GetLineNum(), "link", "name", "duplicate link " + quoted(link),
                 "a unique link name (first at line " +
                     std::to_string(link_elements_[link]->GetLineNum()) + ")");
          link_elements_[link] = e;
        }
        if (name == "joint") {
          const auto* child = e->FirstChildElement("child");
          if (child && child->Attribute("link")) joint_elements_[child->Attribute("link")] = e;
          if (e->Attribute("name")) {
            const std::string joint = e->Attribute("name");
            if (joint_names_.count(joint))
              fail(e->GetLineNum(), "joint", "name", "duplicate joint " + quoted(joint),
                   "a unique joint name (first at line " +
                       std::to_string(joint_names_[joint]->GetLineNum()) + ")");
            joint_names_[joint] = e;
          }
        }
        if (!urdf_tags.count(name))
          warn(e->GetLineNum(), name, "",
               "element <" + name + "> is neither URDF nor in the shearer: namespace; ignored");
        rejectNested(e);
        rejectNamespacedAttributes(e);
      }
    }
    rejectJointLoops();
  }

  // urdfdom links a joint whose child is its own parent, a link with two parent joints, or a
  // loop of joints, into a cycle of shared pointers that it never frees (fuzzing found the
  // leaks), and the model is not a tree anyway: reject them before urdfdom sees them.
  void rejectJointLoops() const {
    std::map<std::string, std::pair<std::string, const tinyxml2::XMLElement*>> parent_of;
    for (const auto* e = robot_->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint")) {
      const auto* pe = e->FirstChildElement("parent");
      const auto* ce = e->FirstChildElement("child");
      if (!pe || !ce || !pe->Attribute("link") || !ce->Attribute("link")) continue;
      const std::string parent = pe->Attribute("link"), child = ce->Attribute("link");
      if (parent == child)
        fail(ce->GetLineNum(), "child", "link",
             "joint " + quoted(e->Attribute("name") ? e->Attribute("name") : "") +
                 " connects link " + quoted(child) + " to itself",
             "a child link other than the parent link");
      const auto seen = parent_of.find(child);
      if (seen != parent_of.end()) {
        const char* first = seen->second.second->Attribute("name");
        fail(ce->GetLineNum(), "child", "link",
             "link " + quoted(child) + " is the child of joint " + quoted(first ? first : "") +
                 " (line " + std::to_string(seen->second.second->GetLineNum()) + ") and of joint " +
                 quoted(e->Attribute("name") ? e->Attribute("name") : ""),
             "one parent joint per link (a tree rooted at 'housing')");
      }
      parent_of.emplace(child, std::make_pair(parent, e));
    }
    for (const auto& kv : parent_of) {
      std::string link = kv.second.first;
      for (std::size_t n = 0; n <= parent_of.size(); ++n) {
        if (link == kv.first)
          fail(kv.second.second->GetLineNum(), "joint", "",
               "the joints make a loop through link " + quoted(kv.first),
               "a tree of joints rooted at 'housing' (mesh loops go in shearer: elements)");
        const auto up = parent_of.find(link);
        if (up == parent_of.end()) break;
        link = up->second.first;
      }
    }
  }

  const ElementSpec* specFor(const tinyxml2::XMLElement* e, const std::string& parent) {
    const std::string name = e->Name();
    const ElementSpec* spec = findElementSpec(name);
    if (!spec) {
      std::vector<std::string> names;
      for (const auto& s : modelSchema()) names.push_back(s.name);
      fail(e->GetLineNum(), name, "",
           "unknown element " + quoted(name) + " in the shearer: namespace",
           quoted(nearestName(name, names)) + " (the nearest valid name)");
    }
    if (spec->parent.find(parent) == std::string::npos)
      fail(e->GetLineNum(), name, "", "<" + name + "> is not allowed inside <" + parent + ">",
           "<" + name + "> inside " + spec->parent);
    return spec;
  }

  void checkChildren(const tinyxml2::XMLElement* e, const ElementSpec* spec) {
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (!startsWith(name, kPrefix))
        fail(c->GetLineNum(), name, "",
             "unexpected element <" + name + "> inside <" + spec->name + ">",
             spec->name == "shearer:planetary"
                 ? std::string("only <shearer:mesh> and <shearer:fault> children")
             : spec->name == "shearer:parallel_stage" ? std::string("only <shearer:mesh> children")
                                                      : std::string("no child elements"));
      specFor(c, spec->name);
      checkChildren(c, findElementSpec(name));
    }
  }

  // The shearer: namespace has no attributes on URDF elements: urdfdom would ignore one
  // silently, so a value the user meant to set would not be used.
  void rejectNamespacedAttributes(const tinyxml2::XMLElement* e) {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      if (startsWith(name, kPrefix))
        fail(e->GetLineNum(), e->Name(), name,
             "attribute " + quoted(name) + " of the shearer: namespace on a URDF element",
             "no shearer: attributes on URDF elements (the extension values go in the "
             "shearer: elements, models/README.md)");
    }
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      rejectNamespacedAttributes(c);
  }

  // A shearer: element anywhere inside a URDF element is misplaced.
  void rejectNested(const tinyxml2::XMLElement* e) {
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (startsWith(name, kPrefix))
        fail(c->GetLineNum(), name, "", "<" + name + "> is inside <" + e->Name() + ">",
             "extension elements as direct children of <robot> (shearer:mesh inside its stage)");
      rejectNested(c);
    }
  }

  void parseUrdfPart() {
    std::vector<std::string> messages;
    urdf_ = parseUrdf(src_.text(), &messages);
    if (urdf_) return;
    // Point at the first link or joint a message names, else at <robot>.
    int line = robot_->GetLineNum();
    std::string element = "robot";
    for (const auto& msg : messages) {
      bool found = false;
      for (std::size_t open = msg.find('['); open != std::string::npos;
           open = msg.find('[', open + 1)) {
        const std::size_t close = msg.find(']', open);
        if (close == std::string::npos) break;
        const std::string name = msg.substr(open + 1, close - open - 1);
        if (link_elements_.count(name)) {
          line = link_elements_[name]->GetLineNum();
          element = "link";
          found = true;
        } else if (joint_names_.count(name)) {
          line = joint_names_[name]->GetLineNum();
          element = "joint";
          found = true;
        }
        if (found) break;
      }
      if (found) break;
    }
    std::string all;
    for (const auto& msg : messages) all += (all.empty() ? "" : "; ") + msg;
    fail(line, element, "", "urdfdom rejected the URDF: " + (all.empty() ? "no reason given" : all),
         "a valid URDF tree rooted at link 'housing'");
  }

  // ---- single elements ----

  std::vector<const tinyxml2::XMLElement*> all(const std::string& name) const {
    std::vector<const tinyxml2::XMLElement*> v;
    for (const auto& f : top_)
      if (f.spec->name == name) v.push_back(f.element);
    return v;
  }

  ElementReader one(const std::string& name) const {
    const auto v = all(name);
    if (v.empty())
      fail(robot_->GetLineNum(), "robot", "", "missing <" + name + ">",
           "exactly one <" + name + "> element inside <robot>");
    if (v.size() > 1)
      fail(v[1]->GetLineNum(), name, "", "duplicate <" + name + ">",
           "exactly one <" + name + "> (the first is at line " +
               std::to_string(v[0]->GetLineNum()) + ")");
    return ElementReader(src_, v[0], *findElementSpec(name));
  }

  // A bound element (ElementSpec::isBound): every attribute read into its field.
  void readBound(Model& m, const ElementSpec& spec) const {
    const ElementReader r = one(spec.name);
    spec.set_where(m, r.where());
    for (const AttributeSpec& a : spec.attributes) {
      switch (a.kind) {
        case AttrKind::Number:
          a.field.set(m, r.number(a.name));
          break;
        case AttrKind::Integer:
          a.field.set(m, r.integer(a.name));
          break;
        case AttrKind::Text:
          a.field.set(m, r.text(a.name));
          break;
        case AttrKind::Choice:
          a.field.set(m, r.choice(a.name));
          break;
        case AttrKind::NumberList:
          a.field.set(m, r.list(a.name));
          break;
      }
    }
  }

  void readDrive(DriveParams& d, const MotorParams& mo) {
    const ElementReader r = one("shearer:drive");
    d.where = r.where();
    const std::string type = r.choice("type");
    const bool dtc = type == "dtc";
    for (const char* attr : {"flux_band", "torque_band", "Kp", "Ki", "torque_max"})
      if (dtc && !r.has(attr)) r.missing(attr, "required for type=\"dtc\"");
    if (type == "ideal" && !r.has("torque_max"))
      r.missing("torque_max", "required for type=\"ideal\"");
    // Every attribute is read, so the values kept for another type are checked too; the model
    // keeps the selected kind's.
    const double w_s = 2 * kPi * mo.f_rated;
    DtcDriveParams c;
    c.V_dc = r.number("V_dc", 3 * std::sqrt(2.0) / kPi * mo.V_rated);
    c.T_s = r.number("T_s");
    c.T_speed = r.number("speed_period");
    c.d_psi = r.number("flux_band", 0);
    c.d_T = r.number("torque_band", 0);
    c.psi_ref = r.number("flux_ref", std::sqrt(2.0 / 3.0) * mo.V_rated / w_s);
    c.w_base = r.number("base_speed", w_s / mo.p);
    c.Kp = r.number("Kp", 0);
    c.Ki = r.number("Ki", 0);
    c.T_max = r.number("torque_max", 0);
    c.ramp_max = r.number("ramp_max");
    c.true_flux = r.choice("flux_source") == "true";
    d.ideal.Kp = r.number("ideal_Kp");
    d.ideal.Ki = r.number("ideal_Ki");
    d.ideal.T_max = c.T_max;
    DolDriveParams g;
    g.V_line = r.number("dol_voltage", mo.V_rated);
    g.f_grid = r.number("dol_frequency", mo.f_rated);
    g.connection = r.choice("connection") == "delta" ? Connection::Delta : Connection::Star;
    g.t_on = r.number("switch_on");
    if (type == "ideal")
      d.kind = IdealDriveKind{};
    else if (dtc)
      d.kind = c;
    else
      d.kind = g;
  }

  static ToothBodyParams readToothBody(const ElementReader& r) {
    ToothBodyParams t;
    t.dedendum = r.number("dedendum");
    t.E = r.number("youngs_modulus");
    t.nu = r.number("poisson_ratio");
    return t;
  }

  MeshParams readMesh(const tinyxml2::XMLElement* e) const {
    const ElementReader r(src_, e, *findElementSpec("shearer:mesh"));
    MeshParams m;
    m.where = r.where();
    m.k_single = r.number("k_single");
    m.k_double = r.number("k_double");
    m.zeta = r.number("damping_ratio");
    m.e_a = r.number("profile_error");
    m.e_phase = r.number("profile_error_phase");
    m.backlash = r.number("backlash");
    m.shape =
        r.choice("shape") == "geometry" ? StiffnessShape::Geometry : StiffnessShape::Rectangular;
    return m;
  }

  ToothFaultParams readFault(const tinyxml2::XMLElement* e) const {
    const ElementReader r(src_, e, *findElementSpec("shearer:fault"));
    ToothFaultParams f;
    f.where = r.where();
    const std::string gear = r.choice("gear");
    f.gear = gear == "sun" ? FaultGear::Sun : gear == "ring" ? FaultGear::Ring : FaultGear::Planet;
    if (f.gear == FaultGear::Planet && !r.has("planet"))
      r.missing("planet", "required for gear=\"planet\"");
    f.planet = r.integer("planet");
    if (f.gear == FaultGear::Planet && f.planet < 1)
      r.fail("planet", "planet " + std::to_string(f.planet) + " of a planet tooth",
             "a planet number from 1");
    if (f.gear != FaultGear::Planet && r.has("planet"))
      r.fail("planet", "a planet number on a " + gear + " tooth",
             "no planet attribute unless gear=\"planet\"");
    f.tooth = r.integer("tooth");
    const std::string type = r.choice("type");
    f.type = type == "spall"     ? FaultType::Spall
             : type == "missing" ? FaultType::Missing
                                 : FaultType::RootCrack;
    if (f.type == FaultType::RootCrack && !r.has("crack_depth"))
      r.missing("crack_depth", "required for type=\"root_crack\"");
    for (const char* attr : {"spall_width", "spall_length"})
      if (f.type == FaultType::Spall && !r.has(attr))
        r.missing(attr, "required for type=\"spall\"");
    f.crack_depth = r.fraction("crack_depth", 0);
    f.crack_angle = r.number("crack_angle");
    f.crack_width_fraction = r.number("crack_width_fraction");
    f.crack_profile =
        r.choice("crack_profile") == "linear" ? CrackProfile::Linear : CrackProfile::Uniform;
    f.spall_width = r.number("spall_width", 0);
    f.spall_length = r.number("spall_length", 0);
    f.spall_position = r.number("spall_position");
    return f;
  }

  void readPlanetary(PlanetaryParams& p) {
    const ElementReader r = one("shearer:planetary");
    p.where = r.where();
    p.N = r.integer("planets");
    p.z_s = r.integer("sun_teeth");
    p.z_p = r.integer("planet_teeth");
    p.z_r = r.integer("ring_teeth");
    p.module = r.number("module");
    p.alpha = r.number("pressure_angle");
    p.face_width = r.number("face_width");
    p.addendum = r.number("addendum");
    p.teeth = readToothBody(r);
    p.r_bore_sun =
        r.number("sun_bore_radius", 0.5 * rootRadius(p.module, p.z_s, p.teeth.dedendum, false));
    p.r_bore_planet =
        r.number("planet_bore_radius", 0.5 * rootRadius(p.module, p.z_p, p.teeth.dedendum, false));
    p.r_rim_ring = r.number("ring_rim_radius",
                            rootRadius(p.module, p.z_r, p.teeth.dedendum, true) + 4 * p.module);
    p.planet_angles = r.has("planet_angles") ? r.list("planet_angles") : equallySpacedAngles(p.N);
    p.gamma_rs = r.number("ring_phase");
    p.sun.link = r.text("sun");
    p.planet.link = r.text("planet");
    p.carrier.link = r.text("carrier");
    p.ring.link = r.text("ring");
    p.k_r = r.number("ring_support_stiffness");
    p.c_r = r.number("ring_support_damping");

    const tinyxml2::XMLElement* meshes[2] = {nullptr, nullptr};
    const char* kinds[2] = {"sun_planet", "ring_planet"};
    for (const auto* c = r.element()->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "shearer:fault") {
        p.faults.push_back(readFault(c));
        continue;
      }
      const ElementReader mr(src_, c, *findElementSpec("shearer:mesh"));
      if (!mr.has("kind")) mr.missing("kind", "sun_planet or ring_planet inside shearer:planetary");
      const std::string kind = mr.choice("kind");
      const int i = kind == "sun_planet" ? 0 : kind == "ring_planet" ? 1 : -1;
      if (i < 0)
        mr.fail("kind", "kind " + quoted(kind) + " inside <shearer:planetary>",
                "sun_planet or ring_planet");
      if (meshes[i])
        mr.fail("kind", "duplicate " + kind + " mesh",
                "one " + kind + " mesh (the first is at line " +
                    std::to_string(meshes[i]->GetLineNum()) + ")");
      meshes[i] = c;
    }
    for (int i = 0; i < 2; ++i)
      if (!meshes[i])
        r.fail("", std::string("missing <shearer:mesh kind=\"") + kinds[i] + "\">",
               "one sun_planet and one ring_planet mesh inside <shearer:planetary>");
    p.sun_planet = readMesh(meshes[0]);
    p.ring_planet = readMesh(meshes[1]);
  }

  void readStages(Model& m) {
    std::map<std::string, int> names;
    for (const auto* e : all("shearer:parallel_stage")) {
      const ElementReader r(src_, e, *findElementSpec("shearer:parallel_stage"));
      SpurStageParams s;
      s.where = r.where();
      s.name = r.text("name");
      if (names.count(s.name))
        r.fail("name", "duplicate stage name " + quoted(s.name),
               "a unique name (the first is at line " + std::to_string(names[s.name]) + ")");
      names[s.name] = e->GetLineNum();
      s.driver = r.text("driver");
      s.driven = r.text("driven");
      s.z_1 = r.integer("driver_teeth");
      s.z_2 = r.integer("driven_teeth");
      s.module = r.number("module");
      s.alpha = r.number("pressure_angle");
      s.face_width = r.number("face_width");
      s.addendum = r.number("addendum");
      s.teeth = readToothBody(r);
      s.r_bore_1 = r.number("driver_bore_radius",
                            0.5 * rootRadius(s.module, s.z_1, s.teeth.dedendum, false));
      s.r_bore_2 = r.number("driven_bore_radius",
                            0.5 * rootRadius(s.module, s.z_2, s.teeth.dedendum, false));
      s.phase = r.number("phase");
      const tinyxml2::XMLElement* mesh = nullptr;
      for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        const ElementReader mr(src_, c, *findElementSpec("shearer:mesh"));
        const std::string kind = mr.has("kind") ? mr.choice("kind") : "external";
        if (kind != "external")
          mr.fail("kind", "kind " + quoted(kind) + " inside <shearer:parallel_stage>",
                  "external (or no kind)");
        if (mesh)
          mr.fail("", "a second <shearer:mesh> in stage " + quoted(s.name),
                  "one mesh per stage (the first is at line " + std::to_string(mesh->GetLineNum()) +
                      ")");
        mesh = c;
      }
      if (!mesh)
        r.fail("", "stage " + quoted(s.name) + " has no <shearer:mesh>",
               "one <shearer:mesh> inside <shearer:parallel_stage>");
      s.mesh = readMesh(mesh);
      m.stages.push_back(s);
    }
  }

  void readShafts(Model& m) {
    std::optional<ElementReader> readers[2];
    for (const auto* e : all("shearer:shaft")) {
      ElementReader r(src_, e, *findElementSpec("shearer:shaft"));
      const int i = r.choice("name") == "input" ? 0 : 1;
      if (readers[i])
        r.fail("name", "duplicate shaft " + quoted(r.choice("name")),
               "one input and one output shaft (the first is at line " +
                   std::to_string(readers[i]->element()->GetLineNum()) + ")");
      readers[i].emplace(r);
    }
    const char* names[2] = {"input", "output"};
    for (int i = 0; i < 2; ++i)
      if (!readers[i])
        fail(robot_->GetLineNum(), "robot", "",
             std::string("missing <shearer:shaft name=\"") + names[i] + "\">",
             "one input and one output <shearer:shaft>");
    const std::string in_from = m.stages.empty() ? m.motor.body.link : m.stages.back().driven;
    readShaft(*readers[0], in_from, m.planetary.sun.link, m.input_shaft);
    readShaft(*readers[1], m.planetary.carrier.link, m.drum.body.link, m.output_shaft);
  }

  void readShaft(const ElementReader& r, const std::string& from, const std::string& to,
                 ShaftParams& s) {
    s.where = r.where();
    s.from = r.text("from", from);
    s.to = r.text("to", to);
    s.ratio = r.number("ratio");
    s.k = r.number("stiffness");
    s.c = r.number("damping");
  }

  void readDrum(DrumParams& d) {
    const ElementReader r = one("shearer:drum");
    d.where = r.where();
    d.body.link = r.text("link");
    d.D = r.number("diameter");
    d.N_l = r.integer("lines");
    d.m_l = r.integer("picks_per_line");
    d.alpha_a = r.number("attack_angle");
    d.psi = r.number("friction_angle");
    d.position = r.choice("position") == "rear" ? DrumPosition::Rear : DrumPosition::Front;
    if (d.position == DrumPosition::Rear && !r.has("seam_height"))
      r.missing("seam_height", "required for position=\"rear\"");
    d.H = r.number("seam_height");
    d.chip_depth = r.choice("chip_depth") == "quasi_static" ? ChipDepthMode::QuasiStatic
                                                            : ChipDepthMode::Delayed;
    d.kappa = r.number("fluctuation");
    d.fluct_bandwidth = r.number("fluctuation_bandwidth");
    const std::string law = r.choice("cutting_law");
    d.cutting_law = law == "evans"   ? DrumCuttingLaw::Evans
                    : law == "power" ? DrumCuttingLaw::Power
                                     : DrumCuttingLaw::Goktan;
    d.tip_angle = r.number("tip_angle");
    d.power_exponent = r.number("power_exponent");
    d.power_ref_depth = r.number("power_reference_depth");
    d.load = r.choice("load") == "picks" ? DrumLoadForm::Picks : DrumLoadForm::Mean;
    d.lacing = r.number("lacing", kTwoPi / (static_cast<double>(d.N_l) * d.m_l));
    d.pick_strength_variation = r.number("pick_strength_variation");
  }

  void readCoal(CoalParams& c) {
    const ElementReader r = one("shearer:coal");
    c.where = r.where();
    c.sigma_t_hard = r.number("sigma_t_hard");
    c.sigma_t_soft = r.number("sigma_t_soft");
    c.sigma_c_hard = r.number("sigma_c_hard");
    c.sigma_c_soft = r.number("sigma_c_soft");
  }

  // ---- bodies from the URDF ----

  std::vector<std::string> linkNames() const {
    std::vector<std::string> links;
    for (const auto& kv : urdf_->links_) links.push_back(kv.first);
    return links;
  }

  // A URDF inertia tensor that no body can have is a typo, even where only izz enters the
  // dynamics: every moment of inertia > 0, and the principal moments obey the triangle
  // inequality I1 + I2 >= I3.
  void checkInertiaTensor(const urdf::Inertial& in, int line, const std::string& link) const {
    const std::pair<const char*, double> diagonal[] = {
        {"ixx", in.ixx}, {"iyy", in.iyy}, {"izz", in.izz}};
    for (const auto& [name, v] : diagonal)
      if (!(std::isfinite(v) && v > 0))
        fail(line, "inertia", name,
             std::string(name) + " = " + formatNumber(v) + " kg m^2 of link " + quoted(link) +
                 " is not a moment of inertia",
             "a finite value > 0 (kg m^2)");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    // The diagonal element standing for the largest principal moment, for the message.
    const char* largest = in.ixx >= in.iyy && in.ixx >= in.izz ? "ixx"
                          : in.iyy >= in.izz                   ? "iyy"
                                                               : "izz";
    if (!(p[0] > 0))
      fail(line, "inertia", largest,
           "the inertia tensor of link " + quoted(link) + " has a principal moment " +
               formatNumber(p[0]) + " kg m^2 (the products of inertia are too large)",
           "a positive definite tensor (all principal moments > 0)");
    if (p[0] + p[1] < p[2] * (1.0 - kTriangleRel))
      fail(line, "inertia", largest,
           "principal moments " + formatNumber(p[0]) + ", " + formatNumber(p[1]) + ", " +
               formatNumber(p[2]) + " kg m^2 of link " + quoted(link) +
               " break the triangle inequality (" + formatNumber(p[0]) + " + " +
               formatNumber(p[1]) + " < " + formatNumber(p[2]) + ")",
           "I1 + I2 >= I3 for the principal moments (a thin disc has ixx = iyy = izz / 2)");
  }

  int childLine(const tinyxml2::XMLElement* e, const char* child) const {
    const auto* c = e ? e->FirstChildElement(child) : nullptr;
    return c ? c->GetLineNum() : (e ? e->GetLineNum() : robot_->GetLineNum());
  }

  // Reads link `link` named by attribute `attribute` of the element at `named`, attached by a
  // continuous joint with axis +z to `parent`.
  BodyParams readBody(const std::string& link, const SourceRef& named, const std::string& attribute,
                      const std::string& parent) {
    const urdf::LinkConstSharedPtr l = urdf_->getLink(link);
    if (!l)
      fail(named.line, named.element, attribute, "link " + quoted(link) + " is not in the URDF",
           "a URDF link (nearest: " + quoted(nearestName(link, linkNames())) + ")");
    used_.insert(link);
    const auto found = link_elements_.find(link);
    if (found == link_elements_.end())
      fail(named.line, named.element, attribute,
           "link " + quoted(link) +
               " is in urdfdom's reading of the URDF but not a <link> "
               "element of <robot>",
           "a <link name=\"" + link + "\"> directly inside <robot>");
    const tinyxml2::XMLElement* le = found->second;
    const int link_line = le->GetLineNum();
    if (link == "housing")
      fail(named.line, named.element, attribute, "the housing cannot be a moving body",
           "a link attached to the housing by a continuous joint");
    if (!l->inertial)
      fail(link_line, "link", "", "link " + quoted(link) + " has no <inertial>",
           "<inertial> with <mass> and <inertia> (izz is the polar inertia J)");
    const tinyxml2::XMLElement* ie = le->FirstChildElement("inertial");
    const urdf::Inertial& in = *l->inertial;
    if (!(std::isfinite(in.mass) && in.mass > 0))
      fail(childLine(ie, "mass"), "mass", "value",
           "mass " + formatNumber(in.mass) + " kg of link " + quoted(link),
           "a finite mass > 0 (kg)");
    checkInertiaTensor(in, childLine(ie, "inertia"), link);
    double J = in.izz;
    const urdf::Pose& o = in.origin;
    if (!isIdentity(o.rotation) || o.position.x != 0 || o.position.y != 0) {
      // Inertia about the link's z axis: rotate the tensor, then the parallel-axis term.
      const urdf::Vector3 ez = rotate(o.rotation.GetInverse(), urdf::Vector3(0, 0, 1));
      const double I[3][3] = {
          {in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}};
      const double e[3] = {ez.x, ez.y, ez.z};
      J = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J += e[i] * I[i][j] * e[j];
      J += in.mass * (o.position.x * o.position.x + o.position.y * o.position.y);
    }
    if (!(std::isfinite(J) && J > 0))
      fail(childLine(ie, "inertia"), "inertia", "izz",
           "polar inertia " + formatNumber(J) + " kg m^2 of link " + quoted(link),
           "a finite izz > 0 (kg m^2, the inertia about the rotation axis)");
    if (!(J >= kMinPolarInertia))
      fail(childLine(ie, "inertia"), "inertia", "izz",
           "polar inertia " + formatNumber(J) + " kg m^2 of link " + quoted(link) +
               " is smaller than any body's",
           "at least " + formatNumber(kMinPolarInertia) +
               " kg m^2 (a steel disc 1 mm across and 1 mm thick)");

    const urdf::JointConstSharedPtr j = l->parent_joint;
    const tinyxml2::XMLElement* je =
        joint_elements_.count(link) ? joint_elements_.at(link) : nullptr;
    const int joint_line = je ? je->GetLineNum() : link_line;
    if (!j)
      fail(link_line, "link", "", "link " + quoted(link) + " has no parent joint",
           "a continuous joint to " + quoted(parent));
    if (j->type != urdf::Joint::CONTINUOUS)
      fail(joint_line, "joint", "type", "joint " + quoted(j->name) + " is not continuous",
           "type=\"continuous\" (unlimited rotation about z)");
    if (j->parent_link_name != parent)
      fail(childLine(je, "parent"), "parent", "link",
           "the parent of " + quoted(link) + " is " + quoted(j->parent_link_name),
           "parent link " + quoted(parent));

    urdf::Rotation R = j->parent_to_joint_origin_transform.rotation;
    urdf::Vector3 pos = j->parent_to_joint_origin_transform.position;
    if (parent != "housing") {
      const urdf::JointConstSharedPtr pj = urdf_->getLink(parent)->parent_joint;
      if (pj) {
        const urdf::Pose& pp = pj->parent_to_joint_origin_transform;
        const urdf::Vector3 d = rotate(pp.rotation, pos);
        pos = urdf::Vector3(pp.position.x + d.x, pp.position.y + d.y, pp.position.z + d.z);
        R = compose(pp.rotation, R);
      }
    }
    const urdf::Vector3 axis = rotate(R, j->axis);
    if (std::fabs(axis.x) > kAxisTol || std::fabs(axis.y) > kAxisTol ||
        std::fabs(axis.z - 1) > kAxisTol)
      fail(childLine(je, "axis"), "axis", "xyz",
           "joint " + quoted(j->name) + " turns about (" + shortNumber(axis.x) + ", " +
               shortNumber(axis.y) + ", " + shortNumber(axis.z) +
               ") in the housing frame (its axis turned by the joint origins' rpy)",
           "xyz=\"0 0 1\" and no tilt: every body turns about +z (an <axis> element is "
           "required; URDF's default axis is x)");

    BodyParams b;
    b.link = link;
    b.mass = in.mass;
    b.J = J;
    b.x = pos.x;
    b.y = pos.y;
    b.where = src_.ref(link_line, "link");
    return b;
  }

  void readBodies(Model& m) {
    if (!urdf_->getRoot() || urdf_->getRoot()->name != "housing") {
      const std::string root = urdf_->getRoot() ? urdf_->getRoot()->name : "";
      fail(link_elements_.count(root) ? link_elements_[root]->GetLineNum() : robot_->GetLineNum(),
           "link", "name", "the root link is " + quoted(root), "the root link 'housing'");
    }
    PlanetaryParams& p = m.planetary;
    m.motor.body = readBody(m.motor.body.link, m.motor.where, "link", "housing");
    for (const auto& s : m.stages)
      for (const auto* l : {&s.driver, &s.driven})
        if (*l != m.motor.body.link && !hasShaft(m, *l))
          m.shafts.push_back(
              readBody(*l, s.where, l == &s.driver ? "driver" : "driven", "housing"));
    p.sun = readBody(p.sun.link, p.where, "sun", "housing");
    p.carrier = readBody(p.carrier.link, p.where, "carrier", "housing");
    p.planet = readBody(p.planet.link, p.where, "planet", p.carrier.link);
    p.ring = readBody(p.ring.link, p.where, "ring", "housing");
    m.drum.body = readBody(m.drum.body.link, m.drum.where, "link", "housing");
    for (const auto* s : {&m.input_shaft, &m.output_shaft})
      for (const auto* l : {&s->from, &s->to})
        if (!urdf_->getLink(*l))
          fail(s->where.line, s->where.element, l == &s->from ? "from" : "to",
               "link " + quoted(*l) + " is not in the URDF",
               "a link of the drive train (nearest: " + quoted(nearestName(*l, linkNames())) + ")");
  }

  static bool hasShaft(const Model& m, const std::string& link) {
    for (const auto& b : m.shafts)
      if (b.link == link) return true;
    return false;
  }

  // Every moving link must be a body of the train; fixed links are for display only.
  void checkUnusedLinks() {
    for (const auto& kv : urdf_->links_) {
      const std::string& name = kv.first;
      if (name == "housing" || used_.count(name)) continue;
      const urdf::LinkSharedPtr& l = kv.second;
      const int line = link_elements_.count(name) ? link_elements_[name]->GetLineNum() : 0;
      if (l->parent_joint && l->parent_joint->type == urdf::Joint::FIXED) {
        if (l->inertial && l->inertial->mass > 0)
          warn(line, "link", "",
               "link " + quoted(name) + " is fixed to " +
                   quoted(l->parent_joint->parent_link_name) + "; its inertia is ignored");
        continue;
      }
      const bool on_carrier = l->parent_joint && l->parent_joint->parent_link_name == "carrier";
      fail(line, "link", "name", "link " + quoted(name) + " moves but no shearer element uses it",
           on_carrier ? "one planet link only: the template, whose count comes from "
                        "<shearer:planetary planets>"
                      : "a link named by a shearer element, or a fixed joint");
    }
  }

  Source src_;
  std::vector<std::string>* warnings_;
  tinyxml2::XMLDocument doc_;
  const tinyxml2::XMLElement* robot_ = nullptr;
  std::vector<Found> top_;
  std::map<std::string, const tinyxml2::XMLElement*> link_elements_;
  std::map<std::string, const tinyxml2::XMLElement*> joint_elements_;  // by child link
  std::map<std::string, const tinyxml2::XMLElement*> joint_names_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::set<std::string> used_;
};

// ---- the writer ------------------------------------------------------------------------------

// Writes one element's attributes in schema order; every schema attribute must be set.
class ElementWriter {
 public:
  ElementWriter(const std::string& element) : spec_(*findElementSpec(element)) {}

  ElementWriter& number(const std::string& name, double v) {
    return set(name, formatSI(v, spec(name).quantity));
  }
  ElementWriter& integer(const std::string& name, int v) { return set(name, std::to_string(v)); }
  ElementWriter& text(const std::string& name, const std::string& v) { return set(name, v); }
  /// Leaves an optional attribute out: it does not apply to what is written.
  ElementWriter& omit(const std::string& name) {
    if (spec(name).required)
      throw std::logic_error("writeModel: " + spec_.name + " " + name + " is required");
    omitted_.insert(name);
    return *this;
  }
  ElementWriter& list(const std::string& name, const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : " ") + formatNumber(x);
    return set(name, s + " " + siUnit(spec(name).quantity));
  }

  /// The element as text, attributes one per line; children (already indented) inside.
  std::string str(const std::string& indent, const std::string& children = "") const {
    std::string s = indent + "<" + spec_.name;
    for (const auto& a : spec_.attributes) {
      if (omitted_.count(a.name)) continue;
      const auto it = values_.find(a.name);
      if (it == values_.end())
        throw std::logic_error("writeModel: " + spec_.name + " " + a.name + " not written");
      s += "\n" + indent + "    " + a.name + "=\"" + xmlEscape(it->second) + "\"";
    }
    if (children.empty()) return s + "/>\n";
    return s + ">\n" + children + indent + "</" + spec_.name + ">\n";
  }

 private:
  const AttributeSpec& spec(const std::string& name) const {
    const AttributeSpec* a = spec_.find(name);
    if (!a) throw std::logic_error("writeModel: " + spec_.name + " has no " + name);
    return *a;
  }
  ElementWriter& set(const std::string& name, const std::string& v) {
    spec(name);
    values_[name] = v;
    return *this;
  }
  const ElementSpec& spec_;
  std::map<std::string, std::string> values_;
  std::set<std::string> omitted_;
};

// A bound element (ElementSpec::isBound): every attribute from its field.
ElementWriter boundElement(const Model& m, const ElementSpec& spec) {
  ElementWriter w(spec.name);
  for (const AttributeSpec& a : spec.attributes) {
    const AttrValue v = a.field.get(m);
    switch (a.kind) {
      case AttrKind::Number:
        w.number(a.name, std::get<double>(v));
        break;
      case AttrKind::Integer:
        w.integer(a.name, std::get<int>(v));
        break;
      case AttrKind::Text:
      case AttrKind::Choice:
        w.text(a.name, std::get<std::string>(v));
        break;
      case AttrKind::NumberList:
        w.list(a.name, std::get<std::vector<double>>(v));
        break;
    }
  }
  return w;
}

// The drive element: its type, the selected kind's attributes, and the ideal source's gains.
ElementWriter driveElement(const DriveParams& d) {
  ElementWriter w("shearer:drive");
  const char* const dtc_only[] = {"V_dc",        "T_s",      "speed_period", "flux_band",
                                  "torque_band", "flux_ref", "base_speed",   "Kp",
                                  "Ki",          "ramp_max", "flux_source"};
  const char* const dol_only[] = {"dol_voltage", "dol_frequency", "connection", "switch_on"};
  w.text("type", d.dtc()   ? "dtc"
                 : d.dol() ? "dol"
                           : "ideal")
      .number("ideal_Kp", d.ideal.Kp)
      .number("ideal_Ki", d.ideal.Ki);
  if (const DtcDriveParams* c = d.dtc())
    w.number("V_dc", c->V_dc)
        .number("T_s", c->T_s)
        .number("speed_period", c->T_speed)
        .number("flux_band", c->d_psi)
        .number("torque_band", c->d_T)
        .number("flux_ref", c->psi_ref)
        .number("base_speed", c->w_base)
        .number("Kp", c->Kp)
        .number("Ki", c->Ki)
        .number("torque_max", c->T_max)
        .number("ramp_max", c->ramp_max)
        .text("flux_source", c->true_flux ? "true" : "estimator");
  else
    for (const char* a : dtc_only) w.omit(a);
  if (const DolDriveParams* g = d.dol())
    w.number("dol_voltage", g->V_line)
        .number("dol_frequency", g->f_grid)
        .text("connection", g->connection == Connection::Delta ? "delta" : "star")
        .number("switch_on", g->t_on);
  else
    for (const char* a : dol_only) w.omit(a);
  if (!d.dtc()) w.number("torque_max", d.ideal.T_max);
  return w;
}

std::string writeMesh(const MeshParams& m, const std::string& kind, const std::string& indent) {
  ElementWriter w("shearer:mesh");
  w.text("kind", kind)
      .number("k_single", m.k_single)
      .number("k_double", m.k_double)
      .number("damping_ratio", m.zeta)
      .number("profile_error", m.e_a)
      .number("profile_error_phase", m.e_phase)
      .number("backlash", m.backlash)
      .text("shape", m.shape == StiffnessShape::Geometry ? "geometry" : "rectangular");
  return w.str(indent);
}

// One fault; the attributes of the other types are left out.
std::string writeFault(const ToothFaultParams& f, const std::string& indent) {
  ElementWriter w("shearer:fault");
  w.text("gear", f.gear == FaultGear::Sun    ? "sun"
                 : f.gear == FaultGear::Ring ? "ring"
                                             : "planet")
      .integer("tooth", f.tooth)
      .text("type", f.type == FaultType::Spall     ? "spall"
                    : f.type == FaultType::Missing ? "missing"
                                                   : "root_crack");
  if (f.gear == FaultGear::Planet)
    w.integer("planet", f.planet);
  else
    w.omit("planet");
  const char* const crack[] = {"crack_depth", "crack_angle", "crack_width_fraction",
                               "crack_profile"};
  const char* const spall[] = {"spall_width", "spall_length", "spall_position"};
  if (f.type == FaultType::RootCrack)
    w.number("crack_depth", f.crack_depth)
        .number("crack_angle", f.crack_angle)
        .number("crack_width_fraction", f.crack_width_fraction)
        .text("crack_profile", f.crack_profile == CrackProfile::Linear ? "linear" : "uniform");
  else
    for (const char* a : crack) w.omit(a);
  if (f.type == FaultType::Spall)
    w.number("spall_width", f.spall_width)
        .number("spall_length", f.spall_length)
        .number("spall_position", f.spall_position);
  else
    for (const char* a : spall) w.omit(a);
  return w.str(indent);
}

// Offset d with parent + d == child exactly, so a written child position reads back the same.
double exactOffset(double parent, double child) {
  double d = child - parent;
  for (int i = 0; i < 8 && parent + d != child; ++i)
    d = std::nextafter(d, parent + d < child ? HUGE_VAL : -HUGE_VAL);
  return d;
}

std::string writeLink(const BodyParams& b) {
  const std::string I = formatNumber(b.J), half = formatNumber(0.5 * b.J);
  return "  <link name=\"" + b.link + "\">\n    <inertial>\n      <mass value=\"" +
         formatNumber(b.mass) + "\"/>\n      <inertia ixx=\"" + half +
         "\" ixy=\"0\" ixz=\"0\" iyy=\"" + half + "\" iyz=\"0\" izz=\"" + I +
         "\"/>\n    </inertial>\n  </link>\n";
}

std::string writeJoint(const std::string& parent, const std::string& child, double x, double y) {
  return "  <joint name=\"" + child + "_joint\" type=\"continuous\">\n    <parent link=\"" +
         parent + "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"" +
         formatNumber(x) + " " + formatNumber(y) + " 0\" rpy=\"0 0 0\"/>\n" +
         "    <axis xyz=\"0 0 1\"/>\n  </joint>\n";
}

bool same(const BodyParams& a, const BodyParams& b) {
  return a.link == b.link && a.mass == b.mass && a.J == b.J && a.x == b.x && a.y == b.y;
}

bool same(const MeshParams& a, const MeshParams& b) {
  return a.k_single == b.k_single && a.k_double == b.k_double && a.zeta == b.zeta &&
         a.e_a == b.e_a && a.e_phase == b.e_phase && a.backlash == b.backlash && a.shape == b.shape;
}

bool same(const ToothFaultParams& a, const ToothFaultParams& b) {
  return a.gear == b.gear && a.planet == b.planet && a.tooth == b.tooth && a.type == b.type &&
         a.crack_depth == b.crack_depth && a.crack_angle == b.crack_angle &&
         a.crack_width_fraction == b.crack_width_fraction && a.crack_profile == b.crack_profile &&
         a.spall_width == b.spall_width && a.spall_length == b.spall_length &&
         a.spall_position == b.spall_position;
}

bool same(const ToothBodyParams& a, const ToothBodyParams& b) {
  return a.dedendum == b.dedendum && a.E == b.E && a.nu == b.nu;
}

bool same(const ShaftParams& a, const ShaftParams& b) {
  return a.from == b.from && a.to == b.to && a.ratio == b.ratio && a.k == b.k && a.c == b.c;
}

bool same(const SpurStageParams& a, const SpurStageParams& b) {
  return a.name == b.name && a.driver == b.driver && a.driven == b.driven && a.z_1 == b.z_1 &&
         a.z_2 == b.z_2 && a.module == b.module && a.alpha == b.alpha &&
         a.face_width == b.face_width && a.addendum == b.addendum && same(a.teeth, b.teeth) &&
         a.r_bore_1 == b.r_bore_1 && a.r_bore_2 == b.r_bore_2 && a.phase == b.phase &&
         same(a.mesh, b.mesh);
}

bool same(const DtcDriveParams& a, const DtcDriveParams& b) {
  return a.V_dc == b.V_dc && a.T_s == b.T_s && a.T_speed == b.T_speed && a.d_psi == b.d_psi &&
         a.d_T == b.d_T && a.psi_ref == b.psi_ref && a.w_base == b.w_base && a.Kp == b.Kp &&
         a.Ki == b.Ki && a.T_max == b.T_max && a.ramp_max == b.ramp_max &&
         a.true_flux == b.true_flux;
}

bool same(const DolDriveParams& a, const DolDriveParams& b) {
  return a.V_line == b.V_line && a.f_grid == b.f_grid && a.connection == b.connection &&
         a.t_on == b.t_on;
}

bool same(const IdealDriveKind&, const IdealDriveKind&) {
  return true;
}

bool same(const DriveParams& a, const DriveParams& b) {
  if (a.kind.index() != b.kind.index()) return false;
  const bool kind = std::visit(
      [&](const auto& x) { return same(x, std::get<std::decay_t<decltype(x)>>(b.kind)); }, a.kind);
  return kind && a.ideal.Kp == b.ideal.Kp && a.ideal.Ki == b.ideal.Ki &&
         a.ideal.T_max == b.ideal.T_max;
}

template <typename T>
bool sameList(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

}  // namespace

ModelError::ModelError(SourceRef where_, std::string attribute_, std::string problem_,
                       std::string expected_)
    : std::runtime_error(whatText(where_, attribute_, problem_, expected_)),
      where(std::move(where_)),
      attribute(std::move(attribute_)),
      problem(std::move(problem_)),
      expected(std::move(expected_)) {}

Model loadModel(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ModelError({path, 0, "robot"}, "", "cannot open the model file",
                     "a readable model file (see models/README.md)");
  std::ostringstream text;
  text << in.rdbuf();
  return loadModelFromString(text.str(), path, warnings);
}

Model loadModelFromString(const std::string& xml, const std::string& name,
                          std::vector<std::string>* warnings) {
  return Loader(name, xml, warnings).load();
}

std::string writeModel(const Model& m) {
  const PlanetaryParams& p = m.planetary;
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << "<!-- Resolved model written by shearer-sim " << SHEARER_VERSION << ": every default\n"
    << "     filled in, every value in SI units. URDF inertias: izz is the polar inertia J\n"
    << "     the simulator uses; ixx = iyy = izz / 2 (thin disc) are informative. -->\n"
    << "<robot name=\"" << xmlEscape(m.name) << "\" xmlns:shearer=\"" << kShearerNamespace
    << "\">\n"
    << "  <link name=\"housing\"/>\n";
  std::vector<const BodyParams*> ground = {&m.motor.body};
  for (const auto& b : m.shafts) ground.push_back(&b);
  for (const BodyParams* b : {&p.sun, &p.carrier, &p.ring, &m.drum.body}) ground.push_back(b);
  for (const BodyParams* b : ground)
    o << writeLink(*b) << writeJoint("housing", b->link, b->x, b->y);
  o << writeLink(p.planet)
    << writeJoint(p.carrier.link, p.planet.link, exactOffset(p.carrier.x, p.planet.x),
                  exactOffset(p.carrier.y, p.planet.y));

  const std::string in1 = "  ", in2 = "    ";
  for (const ElementSpec& e : modelSchema())
    if (e.isBound()) o << boundElement(m, e).str(in1);
  o << driveElement(m.drive).str(in1);
  for (const auto& s : m.stages)
    o << ElementWriter("shearer:parallel_stage")
             .text("name", s.name)
             .text("driver", s.driver)
             .text("driven", s.driven)
             .integer("driver_teeth", s.z_1)
             .integer("driven_teeth", s.z_2)
             .number("module", s.module)
             .number("pressure_angle", s.alpha)
             .number("face_width", s.face_width)
             .number("addendum", s.addendum)
             .number("dedendum", s.teeth.dedendum)
             .number("youngs_modulus", s.teeth.E)
             .number("poisson_ratio", s.teeth.nu)
             .number("driver_bore_radius", s.r_bore_1)
             .number("driven_bore_radius", s.r_bore_2)
             .number("phase", s.phase)
             .str(in1, writeMesh(s.mesh, "external", in2));
  const std::pair<const char*, const ShaftParams*> shafts[] = {{"input", &m.input_shaft},
                                                               {"output", &m.output_shaft}};
  for (const auto& [name, s] : shafts)
    o << ElementWriter("shearer:shaft")
             .text("name", name)
             .text("from", s->from)
             .text("to", s->to)
             .number("ratio", s->ratio)
             .number("stiffness", s->k)
             .number("damping", s->c)
             .str(in1);
  std::string faults;
  for (const ToothFaultParams& f : p.faults) faults += writeFault(f, in2);
  o << ElementWriter("shearer:planetary")
           .integer("planets", p.N)
           .integer("sun_teeth", p.z_s)
           .integer("planet_teeth", p.z_p)
           .integer("ring_teeth", p.z_r)
           .number("module", p.module)
           .number("pressure_angle", p.alpha)
           .number("face_width", p.face_width)
           .number("addendum", p.addendum)
           .number("dedendum", p.teeth.dedendum)
           .number("youngs_modulus", p.teeth.E)
           .number("poisson_ratio", p.teeth.nu)
           .number("sun_bore_radius", p.r_bore_sun)
           .number("planet_bore_radius", p.r_bore_planet)
           .number("ring_rim_radius", p.r_rim_ring)
           .list("planet_angles", p.planet_angles)
           .number("ring_phase", p.gamma_rs)
           .text("sun", p.sun.link)
           .text("planet", p.planet.link)
           .text("carrier", p.carrier.link)
           .text("ring", p.ring.link)
           .number("ring_support_stiffness", p.k_r)
           .number("ring_support_damping", p.c_r)
           .str(in1, writeMesh(p.sun_planet, "sun_planet", in2) +
                         writeMesh(p.ring_planet, "ring_planet", in2) + faults);
  const DrumParams& dr = m.drum;
  o << ElementWriter("shearer:drum")
           .text("link", dr.body.link)
           .number("diameter", dr.D)
           .integer("lines", dr.N_l)
           .integer("picks_per_line", dr.m_l)
           .number("attack_angle", dr.alpha_a)
           .number("friction_angle", dr.psi)
           .text("position", dr.position == DrumPosition::Rear ? "rear" : "front")
           .number("seam_height", dr.H)
           .text("chip_depth",
                 dr.chip_depth == ChipDepthMode::QuasiStatic ? "quasi_static" : "delayed")
           .number("fluctuation", dr.kappa)
           .number("fluctuation_bandwidth", dr.fluct_bandwidth)
           .text("cutting_law", dr.cutting_law == DrumCuttingLaw::Evans   ? "evans"
                                : dr.cutting_law == DrumCuttingLaw::Power ? "power"
                                                                          : "goktan")
           .number("tip_angle", dr.tip_angle)
           .number("power_exponent", dr.power_exponent)
           .number("power_reference_depth", dr.power_ref_depth)
           .text("load", dr.load == DrumLoadForm::Picks ? "picks" : "mean")
           .number("lacing", dr.lacing)
           .number("pick_strength_variation", dr.pick_strength_variation)
           .str(in1);
  o << ElementWriter("shearer:coal")
           .number("sigma_t_hard", m.coal.sigma_t_hard)
           .number("sigma_t_soft", m.coal.sigma_t_soft)
           .number("sigma_c_hard", m.coal.sigma_c_hard)
           .number("sigma_c_soft", m.coal.sigma_c_soft)
           .str(in1);
  o << "</robot>\n";
  return o.str();
}

bool sameModel(const Model& a, const Model& b) {
  // The bound elements, attribute by attribute; the motor's body (inertia, position) comes
  // from the URDF part.
  bool bound = true;
  for (const ElementSpec& e : modelSchema())
    if (e.isBound())
      for (const AttributeSpec& f : e.attributes) bound = bound && f.field.get(a) == f.field.get(b);
  const bool motor = same(a.motor.body, b.motor.body);
  const DriveParams &da = a.drive, &db = b.drive;
  const bool drive = same(da, db);
  const PlanetaryParams &pa = a.planetary, &pb = b.planetary;
  const bool planetary =
      pa.N == pb.N && pa.z_s == pb.z_s && pa.z_p == pb.z_p && pa.z_r == pb.z_r &&
      pa.module == pb.module && pa.alpha == pb.alpha && pa.face_width == pb.face_width &&
      pa.addendum == pb.addendum && same(pa.teeth, pb.teeth) && pa.r_bore_sun == pb.r_bore_sun &&
      pa.r_bore_planet == pb.r_bore_planet && pa.r_rim_ring == pb.r_rim_ring &&
      pa.planet_angles == pb.planet_angles && pa.gamma_rs == pb.gamma_rs &&
      same(pa.sun_planet, pb.sun_planet) && same(pa.ring_planet, pb.ring_planet) &&
      pa.k_r == pb.k_r && pa.c_r == pb.c_r && same(pa.sun, pb.sun) && same(pa.planet, pb.planet) &&
      same(pa.carrier, pb.carrier) && same(pa.ring, pb.ring) && sameList(pa.faults, pb.faults);
  const DrumParams &ra = a.drum, &rb = b.drum;
  const bool drum =
      same(ra.body, rb.body) && ra.D == rb.D && ra.N_l == rb.N_l && ra.m_l == rb.m_l &&
      ra.alpha_a == rb.alpha_a && ra.psi == rb.psi && ra.position == rb.position && ra.H == rb.H &&
      ra.chip_depth == rb.chip_depth && ra.kappa == rb.kappa &&
      ra.fluct_bandwidth == rb.fluct_bandwidth && ra.cutting_law == rb.cutting_law &&
      ra.tip_angle == rb.tip_angle && ra.power_exponent == rb.power_exponent &&
      ra.power_ref_depth == rb.power_ref_depth && ra.load == rb.load && ra.lacing == rb.lacing &&
      ra.pick_strength_variation == rb.pick_strength_variation;
  const bool coal =
      a.coal.sigma_t_hard == b.coal.sigma_t_hard && a.coal.sigma_t_soft == b.coal.sigma_t_soft &&
      a.coal.sigma_c_hard == b.coal.sigma_c_hard && a.coal.sigma_c_soft == b.coal.sigma_c_soft;
  return a.name == b.name && bound && motor && drive && sameList(a.shafts, b.shafts) &&
         sameList(a.stages, b.stages) && same(a.input_shaft, b.input_shaft) && planetary &&
         same(a.output_shaft, b.output_shaft) && drum && coal;
}

void validateModel(const Model& model, std::vector<std::string>* warnings) {
  loadModelFromString(writeModel(model), "<model>", warnings);
}

}  // namespace shearer
