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

/// Where an attribute's value lives in the element's record, the struct the element fills
/// (MeshParams for shearer:mesh, DriveParams for shearer:drive, ...): with it, the loader,
/// the writer, sameModel and the Python attributes handle the attribute from the schema alone.
/// The record is passed type-erased; field<R>() checks nothing at run time, so a binding is
/// only ever called with its own element's record.
struct FieldBinding {
  std::function<void(void*, const AttrValue&)> set;
  std::function<AttrValue(const void*)> get;
  explicit operator bool() const { return bool(set); }
};

/// The binding of the field reached from a record R by a chain of member pointers, e.g.
/// field<MotorParams>(&MotorParams::body, &BodyParams::link). The field is a double, int,
/// std::string or std::vector<double>.
template <class R, class... Members>
FieldBinding field(Members... path) {
  FieldBinding b;
  b.set = [=](void* r, const AttrValue& v) {
    auto& f = (*static_cast<R*>(r).*....*path);
    f = std::get<std::decay_t<decltype(f)>>(v);
  };
  b.get = [=](const void* r) -> AttrValue { return (*static_cast<const R*>(r).*....*path); };
  return b;
}

/// The binding of an enum (or bool) field of a record R to a choice: words[i] is the value
/// T(i).
template <class R, class... Members>
FieldBinding choiceField(std::vector<std::string> words, Members... path) {
  FieldBinding b;
  b.set = [=](void* r, const AttrValue& v) {
    auto& f = (*static_cast<R*>(r).*....*path);
    using T = std::decay_t<decltype(f)>;
    const std::string& word = std::get<std::string>(v);
    for (std::size_t i = 0; i < words.size(); ++i)
      if (words[i] == word) f = static_cast<T>(i);
  };
  b.get = [=](const void* r) -> AttrValue {
    return words.at(static_cast<std::size_t>((*static_cast<const R*>(r).*....*path)));
  };
  return b;
}

/// A condition on a record (whether an attribute is required, or applies).
using RecordTest = std::function<bool(const void* record)>;
/// The test `test` on a record R.
template <class R, class F>
RecordTest on(F test) {
  return [test](const void* r) { return test(*static_cast<const R*>(r)); };
}

/// A derived default: the value from the record's attributes read before it (schema order)
/// and the model's elements read before its element (Model::readOrder).
using DerivedDefault = std::function<AttrValue(const void* record, const Model& model)>;
/// The derived default `f(record, model)` of a record R.
template <class R, class F>
DerivedDefault derivedFrom(F f) {
  return
      [f](const void* r, const Model& m) -> AttrValue { return f(*static_cast<const R*>(r), m); };
}

/// One attribute of an extension element: everything the loader, the writer, sameModel, the
/// range checks, models/README.md and the Python attributes know of it.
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
  /// Where the value lives. Unset for a structural attribute (shearer:mesh kind,
  /// shearer:shaft name): the enclosing element's reader places the record by it.
  FieldBinding field;
  DerivedDefault derive;     ///< the default when absent and default_value is ""
  RecordTest required_when;  ///< required when this holds of the record read so far
  std::string required_why;  ///< e.g. "required for type=\"dtc\""
  /// Whether the value belongs to the record (unset: always). One that does not, e.g. a DTC
  /// gain of a drive of type dol, is read and checked but neither written nor compared.
  RecordTest applies;
  bool percent = false;  ///< a Number that may also be written as a percentage, "30 %"
  /// The range as the tag reference states it where the loader checks more than `range`
  /// (a check against other values, e.g. "in [0, z - 1] of its gear"); "" to state `range`.
  std::string range_doc;
  /// The unit column of the tag reference where it is not the quantity's units (a name that
  /// is no link); "" for the quantity's.
  std::string unit_doc;
  /// Whether the attribute applies to record r.
  bool appliesTo(const void* r) const { return !applies || applies(r); }
};

/// One extension element.
struct ElementSpec {
  std::string name;     ///< e.g. "shearer:planetary"
  std::string parent;   ///< where it may appear, e.g. "robot"
  std::string count;    ///< how many, e.g. "exactly one"
  std::string meaning;  ///< one paragraph for the tag reference
  std::vector<AttributeSpec> attributes;
  /// Stores where the record was read (the record's `where`).
  std::function<void(void* record, const SourceRef&)> set_where;
  /// For an element of which a model has exactly one (parent "robot", count "exactly one"):
  /// its record in a model; unset for the others.
  std::function<void*(Model&)> single;
  /// The element's record in a model, or nullptr for an element that is not single.
  const void* recordIn(const Model& m) const {
    return single ? single(const_cast<Model&>(m)) : nullptr;
  }
  void* recordIn(Model& m) const { return single ? single(m) : nullptr; }
  /// The attribute spec, or nullptr.
  const AttributeSpec* find(const std::string& attribute) const;
  /// Names of all attributes, in order.
  std::vector<std::string> attributeNames() const;
};

/// Every extension element, in the order the writer writes them (a single element is read in
/// this order too, so a derived default may use the elements before it).
const std::vector<ElementSpec>& modelSchema();

/// One record of a model: its element's schema and the struct it fills.
template <class Record>
struct ModelRecordOf {
  const ElementSpec* spec;
  Record* record;
};
using ModelRecord = ModelRecordOf<const void>;

/// Every record of a model with its element, in a fixed order: the single elements (schema
/// order), the input and output shafts, the planetary's sun_planet and ring_planet meshes and
/// its faults, then each stage followed by its mesh.
std::vector<ModelRecord> modelRecords(const Model& m);
/// The same records, to change.
std::vector<ModelRecordOf<void>> modelRecords(Model& m);

/// The section of models/README.md that documents element `e`: its heading, meaning, place
/// and count, and the table of its attributes (meaning, units, default, range), Markdown.
std::string referenceSection(const ElementSpec& e);

/// The element spec for a name such as "shearer:drum", or nullptr.
const ElementSpec* findElementSpec(const std::string& name);

/// The candidate closest to name by edit distance (case-insensitive), "" if none.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

/// Planet angles 2 pi (n - 1) / N, rad, n = 1..N (the default layout).
std::vector<double> equallySpacedAngles(int N);

}  // namespace shearer
