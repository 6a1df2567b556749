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

std::string inQuotes(const std::string& s) {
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
        fail(name, "unknown attribute " + inQuotes(name),
             inQuotes(nearestName(name, spec.attributeNames())) + " (the nearest valid name; " +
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
    throw ModelError(r, name, "missing required attribute " + inQuotes(name), expected);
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
      fail(name, inQuotes(text) + " is out of range", rangeExpected(a.range, a.quantity));
    return v.value;
  }

  int integer(const std::string& name) const {
    const AttributeSpec& a = attrSpec(name, AttrKind::Integer);
    std::string text;
    if (!raw(a, &text)) throw std::logic_error(spec_.name + " " + name + ": no default");
    const ParsedValue v = parseInteger(text);
    if (!v.ok) fail(name, v.problem, v.expected);
    if (!a.range.contains(v.value))
      fail(name, inQuotes(text) + " is out of range", "a whole number " + a.range.text);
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
           "name " + inQuotes(s) +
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
    fail(name, inQuotes(s) + " is not a valid value",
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
      fail(name, inQuotes(text) + " is not a number or a percentage",
           "a plain number or a number followed by %, e.g. 0.3 or 30 %");
    const double x = v.value * scale;
    if (!a.range.contains(x))
      fail(name, inQuotes(text) + " is out of range", rangeExpected(a.range, a.quantity));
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
    // The single elements in schema order (a derived default may use an element read
    // before it: the drive's from the motor), the planetary's meshes and faults, the stages,
    // then the shafts (whose default bodies are those of the stages and the planetary).
    for (const ElementSpec& e : modelSchema())
      if (e.single) readRecord(one(e.name), e, e.recordIn(m), m);
    readPlanetaryChildren(m);
    readStages(m);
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
          fail(line, element, attribute, "attribute " + inQuotes(attribute) + " given twice",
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
           "the shearer: prefix is bound to " + inQuotes(ns), inQuotes(kShearerNamespace));
  }

  // Finds every extension element, checks its name and place, and records the URDF elements'
  // lines.
  void scanRobot() {
    static const std::set<std::string> urdf_tags = {"link", "joint", "material", "transmission",
                                                    "gazebo"};
    for (const tinyxml2::XMLAttribute* a = robot_->FirstAttribute(); a; a = a->Next())
      if (startsWith(a->Name(), kPrefix))
        fail(robot_->GetLineNum(), "robot", a->Name(),
             "attribute " + inQuotes(a->Name()) + " of the shearer: namespace on <robot>",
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
               name + " name " + inQuotes(e->Attribute("name")) +
                   " is empty or has other characters than letters, digits, '_', '-' and '.'",
               kNameExpected);
        if (name == "link" && e->Attribute("name")) {
          const std::string link = e->Attribute("name");
          if (link_elements_.count(link))
            fail(e->GetLineNum(), "link", "name", "duplicate link " + inQuotes(link),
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
              fail(e->GetLineNum(), "joint", "name", "duplicate joint " + inQuotes(joint),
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
        rejectFormatCharacters(e);
      }
    }
    rejectJointLoops();
  }

  // The link names the file declares, in the order of their elements.
  std::vector<std::string> linkNamesDeclared() const {
    std::vector<std::string> names;
    for (const auto& kv : link_elements_) names.push_back(kv.first);
    return names;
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
      // A second <parent> or <child> makes urdfdom leak the links it joined (fuzzing).
      for (const char* end : {"parent", "child"})
        if (const auto* first = e->FirstChildElement(end))
          if (const auto* second = first->NextSiblingElement(end))
            fail(second->GetLineNum(), end, "",
                 "a second <" + std::string(end) + "> in joint " +
                     inQuotes(e->Attribute("name") ? e->Attribute("name") : ""),
                 "one <parent> and one <child> per joint (the first is at line " +
                     std::to_string(first->GetLineNum()) + ")");
      if (!pe || !ce || !pe->Attribute("link") || !ce->Attribute("link")) continue;
      const std::string parent = pe->Attribute("link"), child = ce->Attribute("link");
      // urdfdom leaks the links it has joined when a joint names a link that does not exist
      // (fuzzing found it): refuse that first.
      for (const auto& [end, name] : {std::make_pair(pe, parent), std::make_pair(ce, child)})
        if (!link_elements_.count(name))
          fail(end->GetLineNum(), end->Name(), "link",
               "joint " + inQuotes(e->Attribute("name") ? e->Attribute("name") : "") +
                   " names link " + inQuotes(name) + ", which the file does not declare",
               "a <link name=\"" + name + "\"> in the file, or one of its links: " +
                   inQuotes(nearestName(name, linkNamesDeclared())));
      if (parent == child)
        fail(ce->GetLineNum(), "child", "link",
             "joint " + inQuotes(e->Attribute("name") ? e->Attribute("name") : "") +
                 " connects link " + inQuotes(child) + " to itself",
             "a child link other than the parent link");
      const auto seen = parent_of.find(child);
      if (seen != parent_of.end()) {
        const char* first = seen->second.second->Attribute("name");
        fail(ce->GetLineNum(), "child", "link",
             "link " + inQuotes(child) + " is the child of joint " + inQuotes(first ? first : "") +
                 " (line " + std::to_string(seen->second.second->GetLineNum()) + ") and of joint " +
                 inQuotes(e->Attribute("name") ? e->Attribute("name") : ""),
             "one parent joint per link (a tree rooted at 'housing')");
      }
      parent_of.emplace(child, std::make_pair(parent, e));
    }
    for (const auto& kv : parent_of) {
      std::string link = kv.second.first;
      for (std::size_t n = 0; n <= parent_of.size(); ++n) {
        if (link == kv.first)
          fail(kv.second.second->GetLineNum(), "joint", "",
               "the joints make a loop through link " + inQuotes(kv.first),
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
           "unknown element " + inQuotes(name) + " in the shearer: namespace",
           inQuotes(nearestName(name, names)) + " (the nearest valid name)");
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
             "attribute " + inQuotes(name) + " of the shearer: namespace on a URDF element",
             "no shearer: attributes on URDF elements (the extension values go in the "
             "shearer: elements, models/README.md)");
    }
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      rejectNamespacedAttributes(c);
  }

  // urdfdom hands some of the text it cannot parse (an origin's xyz, say) to console_bridge
  // as a printf format: a '%' there reads or writes memory it has no arguments for (fuzzing
  // found a crash with "%n"). No URDF value needs one, so a '%' in a URDF element is refused
  // before urdfdom reads the file.
  void rejectFormatCharacters(const tinyxml2::XMLElement* e) {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
      if (std::string(a->Value()).find('%') != std::string::npos)
        fail(e->GetLineNum(), e->Name(), a->Name(),
             "value " + inQuotes(a->Value()) + " has a '%' (urdfdom reads it as a format)",
             "a URDF value without '%' (a percentage is only for shearer: attributes)");
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      rejectFormatCharacters(c);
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

  // One attribute's value: from the file, else its default text, else `context` (a default
  // the enclosing element supplies), else its derived default from the record read so far.
  static AttrValue readAttribute(const ElementReader& r, const AttributeSpec& a, const void* rec,
                                 const Model& m, const AttrValue* context) {
    const bool present = r.has(a.name);
    if (!present && a.required_when && a.required_when(rec)) r.missing(a.name, a.required_why);
    const bool derived = !present && !a.required && a.default_value.empty();
    AttrValue fallback;
    if (derived) {
      if (context)
        fallback = *context;
      else if (a.derive)
        fallback = a.derive(rec, m);
      else
        throw std::logic_error(r.where().element + " " + a.name + ": no default");
    }
    switch (a.kind) {
      case AttrKind::Number: {
        const double f = derived ? std::get<double>(fallback) : std::nan("");
        return a.percent ? r.fraction(a.name, f) : r.number(a.name, f);
      }
      case AttrKind::Integer:
        return r.integer(a.name);
      case AttrKind::Text:
        return r.text(a.name, derived ? std::get<std::string>(fallback) : "");
      case AttrKind::Choice:
        return r.choice(a.name);
      case AttrKind::NumberList:
        return derived ? fallback : r.list(a.name);
    }
    throw std::logic_error("unknown attribute kind");
  }

  // Every bound attribute of the element read into its record `rec`; `context` holds the
  // defaults the enclosing element supplies (the shafts' bodies).
  static void readRecord(const ElementReader& r, const ElementSpec& spec, void* rec, const Model& m,
                         const std::map<std::string, AttrValue>& context = {}) {
    spec.set_where(rec, r.where());
    for (const AttributeSpec& a : spec.attributes) {
      if (!a.field) continue;
      const auto c = context.find(a.name);
      a.field.set(rec, readAttribute(r, a, rec, m, c == context.end() ? nullptr : &c->second));
    }
  }

  MeshParams readMesh(const tinyxml2::XMLElement* e, const Model& m) const {
    MeshParams mesh;
    readRecord(ElementReader(src_, e, *findElementSpec("shearer:mesh")),
               *findElementSpec("shearer:mesh"), &mesh, m);
    return mesh;
  }

  ToothFaultParams readFault(const tinyxml2::XMLElement* e, const Model& m) const {
    const ElementSpec& spec = *findElementSpec("shearer:fault");
    const ElementReader r(src_, e, spec);
    ToothFaultParams f;
    readRecord(r, spec, &f, m);
    if (f.gear == FaultGear::Planet && f.planet < 1)
      r.fail("planet", "planet " + std::to_string(f.planet) + " of a planet tooth",
             "a planet number from 1");
    if (f.gear != FaultGear::Planet && r.has("planet"))
      r.fail("planet", "a planet number on a " + r.choice("gear") + " tooth",
             "no planet attribute unless gear=\"planet\"");
    return f;
  }

  // The meshes and faults inside <shearer:planetary>.
  void readPlanetaryChildren(Model& m) {
    PlanetaryParams& p = m.planetary;
    const ElementReader r = one("shearer:planetary");
    const tinyxml2::XMLElement* meshes[2] = {nullptr, nullptr};
    const char* kinds[2] = {"sun_planet", "ring_planet"};
    for (const auto* c = r.element()->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "shearer:fault") {
        p.faults.push_back(readFault(c, m));
        continue;
      }
      const ElementReader mr(src_, c, *findElementSpec("shearer:mesh"));
      if (!mr.has("kind")) mr.missing("kind", "sun_planet or ring_planet inside shearer:planetary");
      const std::string kind = mr.choice("kind");
      const int i = kind == "sun_planet" ? 0 : kind == "ring_planet" ? 1 : -1;
      if (i < 0)
        mr.fail("kind", "kind " + inQuotes(kind) + " inside <shearer:planetary>",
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
    p.sun_planet = readMesh(meshes[0], m);
    p.ring_planet = readMesh(meshes[1], m);
  }

  void readStages(Model& m) {
    const ElementSpec& spec = *findElementSpec("shearer:parallel_stage");
    std::map<std::string, int> names;
    for (const auto* e : all(spec.name)) {
      const ElementReader r(src_, e, spec);
      SpurStageParams s;
      readRecord(r, spec, &s, m);
      if (names.count(s.name))
        r.fail("name", "duplicate stage name " + inQuotes(s.name),
               "a unique name (the first is at line " + std::to_string(names[s.name]) + ")");
      names[s.name] = e->GetLineNum();
      const tinyxml2::XMLElement* mesh = nullptr;
      for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        const ElementReader mr(src_, c, *findElementSpec("shearer:mesh"));
        const std::string kind = mr.has("kind") ? mr.choice("kind") : "external";
        if (kind != "external")
          mr.fail("kind", "kind " + inQuotes(kind) + " inside <shearer:parallel_stage>",
                  "external (or no kind)");
        if (mesh)
          mr.fail("", "a second <shearer:mesh> in stage " + inQuotes(s.name),
                  "one mesh per stage (the first is at line " + std::to_string(mesh->GetLineNum()) +
                      ")");
        mesh = c;
      }
      if (!mesh)
        r.fail("", "stage " + inQuotes(s.name) + " has no <shearer:mesh>",
               "one <shearer:mesh> inside <shearer:parallel_stage>");
      s.mesh = readMesh(mesh, m);
      m.stages.push_back(s);
    }
  }

  void readShafts(Model& m) {
    const ElementSpec& spec = *findElementSpec("shearer:shaft");
    std::optional<ElementReader> readers[2];
    for (const auto* e : all(spec.name)) {
      ElementReader r(src_, e, spec);
      const int i = r.choice("name") == "input" ? 0 : 1;
      if (readers[i])
        r.fail("name", "duplicate shaft " + inQuotes(r.choice("name")),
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
    readRecord(*readers[0], spec, &m.input_shaft, m,
               {{"from", in_from}, {"to", m.planetary.sun.link}});
    readRecord(*readers[1], spec, &m.output_shaft, m,
               {{"from", m.planetary.carrier.link}, {"to", m.drum.body.link}});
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
             std::string(name) + " = " + formatNumber(v) + " kg m^2 of link " + inQuotes(link) +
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
           "the inertia tensor of link " + inQuotes(link) + " has a principal moment " +
               formatNumber(p[0]) + " kg m^2 (the products of inertia are too large)",
           "a positive definite tensor (all principal moments > 0)");
    if (p[0] + p[1] < p[2] * (1.0 - kTriangleRel))
      fail(line, "inertia", largest,
           "principal moments " + formatNumber(p[0]) + ", " + formatNumber(p[1]) + ", " +
               formatNumber(p[2]) + " kg m^2 of link " + inQuotes(link) +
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
      fail(named.line, named.element, attribute, "link " + inQuotes(link) + " is not in the URDF",
           "a URDF link (nearest: " + inQuotes(nearestName(link, linkNames())) + ")");
    used_.insert(link);
    const auto found = link_elements_.find(link);
    if (found == link_elements_.end())
      fail(named.line, named.element, attribute,
           "link " + inQuotes(link) +
               " is in urdfdom's reading of the URDF but not a <link> "
               "element of <robot>",
           "a <link name=\"" + link + "\"> directly inside <robot>");
    const tinyxml2::XMLElement* le = found->second;
    const int link_line = le->GetLineNum();
    if (link == "housing")
      fail(named.line, named.element, attribute, "the housing cannot be a moving body",
           "a link attached to the housing by a continuous joint");
    if (!l->inertial)
      fail(link_line, "link", "", "link " + inQuotes(link) + " has no <inertial>",
           "<inertial> with <mass> and <inertia> (izz is the polar inertia J)");
    const tinyxml2::XMLElement* ie = le->FirstChildElement("inertial");
    const urdf::Inertial& in = *l->inertial;
    if (!(std::isfinite(in.mass) && in.mass > 0))
      fail(childLine(ie, "mass"), "mass", "value",
           "mass " + formatNumber(in.mass) + " kg of link " + inQuotes(link),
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
           "polar inertia " + formatNumber(J) + " kg m^2 of link " + inQuotes(link),
           "a finite izz > 0 (kg m^2, the inertia about the rotation axis)");
    if (!(J >= kMinPolarInertia))
      fail(childLine(ie, "inertia"), "inertia", "izz",
           "polar inertia " + formatNumber(J) + " kg m^2 of link " + inQuotes(link) +
               " is smaller than any body's",
           "at least " + formatNumber(kMinPolarInertia) +
               " kg m^2 (a steel disc 1 mm across and 1 mm thick)");

    const urdf::JointConstSharedPtr j = l->parent_joint;
    const tinyxml2::XMLElement* je =
        joint_elements_.count(link) ? joint_elements_.at(link) : nullptr;
    const int joint_line = je ? je->GetLineNum() : link_line;
    if (!j)
      fail(link_line, "link", "", "link " + inQuotes(link) + " has no parent joint",
           "a continuous joint to " + inQuotes(parent));
    if (j->type != urdf::Joint::CONTINUOUS)
      fail(joint_line, "joint", "type", "joint " + inQuotes(j->name) + " is not continuous",
           "type=\"continuous\" (unlimited rotation about z)");
    if (j->parent_link_name != parent)
      fail(childLine(je, "parent"), "parent", "link",
           "the parent of " + inQuotes(link) + " is " + inQuotes(j->parent_link_name),
           "parent link " + inQuotes(parent));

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
           "joint " + inQuotes(j->name) + " turns about (" + shortNumber(axis.x) + ", " +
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
           "link", "name", "the root link is " + inQuotes(root), "the root link 'housing'");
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
               "link " + inQuotes(*l) + " is not in the URDF",
               "a link of the drive train (nearest: " + inQuotes(nearestName(*l, linkNames())) +
                   ")");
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
               "link " + inQuotes(name) + " is fixed to " +
                   inQuotes(l->parent_joint->parent_link_name) + "; its inertia is ignored");
        continue;
      }
      const bool on_carrier = l->parent_joint && l->parent_joint->parent_link_name == "carrier";
      fail(line, "link", "name", "link " + inQuotes(name) + " moves but no shearer element uses it",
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

// The text of one attribute value as the writer writes it: SI units, exact numbers.
std::string attributeText(const AttributeSpec& a, const AttrValue& v) {
  switch (a.kind) {
    case AttrKind::Number:
      return formatSI(std::get<double>(v), a.quantity);
    case AttrKind::Integer:
      return std::to_string(std::get<int>(v));
    case AttrKind::Text:
    case AttrKind::Choice:
      return std::get<std::string>(v);
    case AttrKind::NumberList: {
      std::string s;
      for (double x : std::get<std::vector<double>>(v))
        s += (s.empty() ? "" : " ") + formatNumber(x);
      return s + " " + siUnit(a.quantity);
    }
  }
  throw std::logic_error("unknown attribute kind");
}

// One element, attributes in schema order one per line: each bound attribute that applies to
// the record from its field, each structural one from `structural`; children (already
// indented) inside.
std::string writeRecord(const ElementSpec& spec, const void* rec, const std::string& indent,
                        const std::map<std::string, std::string>& structural = {},
                        const std::string& children = "") {
  std::string s = indent + "<" + spec.name;
  for (const AttributeSpec& a : spec.attributes) {
    std::string value;
    if (!a.field) {
      const auto it = structural.find(a.name);
      if (it == structural.end())
        throw std::logic_error("writeModel: " + spec.name + " " + a.name + " not written");
      value = it->second;
    } else if (!a.appliesTo(rec)) {
      continue;
    } else {
      value = attributeText(a, a.field.get(rec));
    }
    s += "\n" + indent + "    " + a.name + "=\"" + xmlEscape(value) + "\"";
  }
  if (children.empty()) return s + "/>\n";
  return s + ">\n" + children + indent + "</" + spec.name + ">\n";
}

const ElementSpec& specOf(const std::string& name) {
  return *findElementSpec(name);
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

// The bodies on the housing's axes, in the order the writer writes them (the planet, on the
// carrier, follows).
std::vector<const BodyParams*> groundBodies(const Model& m) {
  std::vector<const BodyParams*> ground = {&m.motor.body};
  for (const auto& b : m.shafts) ground.push_back(&b);
  const PlanetaryParams& p = m.planetary;
  for (const BodyParams* b : {&p.sun, &p.carrier, &p.ring, &m.drum.body}) ground.push_back(b);
  return ground;
}

// Whether two records of one element hold the same values: every bound attribute that
// applies.
bool sameRecord(const ElementSpec& spec, const void* a, const void* b) {
  for (const AttributeSpec& f : spec.attributes) {
    if (!f.field) continue;
    const bool in_a = f.appliesTo(a);
    if (in_a != f.appliesTo(b)) return false;
    if (in_a && !(f.field.get(a) == f.field.get(b))) return false;
  }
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
  for (const BodyParams* b : groundBodies(m))
    o << writeLink(*b) << writeJoint("housing", b->link, b->x, b->y);
  o << writeLink(p.planet)
    << writeJoint(p.carrier.link, p.planet.link, exactOffset(p.carrier.x, p.planet.x),
                  exactOffset(p.carrier.y, p.planet.y));

  // The elements in schema order: a single element from its record, the stages and the
  // shafts from their lists, the meshes and faults inside their elements.
  const std::string in1 = "  ", in2 = "    ";
  const ElementSpec& mesh = specOf("shearer:mesh");
  for (const ElementSpec& e : modelSchema()) {
    if (e.name == "shearer:parallel_stage") {
      for (const auto& s : m.stages)
        o << writeRecord(e, &s, in1, {}, writeRecord(mesh, &s.mesh, in2, {{"kind", "external"}}));
    } else if (e.name == "shearer:shaft") {
      o << writeRecord(e, &m.input_shaft, in1, {{"name", "input"}})
        << writeRecord(e, &m.output_shaft, in1, {{"name", "output"}});
    } else if (e.name == "shearer:planetary") {
      std::string children = writeRecord(mesh, &p.sun_planet, in2, {{"kind", "sun_planet"}}) +
                             writeRecord(mesh, &p.ring_planet, in2, {{"kind", "ring_planet"}});
      for (const ToothFaultParams& f : p.faults)
        children += writeRecord(specOf("shearer:fault"), &f, in2);
      o << writeRecord(e, &p, in1, {}, children);
    } else if (e.single) {
      o << writeRecord(e, e.recordIn(m), in1);
    }
  }
  o << "</robot>\n";
  return o.str();
}

bool sameModel(const Model& a, const Model& b) {
  const auto ga = groundBodies(a), gb = groundBodies(b);
  const auto ra = modelRecords(a), rb = modelRecords(b);
  if (a.name != b.name || ga.size() != gb.size() || ra.size() != rb.size() ||
      !same(a.planetary.planet, b.planetary.planet))
    return false;
  for (std::size_t i = 0; i < ga.size(); ++i)
    if (!same(*ga[i], *gb[i])) return false;
  for (std::size_t i = 0; i < ra.size(); ++i)
    if (ra[i].spec != rb[i].spec || !sameRecord(*ra[i].spec, ra[i].record, rb[i].record))
      return false;
  return true;
}

void validateModel(const Model& model, std::vector<std::string>* warnings) {
  loadModelFromString(writeModel(model), "<model>", warnings);
}

}  // namespace shearer
