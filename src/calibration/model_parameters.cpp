// Model parameters by name, through the schema's field bindings.
#include "calibration/model_parameters.h"

#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "model/model_io.h"

namespace shearer {

namespace {

std::string shortElement(const std::string& element) {
  const std::string prefix = "shearer:";
  return element.rfind(prefix, 0) == 0 ? element.substr(prefix.size()) : element;
}

// An element of which a model has exactly one, so "element.attribute" names one value.
bool single(const ElementSpec& e) {
  return e.parent == "robot" && e.count == "exactly one";
}

bool fittable(const ElementSpec& e, const AttributeSpec& a) {
  return a.kind == AttrKind::Number && single(e);
}

// How many elements use each numeric attribute name.
std::map<std::string, int> attributeUses() {
  std::map<std::string, int> uses;
  for (const ElementSpec& e : modelSchema())
    for (const AttributeSpec& a : e.attributes)
      if (fittable(e, a)) ++uses[a.name];
  return uses;
}

std::string listOf(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Splits "element.attribute" into the element spec and the attribute; nullptrs when the
// element or the attribute does not exist.
std::pair<const ElementSpec*, const AttributeSpec*> splitName(const std::string& name) {
  const auto dot = name.find('.');
  if (dot == std::string::npos) return {nullptr, nullptr};
  std::string element = name.substr(0, dot);
  if (element.rfind("shearer:", 0) != 0) element = "shearer:" + element;
  const ElementSpec* e = findElementSpec(element);
  return {e, e ? e->find(name.substr(dot + 1)) : nullptr};
}

// The record of the parameter's element in `model`, where its attribute applies; throws
// std::invalid_argument where it does not (a DTC gain of a model whose drive is not dtc).
template <class M>
auto recordOf(const ModelParameter& p, M& model) {
  auto* r = p.element_spec->recordIn(model);
  if (!p.attribute_spec->appliesTo(r))
    throw std::invalid_argument(p.element + " " + p.attribute +
                                " is not written for this model and cannot be changed");
  return r;
}

}  // namespace

std::string ModelParameter::unit() const {
  const std::string u = siUnit(quantity);
  return u.empty() ? "-" : u;
}

double ModelParameter::get(const Model& model) const {
  return std::get<double>(attribute_spec->field.get(recordOf(*this, model)));
}

void ModelParameter::set(Model& model, double value) const {
  if (!std::isfinite(value) || !range.contains(value))
    throw ModelError(
        {model.source_file, 0, element}, attribute,
        formatNumber(value) + " " + unit() + " is out of range",
        "a value " + (range.text.empty() ? std::string("that is finite") : range.text));
  attribute_spec->field.set(recordOf(*this, model), AttrValue(value));
}

FitParameter ModelParameter::fitParameter(const Model& model) const {
  FitParameter p;
  p.name = name;
  p.unit = unit();
  p.initial = get(model);
  p.lo = range.lo;
  p.hi = range.hi;
  p.lo_open = range.lo_open;
  p.hi_open = range.hi_open;
  return p;
}

std::vector<std::string> fittableParameterNames() {
  const auto uses = attributeUses();
  std::vector<std::string> names;
  for (const ElementSpec& e : modelSchema())
    for (const AttributeSpec& a : e.attributes)
      if (fittable(e, a))
        names.push_back(uses.at(a.name) == 1 ? a.name : shortElement(e.name) + "." + a.name);
  return names;
}

ModelParameter findModelParameter(const std::string& name) {
  const std::string valid = "valid names: " + listOf(fittableParameterNames());
  const ElementSpec* element = nullptr;
  const AttributeSpec* attribute = nullptr;
  if (name.find('.') != std::string::npos) {
    std::tie(element, attribute) = splitName(name);
  } else {
    // A bare name: the one element whose numeric bound attribute it is, or, for the
    // message, the first element that has it at all.
    std::vector<std::pair<const ElementSpec*, const AttributeSpec*>> found, numeric;
    for (const ElementSpec& e : modelSchema())
      if (const AttributeSpec* a = e.find(name); a && e.parent == "robot") {
        found.push_back({&e, a});
        if (fittable(e, *a)) numeric.push_back({&e, a});
      }
    if (numeric.size() > 1)
      throw std::invalid_argument(
          "parameter " + name + " is ambiguous: " + shortElement(numeric[0].first->name) + "." +
          name + " or " + shortElement(numeric[1].first->name) + "." + name + "; " + valid);
    if (!numeric.empty())
      std::tie(element, attribute) = numeric.front();
    else if (!found.empty())
      std::tie(element, attribute) = found.front();
  }
  if (!element || !attribute) {
    const std::string near = nearestName(name, fittableParameterNames());
    throw std::invalid_argument("unknown parameter " + name +
                                (near.empty() ? "" : " (did you mean " + near + "?)") + "; " +
                                valid);
  }
  const std::string full = shortElement(element->name) + "." + attribute->name;
  if (attribute->kind != AttrKind::Number)
    throw std::invalid_argument("parameter " + full +
                                " is not a continuous number and cannot be fitted; " + valid);
  if (!fittable(*element, *attribute))
    throw std::invalid_argument("parameter " + full + " belongs to " + element->name +
                                ", which a model may have more than once; " + valid);
  ModelParameter p;
  p.element = element->name;
  p.attribute = attribute->name;
  p.name = name;
  p.quantity = attribute->quantity;
  p.range = attribute->range;
  p.element_spec = element;
  p.attribute_spec = attribute;
  return p;
}

void setModelChoice(Model& model, const std::string& name, const std::string& word) {
  const auto [element, attribute] = splitName(name);
  if (!element || !attribute || attribute->kind != AttrKind::Choice || !single(*element))
    throw std::invalid_argument("unknown choice attribute " + name);
  std::string words;
  for (const auto& c : attribute->choices) {
    if (c == word) {
      // The model keeps its value unless the new one passes the model checks.
      Model changed = model;
      attribute->field.set(element->recordIn(changed), AttrValue(word));
      validateModel(changed);
      model = std::move(changed);
      return;
    }
    words += (words.empty() ? "" : ", ") + c;
  }
  throw std::invalid_argument(name + " must be one of " + words + ", got " + word);
}

}  // namespace shearer
