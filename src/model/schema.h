// The schema of the shearer's extension elements: names, units, defaults, ranges, the single
// source the loader, the writer and models/README.md follow. Internal to src/model; the
// cross-field checks of a loaded model are in model/model_checks.h.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "model/model.h"
#include "model/units.h"

namespace shearer {

/// The most planets a model may declare. Real planetary stages carry 3 to 12; the cap keeps the
/// pairwise layout checks, the built system (two meshes per planet) and the CSV (two columns per
/// planet) bounded whatever the file says (1e9 planets would take 8 GB of angles).
inline constexpr int kMaxPlanets = 32;

/// Namespace URI that xmlns:shearer must be bound to on <robot>.
extern const char* const kShearerNamespace;

/// How an attribute's text is read.
enum class AttrKind {
  Number,      ///< one number with an optional unit of its Quantity
  Integer,     ///< a whole number, no unit
  Text,        ///< a name (URDF link or stage name)
  Choice,      ///< one of a fixed list of words
  NumberList,  ///< numbers with one optional unit at the end
};

/// Allowed interval of a value in SI units, with the text used in messages and the reference.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself excluded
  bool hi_open = false;  ///< hi itself excluded
  std::string text;      ///< e.g. "> 0", "in [0, 1)"; "" = any finite value
  bool contains(double v) const;
};

/// An attribute's value as the loader reads it and the writer writes it: a number in SI units
/// (Number), a whole number (Integer), a name or a choice's word (Text, Choice), or a list of
/// numbers in SI units (NumberList).
using AttrValue = std::variant<double, int, std::string, std::vector<double>>;

/// Where an attribute's value lives in a Model: with it, the loader, the writer and sameModel
/// handle the attribute from the schema alone, with no code of their own.
struct FieldBinding {
  std::function<void(Model&, const AttrValue&)> set;
  std::function<AttrValue(const Model&)> get;
  explicit operator bool() const { return bool(set); }
};

/// The binding of the field reached from a Model by a chain of member pointers, e.g.
/// field(&Model::motor, &MotorParams::R_s). The field is a double, int, std::string or
/// std::vector<double>.
template <class... Members>
FieldBinding field(Members... path) {
  FieldBinding b;
  b.set = [=](Model& m, const AttrValue& v) {
    auto& f = (m.*....*path);
    f = std::get<std::decay_t<decltype(f)>>(v);
  };
  b.get = [=](const Model& m) -> AttrValue { return (m.*....*path); };
  return b;
}

/// The binding of an enum (or bool) field to a choice: words[i] is the value T(i).
template <class... Members>
FieldBinding choiceField(std::vector<std::string> words, Members... path) {
  FieldBinding b;
  b.set = [=](Model& m, const AttrValue& v) {
    auto& f = (m.*....*path);
    using T = std::decay_t<decltype(f)>;
    const std::string& word = std::get<std::string>(v);
    for (std::size_t i = 0; i < words.size(); ++i)
      if (words[i] == word) f = static_cast<T>(i);
  };
  b.get = [=](const Model& m) -> AttrValue {
    return words.at(static_cast<std::size_t>((m.*....*path)));
  };
  return b;
}

/// One attribute of an extension element.
struct AttributeSpec {
  std::string name;
  AttrKind kind = AttrKind::Number;
  Quantity quantity = Quantity::Dimensionless;
  bool required = false;
  std::string default_value;  ///< text used when absent (read like file text); "" if none
  std::string default_doc;    ///< documented default when it is derived or conditional
  Range range;
  std::vector<std::string> choices;  ///< for Choice
  std::string meaning;               ///< one line for the tag reference
  FieldBinding field;                ///< where the value lives, for a bound element
};

/// One extension element.
struct ElementSpec {
  std::string name;     ///< e.g. "shearer:planetary"
  std::string parent;   ///< where it may appear, e.g. "robot"
  std::string count;    ///< how many, e.g. "exactly one"
  std::string meaning;  ///< one paragraph for the tag reference
  std::vector<AttributeSpec> attributes;
  /// Set for a bound element: one that appears exactly once in <robot>, with every attribute
  /// bound to a field and no derived or conditional default. The loader, the writer and
  /// sameModel then handle it from the schema alone; this stores where it was read.
  std::function<void(Model&, const SourceRef&)> set_where = nullptr;
  /// Whether the element is bound (see set_where).
  bool isBound() const { return bool(set_where); }
  /// The attribute spec, or nullptr.
  const AttributeSpec* find(const std::string& attribute) const;
  /// Names of all attributes, in order.
  std::vector<std::string> attributeNames() const;
};

/// Every extension element, in the order the tag reference lists them.
const std::vector<ElementSpec>& modelSchema();

/// The element spec for a name such as "shearer:drum", or nullptr.
const ElementSpec* findElementSpec(const std::string& name);

/// The candidate closest to name by edit distance (case-insensitive), "" if none.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

/// Planet angles 2 pi (n - 1) / N, rad, n = 1..N (the default layout).
std::vector<double> equallySpacedAngles(int N);

}  // namespace shearer
