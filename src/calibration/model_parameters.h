// The numeric attributes of a model file that a fit may change, found by their names in the
// schema and set through its field bindings (docs/rig.md, "Calibration").
#pragma once

#include <string>
#include <vector>

#include "calibration/least_squares.h"
#include "model/model.h"
#include "model/schema.h"

namespace shearer {

/// One numeric attribute of an element that appears exactly once: where it is and how to read
/// and set it, through the schema's field binding.
struct ModelParameter {
  std::string element;    ///< the element, e.g. "shearer:coal"
  std::string attribute;  ///< the attribute, e.g. "sigma_t_hard"
  std::string name;       ///< the name the fit reports, e.g. "sigma_t_hard" or "drum.attack_angle"
  Quantity quantity = Quantity::Dimensionless;
  Range range;                                    ///< the schema's range, SI
  const ElementSpec* element_spec = nullptr;      ///< the schema's element
  const AttributeSpec* attribute_spec = nullptr;  ///< the schema's attribute, with its binding
  /// The SI unit symbol, "-" when dimensionless.
  std::string unit() const;
  /// The value in the model, SI; throws std::invalid_argument when the attribute does not
  /// apply to the model (a DTC gain of a drive that is not dtc).
  double get(const Model& model) const;
  /// Sets the value (SI) in the model; throws as get(), and ModelError naming the element and
  /// the attribute for a value out of the schema's range.
  void set(Model& model, double value) const;
  /// The fit parameter with this range, starting from the model's value.
  FitParameter fitParameter(const Model& model) const;
};

/// The parameter called `name`: "element.attribute" (the element with or without its
/// "shearer:" prefix, e.g. "drum.attack_angle") or an attribute name that only one element's
/// numeric attributes use (e.g. "sigma_t_hard"). Throws std::invalid_argument for an unknown,
/// ambiguous or non-numeric name, or one of an element that may appear more than once,
/// listing the valid names.
ModelParameter findModelParameter(const std::string& name);

/// The names findModelParameter() accepts, one per numeric attribute of an element that
/// appears exactly once, in schema order: the bare attribute name where it is unique, else
/// "element.attribute".
std::vector<std::string> fittableParameterNames();

/// Sets the choice attribute "element.attribute" (e.g. "drum.cutting_law") to `word`,
/// through its binding; throws std::invalid_argument
/// for an unknown attribute or a word that is not one of its choices, ModelError when the
/// model with it fails the model checks.
void setModelChoice(Model& model, const std::string& name, const std::string& word);

}  // namespace shearer
