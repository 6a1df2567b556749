// The model structs of src/model/model.h as Python classes (SI units, read and write), the
// loader and writer, and ModelError with the file, line, element and attribute.
#include <pybind11/stl_bind.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "model/schema.h"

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

/// Sets the planet count; angles that are the default layout of the old count follow the new
/// one, so a model whose file gave no angles stays consistent.
void setPlanetCount(PlanetaryParams& p, int N) {
  if (p.planet_angles == equallySpacedAngles(p.N)) p.planet_angles = equallySpacedAngles(N);
  p.N = N;
}

/// The planet angles as a tuple, rad: a tuple has no append(), so an edit in place of a copy
/// cannot be silently lost.
py::tuple planetAngles(const PlanetaryParams& p) {
  return py::tuple(py::cast(p.planet_angles));
}

/// Assigns the planet angles from a sequence of numbers, rad; an empty one restores the
/// default layout (equally spaced for the current count), as an absent attribute in a file.
void setPlanetAngles(PlanetaryParams& p, const py::object& angles) {
  if (py::isinstance<py::str>(angles) || !py::isinstance<py::sequence>(angles))
    throw py::type_error("planet_angles: expected a sequence of numbers (rad), got " +
                         std::string(py::str(angles.get_type().attr("__name__"))));
  std::vector<double> v;
  for (const py::handle& a : angles.cast<py::sequence>()) {
    if (py::isinstance<py::bool_>(a) || !PyNumber_Check(a.ptr()))
      throw py::type_error("planet_angles: " + std::string(py::repr(a)) +
                           " is not a number (an angle in rad)");
    v.push_back(a.cast<double>());
  }
  p.planet_angles = v.empty() ? equallySpacedAngles(p.N) : v;
}

const char* driveTypeName(DriveType t) {
  switch (t) {
    case DriveType::Ideal:
      return "ideal";
    case DriveType::Dtc:
      return "dtc";
    case DriveType::Dol:
      return "dol";
  }
  return "";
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

  py::enum_<StiffnessShape>(m, "StiffnessShape", "Shape of the mesh-stiffness wave")
      .value("rectangular", StiffnessShape::Rectangular)
      .value("geometry", StiffnessShape::Geometry);
  py::enum_<DrumPosition>(m, "DrumPosition", "Front or rear drum")
      .value("front", DrumPosition::Front)
      .value("rear", DrumPosition::Rear);
  py::enum_<ChipDepthMode>(m, "ChipDepthMode", "Chip depth from the delayed or the instant speed")
      .value("delayed", ChipDepthMode::Delayed)
      .value("quasi_static", ChipDepthMode::QuasiStatic);
  py::enum_<Connection>(m, "Connection", "Winding connection of the direct-on-line supply")
      .value("star", Connection::Star)
      .value("delta", Connection::Delta);

  py::class_<SourceRef>(m, "SourceRef", "Where a value was read from")
      .def_readonly("file", &SourceRef::file, "model file path")
      .def_readonly("line", &SourceRef::line, "1-based line, 0 when not from a file")
      .def_readonly("element", &SourceRef::element, "XML element name");

  py::class_<BodyParams>(m, "BodyParams", "A rigid body on its rotation axis")
      .def_readwrite("link", &BodyParams::link, "URDF link name")
      .def_readwrite("mass", &BodyParams::mass, "mass, kg")
      .def_readwrite("J", &BodyParams::J, "polar moment of inertia about the axis, kg m^2")
      .def_readwrite("x", &BodyParams::x, "axis position in the housing frame, m")
      .def_readwrite("y", &BodyParams::y, "axis position in the housing frame, m")
      .def_readonly("where", &BodyParams::where);
  py::bind_vector<std::vector<BodyParams>>(m, "BodyList");

  py::class_<ToothBodyParams>(m, "ToothBodyParams", "Gear steel and tooth root")
      .def_readwrite("dedendum", &ToothBodyParams::dedendum, "dedendum coefficient h_f*, -")
      .def_readwrite("E", &ToothBodyParams::E, "Young's modulus, Pa")
      .def_readwrite("nu", &ToothBodyParams::nu, "Poisson's ratio, -");

  py::class_<MeshParams>(m, "MeshParams", "Stiffness, damping, error and backlash of a mesh")
      .def_readwrite("k_single", &MeshParams::k_single, "single-pair stiffness, N/m")
      .def_readwrite("k_double", &MeshParams::k_double, "double-pair stiffness, N/m")
      .def_readwrite("zeta", &MeshParams::zeta, "damping ratio, -")
      .def_readwrite("e_a", &MeshParams::e_a, "profile error amplitude, m")
      .def_readwrite("e_phase", &MeshParams::e_phase, "profile error phase, rad")
      .def_readwrite("backlash", &MeshParams::backlash, "total backlash, m (0: none)")
      .def_readwrite("shape", &MeshParams::shape, "StiffnessShape")
      .def_readonly("where", &MeshParams::where);

  py::class_<ShaftParams>(m, "ShaftParams", "Torsional shaft coupling with a ratio")
      .def_readwrite("from_", &ShaftParams::from, "driving body (link name)")
      .def_readwrite("to", &ShaftParams::to, "driven body (link name)")
      .def_readwrite("ratio", &ShaftParams::ratio, "speed ratio from/to, -")
      .def_readwrite("k", &ShaftParams::k, "torsional stiffness, N m/rad")
      .def_readwrite("c", &ShaftParams::c, "torsional damping, N m s/rad")
      .def_readonly("where", &ShaftParams::where);

  py::class_<PlanetaryParams>(m, "PlanetaryParams", "The planetary stage")
      .def_property(
          "N", [](const PlanetaryParams& p) { return p.N; }, &setPlanetCount,
          "number of planets; planet_angles that are the equally spaced ones (the default) "
          "follow a new count, others are kept (validate() then checks them)")
      .def_readwrite("z_s", &PlanetaryParams::z_s, "sun teeth")
      .def_readwrite("z_p", &PlanetaryParams::z_p, "planet teeth")
      .def_readwrite("z_r", &PlanetaryParams::z_r, "ring teeth")
      .def_readwrite("module", &PlanetaryParams::module, "module, m")
      .def_readwrite("alpha", &PlanetaryParams::alpha, "pressure angle, rad")
      .def_readwrite("face_width", &PlanetaryParams::face_width, "face width, m")
      .def_readwrite("addendum", &PlanetaryParams::addendum, "addendum coefficient h_a*, -")
      .def_readwrite("teeth", &PlanetaryParams::teeth, "ToothBodyParams of the three gears")
      .def_readwrite("r_bore_sun", &PlanetaryParams::r_bore_sun, "sun bore radius, m")
      .def_readwrite("r_bore_planet", &PlanetaryParams::r_bore_planet, "planet bore radius, m")
      .def_readwrite("r_rim_ring", &PlanetaryParams::r_rim_ring, "ring rim outer radius, m")
      .def_property("planet_angles", &planetAngles, &setPlanetAngles,
                    "planet angles phi_n, rad: a tuple (read-only in place; assign a new "
                    "sequence of numbers, or [] for the default, equally spaced for N)")
      .def_readwrite("gamma_rs", &PlanetaryParams::gamma_rs,
                     "sun/ring mesh phase offset, cycles in [0, 1)")
      .def_readwrite("sun_planet", &PlanetaryParams::sun_planet, "MeshParams, external")
      .def_readwrite("ring_planet", &PlanetaryParams::ring_planet, "MeshParams, internal")
      .def_readwrite("k_r", &PlanetaryParams::k_r, "ring support stiffness, N m/rad")
      .def_readwrite("c_r", &PlanetaryParams::c_r, "ring support damping, N m s/rad")
      .def_readwrite("sun", &PlanetaryParams::sun, "BodyParams")
      .def_readwrite("planet", &PlanetaryParams::planet, "BodyParams of one planet")
      .def_readwrite("carrier", &PlanetaryParams::carrier, "BodyParams")
      .def_readwrite("ring", &PlanetaryParams::ring, "BodyParams")
      .def_readonly("where", &PlanetaryParams::where);

  py::class_<SpurStageParams>(m, "SpurStageParams", "An explicit parallel-axis spur pair")
      .def_readwrite("name", &SpurStageParams::name)
      .def_readwrite("driver", &SpurStageParams::driver, "driving gear's link name")
      .def_readwrite("driven", &SpurStageParams::driven, "driven gear's link name")
      .def_readwrite("z_1", &SpurStageParams::z_1, "driver teeth")
      .def_readwrite("z_2", &SpurStageParams::z_2, "driven teeth")
      .def_readwrite("module", &SpurStageParams::module, "module, m")
      .def_readwrite("alpha", &SpurStageParams::alpha, "pressure angle, rad")
      .def_readwrite("face_width", &SpurStageParams::face_width, "face width, m")
      .def_readwrite("addendum", &SpurStageParams::addendum, "addendum coefficient, -")
      .def_readwrite("teeth", &SpurStageParams::teeth, "ToothBodyParams of both gears")
      .def_readwrite("r_bore_1", &SpurStageParams::r_bore_1, "driver bore radius, m")
      .def_readwrite("r_bore_2", &SpurStageParams::r_bore_2, "driven bore radius, m")
      .def_readwrite("phase", &SpurStageParams::phase, "mesh cycle phase, cycles in [0, 1)")
      .def_readwrite("mesh", &SpurStageParams::mesh, "MeshParams")
      .def_readonly("where", &SpurStageParams::where);
  py::bind_vector<std::vector<SpurStageParams>>(m, "StageList");

  py::class_<DrumParams>(m, "DrumParams", "The cutting drum and its Goktan load law")
      .def_readwrite("body", &DrumParams::body, "BodyParams")
      .def_readwrite("D", &DrumParams::D, "pick-tip diameter, m")
      .def_readwrite("N_l", &DrumParams::N_l, "transversal pick lines")
      .def_readwrite("m_l", &DrumParams::m_l, "picks in one transversal line")
      .def_readwrite("alpha_a", &DrumParams::alpha_a, "pick attack angle, rad")
      .def_readwrite("psi", &DrumParams::psi, "pick-coal friction angle, rad")
      .def_readwrite("position", &DrumParams::position, "DrumPosition")
      .def_readwrite("H", &DrumParams::H, "seam height, m (rear drum)")
      .def_readwrite("chip_depth", &DrumParams::chip_depth, "ChipDepthMode")
      .def_readwrite("kappa", &DrumParams::kappa, "random load fluctuation, relative RMS, -")
      .def_readwrite("fluct_bandwidth", &DrumParams::fluct_bandwidth,
                     "bandwidth of the fluctuation, Hz")
      .def_readonly("where", &DrumParams::where);

  py::class_<CoalParams>(m, "CoalParams", "Coal seam strengths")
      .def_readwrite("sigma_t_hard", &CoalParams::sigma_t_hard, "hard seam tensile strength, Pa")
      .def_readwrite("sigma_t_soft", &CoalParams::sigma_t_soft, "soft seam tensile strength, Pa")
      .def_readonly("where", &CoalParams::where);

  py::class_<OperatingPoint>(m, "OperatingPoint", "The operating point the model declares")
      .def_readwrite("w_m", &OperatingPoint::w_m, "motor speed, rad/s")
      .def_readwrite("v_q", &OperatingPoint::v_q, "haul speed, m/s")
      .def_readwrite("hard", &OperatingPoint::hard, "hard seam (True) or soft")
      .def_readonly("where", &OperatingPoint::where);

  py::class_<MotorParams>(m, "MotorParams", "Squirrel-cage induction machine")
      .def_readwrite("body", &MotorParams::body, "BodyParams of the rotor")
      .def_readwrite("R_s", &MotorParams::R_s, "stator resistance, ohm")
      .def_readwrite("R_r", &MotorParams::R_r, "rotor resistance, ohm")
      .def_readwrite("L_ls", &MotorParams::L_ls, "stator leakage inductance, H")
      .def_readwrite("L_lr", &MotorParams::L_lr, "rotor leakage inductance, H")
      .def_readwrite("L_m", &MotorParams::L_m, "magnetising inductance, H")
      .def_readwrite("p", &MotorParams::p, "pole pairs")
      .def_readwrite("P_rated", &MotorParams::P_rated, "rated power, W")
      .def_readwrite("V_rated", &MotorParams::V_rated, "rated RMS line-line voltage, V")
      .def_readwrite("f_rated", &MotorParams::f_rated, "rated frequency, Hz")
      .def_readwrite("I_rated", &MotorParams::I_rated, "rated RMS current, A")
      .def_readonly("where", &MotorParams::where);

  py::class_<IdealDriveParams>(m, "IdealDriveParams", "The ideal speed source (PI)")
      .def(py::init<>())
      .def_readwrite("Kp", &IdealDriveParams::Kp, "N m s/rad")
      .def_readwrite("Ki", &IdealDriveParams::Ki, "N m/rad")
      .def_readwrite("T_max", &IdealDriveParams::T_max, "torque limit, N m (0: unlimited)");
  py::class_<DtcDriveParams>(m, "DtcDriveParams", "The DTC inverter")
      .def(py::init<>())
      .def_readwrite("V_dc", &DtcDriveParams::V_dc, "DC link voltage, V")
      .def_readwrite("T_s", &DtcDriveParams::T_s, "DTC sampling period, s")
      .def_readwrite("T_speed", &DtcDriveParams::T_speed, "speed loop period, s")
      .def_readwrite("d_psi", &DtcDriveParams::d_psi, "flux hysteresis half band, Wb")
      .def_readwrite("d_T", &DtcDriveParams::d_T, "torque hysteresis half band, N m")
      .def_readwrite("psi_ref", &DtcDriveParams::psi_ref, "stator flux reference, Wb")
      .def_readwrite("w_base", &DtcDriveParams::w_base, "base speed (mechanical), rad/s")
      .def_readwrite("Kp", &DtcDriveParams::Kp, "speed PI gain, N m s/rad")
      .def_readwrite("Ki", &DtcDriveParams::Ki, "speed PI integral gain, N m/rad")
      .def_readwrite("T_max", &DtcDriveParams::T_max, "torque reference limit, N m")
      .def_readwrite("ramp_max", &DtcDriveParams::ramp_max, "speed reference rate limit, rad/s^2")
      .def_readwrite("true_flux", &DtcDriveParams::true_flux, "use the machine's true flux");
  py::class_<DolDriveParams>(m, "DolDriveParams", "The grid, direct on line")
      .def(py::init<>())
      .def_readwrite("V_line", &DolDriveParams::V_line, "RMS line-line voltage, V")
      .def_readwrite("f_grid", &DolDriveParams::f_grid, "grid frequency, Hz")
      .def_readwrite("connection", &DolDriveParams::connection, "Connection")
      .def_readwrite("t_on", &DolDriveParams::t_on, "switch-on time, s");

  py::class_<DriveParams>(m, "DriveParams",
                          "The drive: type 'ideal', 'dtc' or 'dol'; assigning dtc or dol "
                          "selects that kind")
      .def_property_readonly("type", [](const DriveParams& d) { return driveTypeName(d.type()); })
      .def_readwrite("ideal", &DriveParams::ideal, "IdealDriveParams (always present)")
      .def_property(
          "dtc",
          [](DriveParams& d) -> DtcDriveParams* { return std::get_if<DtcDriveParams>(&d.kind); },
          [](DriveParams& d, const DtcDriveParams& p) { d.kind = p; },
          py::return_value_policy::reference_internal, "DtcDriveParams, None for another kind")
      .def_property(
          "dol",
          [](DriveParams& d) -> DolDriveParams* { return std::get_if<DolDriveParams>(&d.kind); },
          [](DriveParams& d, const DolDriveParams& p) { d.kind = p; },
          py::return_value_policy::reference_internal, "DolDriveParams, None for another kind")
      .def(
          "select_ideal", [](DriveParams& d) { d.kind = IdealDriveKind{}; },
          "Selects the ideal speed source")
      .def_readonly("where", &DriveParams::where);

  py::class_<Model>(m, "Model", "A loaded model, SI units (models/README.md)")
      .def_readwrite("name", &Model::name, "URDF robot name")
      .def_readonly("source_file", &Model::source_file, "file it was loaded from")
      .def_readwrite("motor", &Model::motor, "MotorParams")
      .def_readwrite("drive", &Model::drive, "DriveParams")
      .def_readwrite("shafts", &Model::shafts, "BodyList: extra bodies of explicit stages")
      .def_readwrite("stages", &Model::stages, "StageList: explicit parallel stages")
      .def_readwrite("input_shaft", &Model::input_shaft, "ShaftParams, motor -> sun")
      .def_readwrite("planetary", &Model::planetary, "PlanetaryParams")
      .def_readwrite("output_shaft", &Model::output_shaft, "ShaftParams, carrier -> drum")
      .def_readwrite("drum", &Model::drum, "DrumParams")
      .def_readwrite("coal", &Model::coal, "CoalParams")
      .def_readwrite("op", &Model::op, "OperatingPoint")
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
