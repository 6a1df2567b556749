// The model structs of src/model/model.h as Python classes, their attributes generated from
// the schema (src/model/schema.h: names, units, ranges and docstrings, SI units, read and
// write), the loader and writer, and ModelError with the file, line, element and attribute.
#include <pybind11/stl_bind.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "model/schema.h"
#include "model/units.h"

namespace py = pybind11;

namespace shearer::python {
namespace {

/// The Python class ModelError (a ValueError), created once at import.
PyObject* g_model_error = nullptr;

/// Issues each loader warning as a Python UserWarning.
void warnAll(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
}

Model loadFile(const std::string& path) {
  std::vector<std::string> warnings;
  Model model = loadModel(path, &warnings);
  warnAll(warnings);
  return model;
}

Model loadString(const std::string& text, const std::string& name) {
  std::vector<std::string> warnings;
  Model model = loadModelFromString(text, name, &warnings);
  warnAll(warnings);
  return model;
}

void writeFile(const Model& model, const std::string& path) {
  std::ofstream out(path);
  out << writeModel(model);
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

void validate(const Model& model) {
  std::vector<std::string> warnings;
  validateModel(model, &warnings);
  warnAll(warnings);
}

/// The Python name of an attribute: its name in the model file, with a trailing underscore
/// where that is a Python keyword (shearer:shaft `from` is `from_`).
std::string pythonName(const std::string& attribute) {
  // Called while the module is bound; no Python object outlives the call.
  const bool keyword = py::module_::import("keyword").attr("iskeyword")(attribute).cast<bool>();
  return keyword ? attribute + "_" : attribute;
}

/// The docstring of an attribute: its meaning, unit, range and default, from the schema.
std::string attributeDoc(const ElementSpec& e, const AttributeSpec& a) {
  std::string unit = a.kind == AttrKind::Number || a.kind == AttrKind::NumberList
                         ? siUnit(a.quantity)
                         : std::string();
  std::string d = a.meaning + " (" + e.name + " " + a.name +
                  ").\nUnit: " + (unit.empty() ? std::string("-") : unit);
  if (!a.range.text.empty()) d += ". Range: " + a.range.text;
  if (!a.choices.empty()) {
    d += ". One of:";
    for (const std::string& c : a.choices) d += " " + c;
  }
  d += ". Default: " + (a.required               ? std::string("required")
                        : !a.default_doc.empty() ? a.default_doc
                                                 : a.default_value);
  if (a.applies) d += ". Applies only where the file would write it (see models/README.md)";
  return d + ".";
}

/// An attribute value as a Python object: float, int, str, or a tuple of floats (a tuple has
/// no append(), so an edit in place of a copy cannot be silently lost).
py::object toPython(const AttrValue& v) {
  if (const double* x = std::get_if<double>(&v)) return py::float_(*x);
  if (const int* n = std::get_if<int>(&v)) return py::int_(*n);
  if (const std::string* t = std::get_if<std::string>(&v)) return py::str(*t);
  return py::tuple(py::cast(std::get<std::vector<double>>(v)));
}

bool isNumber(const py::handle& x) {
  return !py::isinstance<py::bool_>(x) && PyNumber_Check(x.ptr()) && !py::isinstance<py::str>(x);
}

/// A Python value as the attribute's value, checked as the loader checks file text: the type
/// (TypeError), the range and the choices (ValueError), SI units.
AttrValue fromPython(const ElementSpec& e, const AttributeSpec& a, const py::handle& x) {
  const std::string what = e.name + " " + a.name;
  const std::string type = py::str(x.get_type().attr("__name__"));
  auto inRange = [&](double v) {
    if (!std::isfinite(v) || !a.range.contains(v))
      throw py::value_error(what + ": " + std::string(py::repr(x)) + " is out of range, expected " +
                            (a.range.text.empty() ? "a finite value" : a.range.text) +
                            (siUnit(a.quantity).empty() ? "" : " (" + siUnit(a.quantity) + ")"));
  };
  switch (a.kind) {
    case AttrKind::Number: {
      if (!isNumber(x)) throw py::type_error(what + ": expected a number, got " + type);
      const double v = x.cast<double>();
      inRange(v);
      return v;
    }
    case AttrKind::Integer: {
      if (py::isinstance<py::bool_>(x) || !py::isinstance<py::int_>(x))
        throw py::type_error(what + ": expected an int, got " + type);
      const long long v = x.cast<long long>();
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw py::value_error(what + ": " + std::to_string(v) + " is out of range");
      inRange(static_cast<double>(v));
      return static_cast<int>(v);
    }
    case AttrKind::Text:
    case AttrKind::Choice: {
      if (!py::isinstance<py::str>(x)) throw py::type_error(what + ": expected a str, got " + type);
      const std::string v = x.cast<std::string>();
      if (a.kind == AttrKind::Choice &&
          std::find(a.choices.begin(), a.choices.end(), v) == a.choices.end()) {
        std::string words;
        for (const std::string& c : a.choices) words += (words.empty() ? "" : ", ") + c;
        throw py::value_error(what + ": " + "'" + v + "'" + " is not one of " + words);
      }
      return v;
    }
    case AttrKind::NumberList: {
      if (py::isinstance<py::str>(x) || !py::isinstance<py::sequence>(x))
        throw py::type_error(what + ": expected a sequence of numbers (" + siUnit(a.quantity) +
                             "), got " + type);
      std::vector<double> v;
      for (const py::handle& item : x.cast<py::sequence>()) {
        if (!isNumber(item))
          throw py::type_error(what + ": " + std::string(py::repr(item)) + " is not a number");
        v.push_back(item.cast<double>());
      }
      return v;
    }
  }
  throw std::logic_error("unknown attribute kind");
}

/// Defines every bound attribute of element `name` on the class of its record R: a property
/// named as in the file (pythonName), with the schema's docstring, read and written in place
/// through the schema's field binding.
template <class R>
py::class_<R> recordClass(py::module_& m, const char* class_name, const char* element) {
  const ElementSpec& e = *findElementSpec(element);
  py::class_<R> cls(
      m, class_name,
      (e.meaning + "\n\nAttributes in SI units, named as in the model file (models/README.md).")
          .c_str());
  for (const AttributeSpec& a : e.attributes) {
    if (!a.field) continue;
    const AttributeSpec* spec = &a;
    const ElementSpec* es = &e;
    cls.def_property(
        pythonName(a.name).c_str(), [spec](const R& r) { return toPython(spec->field.get(&r)); },
        [es, spec](R& r, const py::object& v) { spec->field.set(&r, fromPython(*es, *spec, v)); },
        attributeDoc(e, a).c_str());
  }
  cls.def_readonly("where", &R::where, "where the element was read (file, line, element)");
  return cls;
}

/// Sets the planet count; angles that are the default layout of the old count follow the new
/// one, so a model whose file gave no angles stays consistent.
void setPlanetCount(PlanetaryParams& p, const py::object& N) {
  const ElementSpec& e = *findElementSpec("shearer:planetary");
  const bool follow = p.planet_angles == equallySpacedAngles(p.N);
  e.find("planets")->field.set(&p, fromPython(e, *e.find("planets"), N));
  if (follow) p.planet_angles = equallySpacedAngles(p.N);
}

/// Assigns the planet angles, rad; an empty sequence restores the default layout (equally
/// spaced for the current count), as an absent attribute in a file.
void setPlanetAngles(PlanetaryParams& p, const py::object& angles) {
  const ElementSpec& e = *findElementSpec("shearer:planetary");
  p.planet_angles = std::get<std::vector<double>>(fromPython(e, *e.find("planet_angles"), angles));
  if (p.planet_angles.empty()) p.planet_angles = equallySpacedAngles(p.N);
}

}  // namespace

void bindModel(py::module_& m) {
  g_model_error = PyErr_NewExceptionWithDoc(
      "shearer._shearer.ModelError",
      "An invalid model: attributes file, line (1-based, 0 when unknown), element, attribute "
      "('' for the element as a whole), message (what is wrong) and expected.",
      PyExc_ValueError, nullptr);
  m.attr("ModelError") = py::handle(g_model_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelError& e) {
      py::object inst = py::reinterpret_borrow<py::object>(g_model_error)(e.what());
      inst.attr("file") = e.where.file;
      inst.attr("line") = e.where.line;
      inst.attr("element") = e.where.element;
      inst.attr("attribute") = e.attribute;
      inst.attr("message") = e.problem;
      inst.attr("expected") = e.expected;
      PyErr_SetObject(g_model_error, inst.ptr());
    }
  });

  py::class_<SourceRef>(m, "SourceRef", "Where a value was read from")
      .def_readonly("file", &SourceRef::file, "model file path")
      .def_readonly("line", &SourceRef::line, "1-based line, 0 when not from a file")
      .def_readonly("element", &SourceRef::element, "XML element name");

  py::class_<BodyParams>(m, "BodyParams", "A rigid body on its rotation axis (the URDF part)")
      .def_readwrite("link", &BodyParams::link, "URDF link name")
      .def_readwrite("mass", &BodyParams::mass, "mass, kg")
      .def_readwrite("J", &BodyParams::J, "polar moment of inertia about the axis, kg m^2")
      .def_readwrite("x", &BodyParams::x, "axis position in the housing frame, m")
      .def_readwrite("y", &BodyParams::y, "axis position in the housing frame, m")
      .def_readonly("where", &BodyParams::where);
  py::bind_vector<std::vector<BodyParams>>(m, "BodyList");

  // Each element's class: its attributes from the schema, then the parts that are not
  // attributes (the URDF bodies, the child elements).
  recordClass<MeshParams>(m, "MeshParams", "shearer:mesh");
  recordClass<ToothFaultParams>(m, "ToothFaultParams", "shearer:fault");
  py::bind_vector<std::vector<ToothFaultParams>>(m, "FaultList");
  recordClass<ShaftParams>(m, "ShaftParams", "shearer:shaft");
  recordClass<PlanetaryParams>(m, "PlanetaryParams", "shearer:planetary")
      .def_property(
          "planets", [](const PlanetaryParams& p) { return p.N; }, &setPlanetCount,
          (attributeDoc(*findElementSpec("shearer:planetary"),
                        *findElementSpec("shearer:planetary")->find("planets")) +
           " Angles that are the equally spaced ones (the default) follow a new count, others "
           "are kept (validate() then checks them).")
              .c_str())
      .def_property(
          "planet_angles",
          [](const PlanetaryParams& p) { return toPython(AttrValue(p.planet_angles)); },
          &setPlanetAngles,
          (attributeDoc(*findElementSpec("shearer:planetary"),
                        *findElementSpec("shearer:planetary")->find("planet_angles")) +
           " A tuple: assign a new sequence of numbers, or [] for the default.")
              .c_str())
      .def_readwrite("sun_planet", &PlanetaryParams::sun_planet, "MeshParams, external")
      .def_readwrite("ring_planet", &PlanetaryParams::ring_planet, "MeshParams, internal")
      .def_readwrite("faults", &PlanetaryParams::faults, "FaultList of shearer:fault")
      // The attributes sun, planet, carrier and ring are the links' names; the bodies:
      .def_readwrite("sun_body", &PlanetaryParams::sun, "BodyParams of the sun")
      .def_readwrite("planet_body", &PlanetaryParams::planet, "BodyParams of one planet")
      .def_readwrite("carrier_body", &PlanetaryParams::carrier, "BodyParams of the carrier")
      .def_readwrite("ring_body", &PlanetaryParams::ring, "BodyParams of the ring");
  recordClass<SpurStageParams>(m, "SpurStageParams", "shearer:parallel_stage")
      .def_readwrite("mesh", &SpurStageParams::mesh, "MeshParams");
  py::bind_vector<std::vector<SpurStageParams>>(m, "StageList");
  recordClass<DrumParams>(m, "DrumParams", "shearer:drum")
      .def_readwrite("body", &DrumParams::body, "BodyParams");
  recordClass<CoalParams>(m, "CoalParams", "shearer:coal");
  recordClass<OperatingPoint>(m, "OperatingPoint", "shearer:operating_point");
  recordClass<MotorParams>(m, "MotorParams", "shearer:motor")
      .def_readwrite("body", &MotorParams::body, "BodyParams of the rotor");
  recordClass<DriveParams>(m, "DriveParams", "shearer:drive");

  py::class_<Model>(m, "Model", "A loaded model, SI units (models/README.md)")
      .def_readwrite("name", &Model::name, "URDF robot name")
      .def_readonly("source_file", &Model::source_file, "file it was loaded from")
      .def_readwrite("operating_point", &Model::op, "OperatingPoint (shearer:operating_point)")
      .def_readwrite("motor", &Model::motor, "MotorParams (shearer:motor)")
      .def_readwrite("drive", &Model::drive, "DriveParams (shearer:drive)")
      .def_readwrite("shafts", &Model::shafts, "BodyList: extra bodies of explicit stages")
      .def_readwrite("stages", &Model::stages, "StageList (shearer:parallel_stage)")
      .def_readwrite("input_shaft", &Model::input_shaft, "ShaftParams, motor -> sun")
      .def_readwrite("planetary", &Model::planetary, "PlanetaryParams (shearer:planetary)")
      .def_readwrite("output_shaft", &Model::output_shaft, "ShaftParams, carrier -> drum")
      .def_readwrite("drum", &Model::drum, "DrumParams (shearer:drum)")
      .def_readwrite("coal", &Model::coal, "CoalParams (shearer:coal)")
      .def_property_readonly("total_ratio", &totalRatio, "motor speed / drum speed, -")
      .def("write", &writeFile, py::arg("path"),
           "Writes the resolved model (every default filled in) to path")
      .def("to_string", &writeModel, "The resolved model as URDF text")
      .def("validate", &validate,
           "Checks the model with the loader's rules (after edits); raises ModelError")
      .def("__eq__", &sameModel)
      .def(
          "copy", [](const Model& md) { return Model(md); }, "An independent copy");

  m.def("load_model", &loadFile, py::arg("path"),
        "Loads and validates a model file; raises ModelError, warns for unusual values");
  m.def("load_model_string", &loadString, py::arg("text"), py::arg("name") = "<string>",
        "Loads a model from URDF text; name stands for the file in messages");
}

}  // namespace shearer::python
