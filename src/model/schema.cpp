// The schema of the extension elements: names, units, defaults and ranges, the single source
// the loader, the writer and models/README.md follow.
#include "model/schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "forces/constants.h"
#include "model/gear_geometry.h"

namespace shearer {

const char* const kShearerNamespace = "urn:shearer-sim:model:1";

namespace {

// ---- schema construction helpers -------------------------------------------------------------

Range positive() {
  return {0, std::numeric_limits<double>::infinity(), true, false, "> 0"};
}
Range nonNegative() {
  return {0, std::numeric_limits<double>::infinity(), false, false, ">= 0"};
}
Range atLeastOne() {
  return {1, std::numeric_limits<double>::infinity(), false, false, ">= 1"};
}
Range planetCount() {
  return {1, kMaxPlanets, false, false, "in [1, " + std::to_string(kMaxPlanets) + "]"};
}
Range cycle() {
  return {0, 1, false, true, "in [0, 1)"};
}
Range anyValue() {
  return {};
}
Range dedendumRange() {
  return {1.0, 1.5, false, false, "in [1, 1.5]"};
}
Range poissonRange() {
  return {0.0, 0.5, false, true, "in [0, 0.5)"};
}
Range powerExponentRange() {
  return {0.0, 4.0, true, false, "in (0, 4]"};
}
Range variationRange() {
  return {0.0, 1.0, false, true, "in [0, 1)"};
}

Range openDegrees(double hi_deg) {
  std::ostringstream s;
  s << "0 < value < " << hi_deg << " deg";
  return {0, hi_deg * kRadPerDeg, true, true, s.str()};
}
Range halfOpenDegrees(double hi_deg) {
  std::ostringstream s;
  s << "0 <= value < " << hi_deg << " deg";
  return {0, hi_deg * kRadPerDeg, false, true, s.str()};
}

AttributeSpec required(std::string name, Quantity q, Range r, std::string meaning) {
  AttributeSpec a;
  a.name = std::move(name);
  a.kind = AttrKind::Number;
  a.quantity = q;
  a.required = true;
  a.range = std::move(r);
  a.meaning = std::move(meaning);
  return a;
}

AttributeSpec optional(std::string name, Quantity q, std::string def, Range r,
                       std::string meaning) {
  AttributeSpec a = required(std::move(name), q, std::move(r), std::move(meaning));
  a.required = false;
  a.default_value = std::move(def);
  return a;
}

AttributeSpec derived(std::string name, Quantity q, std::string doc, Range r, std::string meaning) {
  AttributeSpec a = optional(std::move(name), q, "", std::move(r), std::move(meaning));
  a.default_doc = std::move(doc);
  return a;
}

AttributeSpec integer(std::string name, Range r, std::string meaning) {
  AttributeSpec a =
      required(std::move(name), Quantity::Dimensionless, std::move(r), std::move(meaning));
  a.kind = AttrKind::Integer;
  return a;
}

AttributeSpec text(std::string name, std::string def, std::string meaning) {
  AttributeSpec a;
  a.name = std::move(name);
  a.kind = AttrKind::Text;
  a.required = def.empty();
  a.default_value = std::move(def);
  a.meaning = std::move(meaning);
  return a;
}

AttributeSpec choice(std::string name, std::vector<std::string> choices, std::string def,
                     std::string meaning) {
  AttributeSpec a;
  a.name = std::move(name);
  a.kind = AttrKind::Choice;
  a.required = def.empty();
  a.default_value = std::move(def);
  a.choices = std::move(choices);
  a.meaning = std::move(meaning);
  return a;
}

AttributeSpec bind(AttributeSpec a, FieldBinding f) {
  a.field = std::move(f);
  return a;
}

// `a`, required when `when` holds of the record read so far, for the reason `why`.
AttributeSpec requiredWhen(AttributeSpec a, RecordTest when, std::string why) {
  a.required_when = std::move(when);
  a.required_why = std::move(why);
  return a;
}

// `a`, belonging to the record only when `when` holds (neither written nor compared else).
AttributeSpec appliesWhen(AttributeSpec a, RecordTest when) {
  a.applies = std::move(when);
  return a;
}

AttributeSpec withRangeDoc(AttributeSpec a, std::string range_doc) {
  a.range_doc = std::move(range_doc);
  return a;
}

AttributeSpec withDerived(AttributeSpec a, DerivedDefault f) {
  a.derive = std::move(f);
  return a;
}

// The set_where of an element whose record is R.
template <class R>
std::function<void(void*, const SourceRef&)> whereOf() {
  return [](void* r, const SourceRef& w) { static_cast<R*>(r)->where = w; };
}

// The record accessor of an element whose record is the Model member `part`.
template <class R>
std::function<void*(Model&)> singleOf(R Model::*part) {
  return [=](Model& m) -> void* { return &(m.*part); };
}

// The teeth of a gear pair or stage, shared by shearer:planetary and shearer:parallel_stage:
// module, pressure angle, face width and addendum of a record R, then the root and steel of
// the mesh stiffness from the geometry (docs/tvms.md) in its ToothBodyParams `teeth`.
template <class R>
std::vector<AttributeSpec> toothAttributes() {
  return {
      bind(required("module", Quantity::Length, positive(), "module m"), field<R>(&R::module)),
      bind(optional("pressure_angle", Quantity::Angle, "20 deg", openDegrees(45),
                    "pressure angle alpha"),
           field<R>(&R::alpha)),
      bind(required("face_width", Quantity::Length, positive(), "face width b"),
           field<R>(&R::face_width)),
      bind(optional("addendum", Quantity::Dimensionless, "1", positive(),
                    "addendum coefficient h_a* (tip radius r + h_a* m)"),
           field<R>(&R::addendum)),
      bind(optional("dedendum", Quantity::Dimensionless, "1.25", dedendumRange(),
                    "dedendum coefficient h_f* (root radius r - h_f* m; ring r + h_f* m)"),
           field<R>(&R::teeth, &ToothBodyParams::dedendum)),
      bind(optional("youngs_modulus", Quantity::Stress, "206.8 GPa", positive(),
                    "Young's modulus E of the gear steel"),
           field<R>(&R::teeth, &ToothBodyParams::E)),
      bind(optional("poisson_ratio", Quantity::Dimensionless, "0.3", poissonRange(),
                    "Poisson's ratio nu of the gear steel"),
           field<R>(&R::teeth, &ToothBodyParams::nu)),
  };
}

// The bore radius `member` of a record R, by default half the root radius of the gear with
// `teeth` teeth.
template <class R>
AttributeSpec boreRadius(std::string name, int R::*teeth, double R::*member, std::string doc,
                         std::string meaning) {
  AttributeSpec a = bind(
      derived(std::move(name), Quantity::Length, std::move(doc), positive(), std::move(meaning)),
      field<R>(member));
  return withDerived(a, derivedFrom<R>([teeth](const R& g, const Model&) -> AttrValue {
                       return 0.5 * rootRadius(g.module, g.*teeth, g.teeth.dedendum, false);
                     }));
}

std::vector<AttributeSpec> meshAttributes() {
  using R = MeshParams;
  AttributeSpec kind = choice("kind", {"sun_planet", "ring_planet", "external"}, "",
                              "which mesh: sun_planet or ring_planet inside "
                              "shearer:planetary (one of each), external inside "
                              "shearer:parallel_stage");
  kind.required = false;
  kind.default_doc = "required in shearer:planetary; external in shearer:parallel_stage";
  return {
      kind,
      bind(required("k_single", Quantity::LinearStiffness, positive(),
                    "mesh stiffness with one tooth pair in contact, along the line of action"),
           field<R>(&R::k_single)),
      bind(required("k_double", Quantity::LinearStiffness, positive(),
                    "mesh stiffness with two tooth pairs in contact; >= k_single"),
           field<R>(&R::k_double)),
      bind(optional("damping_ratio", Quantity::Dimensionless, "0.07", nonNegative(),
                    "mesh damping ratio zeta; c = 2 zeta sqrt(k_mean m_e) (docs/theory.md "
                    "section 3.2)"),
           field<R>(&R::zeta)),
      bind(optional("profile_error", Quantity::Length, "3 um", nonNegative(),
                    "amplitude e_a of the profile error e = e_a sin(2 pi xi + phase)"),
           field<R>(&R::e_a)),
      bind(optional("profile_error_phase", Quantity::Angle, "0 rad", anyValue(),
                    "phase of the profile error"),
           field<R>(&R::e_phase)),
      bind(optional("backlash", Quantity::Length, "0 m", nonNegative(),
                    "total backlash b along the line of action (0: no dead band)"),
           field<R>(&R::backlash)),
      bind(choice("shape", {"rectangular", "geometry"}, "rectangular",
                  "stiffness over the mesh cycle: `rectangular`, k_double for frac(xi) < eps - "
                  "1, else k_single; `geometry`, the mesh stiffness of the tooth geometry "
                  "(docs/tvms.md), k_single and k_double then unused"),
           choiceField<R>({"rectangular", "geometry"}, &R::shape)),
  };
}

ElementSpec operatingPointElement() {
  using R = OperatingPoint;
  return {"shearer:operating_point",
          "robot",
          "exactly one",
          "The operating point the model declares: where steady_cut runs and scenarios "
          "start.",
          {
              bind(required("motor_speed", Quantity::AngularSpeed, positive(),
                            "motor speed w_m (the drive's speed reference)"),
                   field<R>(&R::w_m)),
              bind(required("haul_speed", Quantity::LinearSpeed, nonNegative(),
                            "haul speed v_q of the shearer along the face"),
                   field<R>(&R::v_q)),
              // hard = true: the words in the order of the bool's values.
              bind(choice("seam", {"hard", "soft"}, "hard",
                          "which coal strength of shearer:coal is cut"),
                   choiceField<R>({"soft", "hard"}, &R::hard)),
          },
          whereOf<R>(),
          singleOf(&Model::op)};
}

ElementSpec motorElement() {
  using R = MotorParams;
  return {"shearer:motor",
          "robot",
          "exactly one",
          "Squirrel-cage induction motor (docs/theory.md section 5), rotor quantities referred "
          "to the stator. The rotor's inertia is the URDF link named by `link` (with no "
          "explicit stages it includes the lumped parallel stages).",
          {
              bind(text("link", "motor", "URDF link of the rotor"),
                   field<R>(&R::body, &BodyParams::link)),
              bind(required("R_s", Quantity::Resistance, positive(), "stator resistance"),
                   field<R>(&R::R_s)),
              bind(required("R_r", Quantity::Resistance, positive(),
                            "rotor resistance referred to the stator"),
                   field<R>(&R::R_r)),
              bind(required("L_ls", Quantity::Inductance, positive(), "stator leakage inductance"),
                   field<R>(&R::L_ls)),
              bind(required("L_lr", Quantity::Inductance, positive(),
                            "rotor leakage inductance referred to the stator"),
                   field<R>(&R::L_lr)),
              bind(required("L_m", Quantity::Inductance, positive(), "magnetising inductance"),
                   field<R>(&R::L_m)),
              bind(integer("pole_pairs", atLeastOne(), "pole pairs p"), field<R>(&R::p)),
              bind(required("rated_power", Quantity::Power, positive(),
                            "rated mechanical power (informative)"),
                   field<R>(&R::P_rated)),
              bind(required("rated_voltage", Quantity::Voltage, positive(),
                            "rated RMS line-to-line voltage"),
                   field<R>(&R::V_rated)),
              bind(optional("rated_frequency", Quantity::Frequency, "50 Hz", positive(),
                            "rated supply frequency"),
                   field<R>(&R::f_rated)),
              bind(required("rated_current", Quantity::Current, positive(),
                            "rated RMS line current (the default allowable current)"),
                   field<R>(&R::I_rated)),
          },
          whereOf<R>(),
          singleOf(&Model::motor)};
}

ElementSpec driveElement() {
  using R = DriveParams;
  const RecordTest dtc = on<R>([](const R& d) { return d.type == DriveType::Dtc; });
  const RecordTest dol = on<R>([](const R& d) { return d.type == DriveType::Dol; });
  const std::string for_dtc = "required for type=\"dtc\"";
  // A DTC attribute: read and checked whatever the type, kept for type dtc.
  auto dtcAttr = [&](AttributeSpec a, double DtcParams::*member) {
    return appliesWhen(bind(std::move(a), field<R>(&R::dtc, member)), dtc);
  };
  auto gain = [&](AttributeSpec a, double DtcParams::*member) {
    return requiredWhen(dtcAttr(std::move(a), member), dtc, for_dtc);
  };
  const DerivedDefault zero = [](const void*, const Model&) -> AttrValue { return 0.0; };
  // torque_max limits the DTC torque reference and the ideal source alike.
  AttributeSpec torque_max = requiredWhen(
      withDerived(derived("torque_max", Quantity::Torque, "required for dtc and ideal; otherwise 0",
                          nonNegative(),
                          "torque reference limit +-T_max of the DTC and of the ideal drive"),
                  zero),
      on<R>([](const R& d) { return d.type != DriveType::Dol; }),
      "required for type=\"dtc\" and type=\"ideal\"");
  torque_max.field.set = [](void* r, const AttrValue& v) {
    R& d = *static_cast<R*>(r);
    d.dtc.T_max = d.ideal.T_max = std::get<double>(v);
  };
  torque_max.field.get = [](const void* r) -> AttrValue {
    const R& d = *static_cast<const R*>(r);
    return d.type == DriveType::Dtc ? d.dtc.T_max : d.ideal.T_max;
  };
  auto dolAttr = [&](AttributeSpec a, FieldBinding f) {
    return appliesWhen(bind(std::move(a), std::move(f)), dol);
  };
  return {
      "shearer:drive",
      "robot",
      "exactly one",
      "The supply of the motor: `ideal` (a PI torque source on the motor speed), `dtc` (the "
      "DTC inverter of docs/theory.md section 6) or `dol` (the grid, direct on line, "
      "docs/theory.md section 5). The attributes of the other types may stay in the file, "
      "so a change of type needs no other edit: they are checked, and the loaded model "
      "keeps the selected type's (and the ideal gains, which a scenario's `--drive ideal` "
      "uses whatever the type).",
      {
          bind(choice("type", {"ideal", "dtc", "dol"}, "", "which supply drives the motor"),
               choiceField<R>({"ideal", "dtc", "dol"}, &R::type)),
          withDerived(dtcAttr(derived("V_dc", Quantity::Voltage,
                                      "3 sqrt(2) / pi x rated_voltage (six-pulse diode bridge)",
                                      positive(), "DC link voltage of the inverter"),
                              &DtcParams::V_dc),
                      [](const void*, const Model& m) -> AttrValue {
                        return 3 * std::sqrt(2.0) / kPi * m.motor.V_rated;
                      }),
          dtcAttr(optional("T_s", Quantity::Time, formatNumber(kDefaultDtcPeriod * 1e6) + " us",
                           positive(), "DTC sampling period"),
                  &DtcParams::T_s),
          dtcAttr(optional("speed_period", Quantity::Time, "100 us", positive(),
                           "speed-loop period of the DTC drive"),
                  &DtcParams::T_speed),
          withDerived(gain(derived("flux_band", Quantity::Flux, "required for dtc; otherwise 0",
                                   nonNegative(), "flux hysteresis half band d_psi (> 0 for dtc)"),
                           &DtcParams::d_psi),
                      zero),
          withDerived(gain(derived("torque_band", Quantity::Torque, "required for dtc; otherwise 0",
                                   nonNegative(), "torque hysteresis half band d_T (> 0 for dtc)"),
                           &DtcParams::d_T),
                      zero),
          withDerived(
              dtcAttr(derived("flux_ref", Quantity::Flux,
                              "rated stator flux sqrt(2/3) rated_voltage / (2 pi "
                              "rated_frequency)",
                              positive(), "stator flux reference psi_ref up to the base speed"),
                      &DtcParams::psi_ref),
              [](const void*, const Model& m) -> AttrValue {
                return std::sqrt(2.0 / 3.0) * m.motor.V_rated / (2 * kPi * m.motor.f_rated);
              }),
          withDerived(
              dtcAttr(
                  derived("base_speed", Quantity::AngularSpeed,
                          "synchronous speed 2 pi rated_frequency / pole_pairs", positive(),
                          "mechanical speed above which the flux reference falls as w_base / w"),
                  &DtcParams::w_base),
              [](const void*, const Model& m) -> AttrValue {
                return 2 * kPi * m.motor.f_rated / m.motor.p;
              }),
          withDerived(gain(derived("Kp", Quantity::TorsionalDamping,
                                   "required for dtc; otherwise 0", nonNegative(),
                                   "speed PI proportional gain of the DTC drive (> 0 for dtc)"),
                           &DtcParams::Kp),
                      zero),
          withDerived(
              gain(derived("Ki", Quantity::TorsionalStiffness, "required for dtc; otherwise 0",
                           nonNegative(), "speed PI integral gain of the DTC drive"),
                   &DtcParams::Ki),
              zero),
          torque_max,
          dtcAttr(optional("ramp_max", Quantity::AngularAcceleration, "1000 rpm/s", positive(),
                           "rate limit of the speed reference"),
                  &DtcParams::ramp_max),
          appliesWhen(bind(choice("flux_source", {"estimator", "true"}, "estimator",
                                  "DTC flux from the voltage-model estimator or the machine's "
                                  "true flux"),
                           choiceField<R>({"estimator", "true"}, &R::dtc, &DtcParams::true_flux)),
                      dtc),
          bind(optional("ideal_Kp", Quantity::TorsionalDamping, "2000 N*m*s/rad", nonNegative(),
                        "proportional gain of the ideal drive"),
               field<R>(&R::ideal, &IdealDriveLaw::Kp)),
          bind(optional("ideal_Ki", Quantity::TorsionalStiffness, "1e5 N*m/rad", nonNegative(),
                        "integral gain of the ideal drive"),
               field<R>(&R::ideal, &IdealDriveLaw::Ki)),
          withDerived(
              dolAttr(derived("dol_voltage", Quantity::Voltage, "rated_voltage of shearer:motor",
                              positive(), "RMS line-to-line grid voltage of the dol supply"),
                      field<R>(&R::grid, &GridSupply::V_line_rms)),
              [](const void*, const Model& m) -> AttrValue { return m.motor.V_rated; }),
          withDerived(dolAttr(derived("dol_frequency", Quantity::Frequency,
                                      "rated_frequency of shearer:motor", positive(),
                                      "grid frequency of the dol supply"),
                              field<R>(&R::grid, &GridSupply::f)),
                      [](const void*, const Model& m) -> AttrValue { return m.motor.f_rated; }),
          dolAttr(choice("connection", {"star", "delta"}, "star", "winding connection on the grid"),
                  choiceField<R>({"star", "delta"}, &R::grid, &GridSupply::connection)),
          dolAttr(optional("switch_on", Quantity::Time, "0 s", nonNegative(),
                           "time the dol supply is switched on"),
                  field<R>(&R::grid, &GridSupply::t_on)),
          dolAttr(optional("switch_on_phase", Quantity::Angle, "0 deg", anyValue(),
                           "angle of the line-a voltage at switch-on; it sets the DC part of "
                           "the inrush current"),
                  field<R>(&R::grid, &GridSupply::phase_on)),
      },
      whereOf<R>(),
      singleOf(&Model::drive)};
}

ElementSpec shaftElement() {
  using R = ShaftParams;
  AttributeSpec from = bind(text("from", "", "driving body of the coupling"), field<R>(&R::from));
  from.required = false;
  from.default_doc =
      "input: the driven link of the last shearer:parallel_stage, or the motor link; "
      "output: the carrier link";
  AttributeSpec to = bind(text("to", "", "driven body of the coupling"), field<R>(&R::to));
  to.required = false;
  to.default_doc = "input: the sun link; output: the drum link";
  return {"shearer:shaft",
          "robot",
          "exactly two: name=\"input\" and name=\"output\"",
          "Torsional shaft coupling e = theta_from - ratio theta_to, T = k e + c de/dt "
          "(docs/theory.md section 2). `input`: motor (or last explicit stage) to sun; "
          "`output`: carrier to drum.",
          {
              choice("name", {"input", "output"}, "", "which shaft"),
              from,
              to,
              bind(optional("ratio", Quantity::Dimensionless, "1", positive(),
                            "speed ratio from/to: i_mp for the lumped input shaft; "
                            "must be 1 for the output shaft"),
                   field<R>(&R::ratio)),
              bind(required("stiffness", Quantity::TorsionalStiffness, positive(),
                            "torsional stiffness k (for input: referred to the from side)"),
                   field<R>(&R::k)),
              bind(optional("damping", Quantity::TorsionalDamping, "0 N*m*s/rad", nonNegative(),
                            "torsional damping c"),
                   field<R>(&R::c)),
          },
          whereOf<R>(),
          nullptr};
}

ElementSpec planetaryElement() {
  using R = PlanetaryParams;
  AttributeSpec angles;
  angles.name = "planet_angles";
  angles.kind = AttrKind::NumberList;
  angles.quantity = Quantity::Angle;
  angles.default_doc = "equally spaced, 2 pi (n - 1) / N";
  angles.range = anyValue();
  angles.meaning =
      "angle phi_n of each planet centre on the carrier, one per planet, e.g. "
      "\"0 90 180 270 deg\"";
  angles.field = field<R>(&R::planet_angles);
  angles.derive = derivedFrom<R>(
      [](const R& p, const Model&) -> AttrValue { return equallySpacedAngles(p.N); });
  AttributeSpec ring_rim =
      bind(derived("ring_rim_radius", Quantity::Length, "the ring's root radius + 4 module",
                   positive(), "outer radius of the ring's rim, above its root circle"),
           field<R>(&R::r_rim_ring));
  ring_rim.derive = derivedFrom<R>([](const R& p, const Model&) -> AttrValue {
    return rootRadius(p.module, p.z_r, p.teeth.dedendum, true) + 4 * p.module;
  });
  std::vector<AttributeSpec> a = {
      bind(integer("planets", planetCount(), "number of planets N"), field<R>(&R::N)),
      bind(integer("sun_teeth", atLeastOne(), "sun teeth z_s"), field<R>(&R::z_s)),
      bind(integer("planet_teeth", atLeastOne(), "planet teeth z_p"), field<R>(&R::z_p)),
      bind(integer("ring_teeth", atLeastOne(), "ring teeth z_r = z_s + 2 z_p"), field<R>(&R::z_r)),
  };
  for (AttributeSpec& t : toothAttributes<R>()) a.push_back(std::move(t));
  a.push_back(boreRadius<R>("sun_bore_radius", &R::z_s, &R::r_bore_sun,
                            "half the sun's root radius",
                            "bore (hub) radius of the sun, below its root circle"));
  a.push_back(boreRadius<R>("planet_bore_radius", &R::z_p, &R::r_bore_planet,
                            "half the planet's root radius",
                            "bore radius of a planet, below its root circle"));
  a.push_back(ring_rim);
  a.push_back(angles);
  a.push_back(bind(optional("ring_phase", Quantity::Dimensionless, "0", cycle(),
                            "sun/ring mesh phase offset gamma_rs, in mesh cycles"),
                   field<R>(&R::gamma_rs)));
  a.push_back(
      bind(text("sun", "sun", "URDF link of the sun"), field<R>(&R::sun, &BodyParams::link)));
  a.push_back(bind(text("planet", "planet", "URDF link of the planet template"),
                   field<R>(&R::planet, &BodyParams::link)));
  a.push_back(bind(text("carrier", "carrier", "URDF link of the carrier"),
                   field<R>(&R::carrier, &BodyParams::link)));
  a.push_back(
      bind(text("ring", "ring", "URDF link of the ring"), field<R>(&R::ring, &BodyParams::link)));
  a.push_back(bind(required("ring_support_stiffness", Quantity::TorsionalStiffness, positive(),
                            "torsional stiffness k_r of the ring support to the housing"),
                   field<R>(&R::k_r)));
  a.push_back(bind(optional("ring_support_damping", Quantity::TorsionalDamping, "0 N*m*s/rad",
                            nonNegative(), "torsional damping c_r of the ring support"),
                   field<R>(&R::c_r)));
  return {"shearer:planetary",
          "robot",
          "exactly one",
          "The planetary stage: sun input, carrier output, ring held by a torsional support. "
          "Contains one shearer:mesh kind=\"sun_planet\" and one kind=\"ring_planet\". The "
          "URDF has ONE planet link (the template, child of the carrier); `planets` sets how "
          "many there are.",
          std::move(a),
          whereOf<R>(),
          singleOf(&Model::planetary)};
}

// The name of a parallel stage: a name, no link, unique among the stages.
AttributeSpec stageName() {
  AttributeSpec a = withRangeDoc(bind(text("name", "", "unique name of the stage"),
                                      field<SpurStageParams>(&SpurStageParams::name)),
                                 "unique");
  a.unit_doc = "name";
  return a;
}

ElementSpec parallelStageElement() {
  using R = SpurStageParams;
  std::vector<AttributeSpec> a = {
      stageName(),
      bind(text("driver", "", "URDF link of the driving gear's body"), field<R>(&R::driver)),
      bind(text("driven", "", "URDF link of the driven gear's body"), field<R>(&R::driven)),
      bind(integer("driver_teeth", atLeastOne(), "driver teeth z_1"), field<R>(&R::z_1)),
      bind(integer("driven_teeth", atLeastOne(), "driven teeth z_2"), field<R>(&R::z_2)),
  };
  for (AttributeSpec& t : toothAttributes<R>()) a.push_back(std::move(t));
  a.push_back(boreRadius<R>("driver_bore_radius", &R::z_1, &R::r_bore_1,
                            "half the driver's root radius",
                            "bore radius of the driving gear, below its root circle"));
  a.push_back(boreRadius<R>("driven_bore_radius", &R::z_2, &R::r_bore_2,
                            "half the driven gear's root radius",
                            "bore radius of the driven gear, below its root circle"));
  a.push_back(bind(optional("phase", Quantity::Dimensionless, "0", cycle(),
                            "mesh cycle phase at zero angles, in mesh cycles"),
                   field<R>(&R::phase)));
  return {"shearer:parallel_stage",
          "robot",
          "any number, in chain order",
          "An explicit parallel-axis external spur pair (docs/theory.md section 3.4). "
          "Stages form a chain: the first is driven by the motor link, each next one by "
          "the previous one's driven link; the input shaft starts at the last driven link. "
          "Contains one shearer:mesh.",
          std::move(a),
          whereOf<R>(),
          nullptr};
}

ElementSpec faultElement() {
  using R = ToothFaultParams;
  const RecordTest on_planet = on<R>([](const R& f) { return f.gear == FaultGear::Planet; });
  const RecordTest crack = on<R>([](const R& f) { return f.type == FaultType::RootCrack; });
  const RecordTest spall = on<R>([](const R& f) { return f.type == FaultType::Spall; });
  const DerivedDefault zero = [](const void*, const Model&) -> AttrValue { return 0.0; };
  AttributeSpec planet =
      appliesWhen(requiredWhen(bind(integer("planet", {0, kMaxPlanets, false, false, "in [0, 32]"},
                                            "planet number 1..N of a planet tooth"),
                                    field<R>(&R::planet)),
                               on_planet, "required for gear=\"planet\""),
                  on_planet);
  planet.required = false;
  planet.range_doc = "in [1, N] for a planet tooth";
  planet.default_value = "0";
  planet.default_doc = "required for gear planet; otherwise 0";
  AttributeSpec depth = appliesWhen(
      requiredWhen(
          withDerived(
              bind(derived("crack_depth", Quantity::Dimensionless, "required for type root_crack",
                           {0, 1, true, false, "in (0, 1] (0 % < value <= 100 %)"},
                           "crack depth as a fraction (or %) of the depth at which the crack "
                           "reaches the tooth centre line, h_root / sin(crack_angle)"),
                   field<R>(&R::crack_depth)),
              zero),
          crack, "required for type=\"root_crack\""),
      crack);
  depth.percent = true;
  auto spallSize = [&](std::string name, double R::*member, std::string meaning,
                       std::string range_doc) {
    AttributeSpec a = bind(derived(std::move(name), Quantity::Length, "required for type spall",
                                   positive(), std::move(meaning)),
                           field<R>(member));
    a = requiredWhen(withDerived(std::move(a), zero), spall, "required for type=\"spall\"");
    return withRangeDoc(appliesWhen(std::move(a), spall), std::move(range_doc));
  };
  return {
      "shearer:fault",
      "shearer:planetary",
      "any number, one per tooth",
      "A faulted tooth of the planetary (docs/tvms.md section 4): a root crack, a spall "
      "or a missing tooth, on a named gear and tooth. It acts through the pair "
      "stiffness of the tooth geometry, so the meshes it takes part in need "
      "shape=\"geometry\" (a planet tooth: both; a sun tooth: sun_planet; a ring "
      "tooth: ring_planet).",
      {
          bind(choice("gear", {"sun", "planet", "ring"}, "", "the gear the tooth is on"),
               choiceField<R>({"sun", "planet", "ring"}, &R::gear)),
          planet,
          withRangeDoc(bind(integer("tooth", nonNegative(),
                                    "tooth number, 0..z-1 counter-clockwise (docs/tvms.md "
                                    "section 9)"),
                            field<R>(&R::tooth)),
                       "in [0, z - 1] of its gear"),
          bind(choice("type", {"root_crack", "spall", "missing"}, "", "what is wrong"),
               choiceField<R>({"root_crack", "spall", "missing"}, &R::type)),
          depth,
          appliesWhen(bind(optional("crack_angle", Quantity::Angle, "45 deg",
                                    {0, 90 * kRadPerDeg, true, false, "0 < value <= 90 deg"},
                                    "angle nu of the straight crack to the tooth centre line"),
                           field<R>(&R::crack_angle)),
                      crack),
          appliesWhen(bind(optional("crack_width_fraction", Quantity::Dimensionless, "1",
                                    {0, 1, true, false, "in (0, 1]"},
                                    "share of the face width the crack spans"),
                           field<R>(&R::crack_width_fraction)),
                      crack),
          appliesWhen(bind(choice("crack_profile", {"uniform", "linear"}, "uniform",
                                  "crack depth across its span: the same, or falling "
                                  "linearly to 0"),
                           choiceField<R>({"uniform", "linear"}, &R::crack_profile)),
                      crack),
          spallSize("spall_width", &R::spall_width,
                    "spall extent across the face, below the face width", "> 0, below face_width"),
          spallSize("spall_length", &R::spall_length, "spall extent along the involute profile",
                    ""),
          appliesWhen(bind(optional("spall_position", Quantity::Dimensionless, "0.5",
                                    {0, 1, false, false, "in [0, 1]"},
                                    "spall centre on the flank: 0 the involute's root end, "
                                    "1 the tip"),
                           field<R>(&R::spall_position)),
                      spall),
      },
      whereOf<R>(),
      nullptr};
}

ElementSpec drumElement() {
  using R = DrumParams;
  AttributeSpec seam =
      requiredWhen(bind(optional("seam_height", Quantity::Length, "0 m", nonNegative(),
                                 "seam height H (used by the rear drum)"),
                        field<R>(&R::H)),
                   on<R>([](const R& d) { return d.position == DrumPosition::Rear; }),
                   "required for position=\"rear\"");
  seam.default_doc = "0 m; required for position rear, with D < H <= 2 D";
  AttributeSpec lacing = withDerived(
      bind(derived("lacing", Quantity::Angle, "360 deg / (lines x picks_per_line)", anyValue(),
                   "angle between the first picks of neighbouring lines (load picks)"),
           field<R>(&R::lacing)),
      derivedFrom<R>([](const R& d, const Model&) -> AttrValue {
        return kTwoPi / (static_cast<double>(d.N_l) * d.m_l);
      }));
  return {
      "shearer:drum",
      "robot",
      "exactly one",
      "The cutting drum, its load element and the force law of its picks (docs/theory.md "
      "section 4).",
      {
          bind(text("link", "drum", "URDF link of the drum"),
               field<R>(&R::body, &BodyParams::link)),
          bind(required("diameter", Quantity::Length, positive(), "pick-tip diameter D"),
               field<R>(&R::D)),
          bind(integer("lines", atLeastOne(), "transversal pick lines N_l"), field<R>(&R::N_l)),
          bind(integer("picks_per_line", atLeastOne(), "picks in one line m_l = N_pi"),
               field<R>(&R::m_l)),
          bind(required("attack_angle", Quantity::Angle, openDegrees(90),
                        "pick attack angle alpha_a"),
               field<R>(&R::alpha_a)),
          bind(required("friction_angle", Quantity::Angle, halfOpenDegrees(90),
                        "pick-coal friction angle psi"),
               field<R>(&R::psi)),
          bind(choice("position", {"front", "rear"}, "front",
                      "front drum (phi_u = pi) or rear drum (phi_u from D and H)"),
               choiceField<R>({"front", "rear"}, &R::position)),
          seam,
          bind(choice("chip_depth", {"delayed", "quasi_static"}, "delayed",
                      "chip depth from the rotation over the last pick interval, or "
                      "from the instantaneous speed (destabilising: a warning)"),
               choiceField<R>({"delayed", "quasi_static"}, &R::chip_depth)),
          bind(optional("fluctuation", Quantity::Dimensionless, "0", nonNegative(),
                        "relative RMS kappa of the random load fluctuation"),
               field<R>(&R::kappa)),
          bind(optional("fluctuation_bandwidth", Quantity::Frequency, "50 Hz", positive(),
                        "bandwidth of the fluctuation process"),
               field<R>(&R::fluct_bandwidth)),
          bind(choice("cutting_law", {"goktan", "evans", "power"}, "goktan",
                      "force law of one pick (docs/theory.md section 4): Goktan's mean force, "
                      "Evans's peak force of conical picks (a load about twice the mean at the "
                      "defaults), or a power law in the depth"),
               choiceField<R>({"goktan", "evans", "power"}, &R::cutting_law)),
          bind(optional("tip_angle", Quantity::Angle, "80 deg", openDegrees(180),
                        "cone tip angle theta of a pick (Evans law)"),
               field<R>(&R::tip_angle)),
          bind(optional("power_exponent", Quantity::Dimensionless, "2", powerExponentRange(),
                        "exponent a of the power law F = G sigma_t h_r^2 (h / h_r)^a"),
               field<R>(&R::power_exponent)),
          bind(optional("power_reference_depth", Quantity::Length, "10 mm", positive(),
                        "reference depth h_r of the power law"),
               field<R>(&R::power_ref_depth)),
          bind(choice("load", {"mean", "picks"}, "mean",
                      "load element: the mean torque of the paper's Eq. 8, or the sum "
                      "over the engaged picks"),
               choiceField<R>({"mean", "picks"}, &R::load)),
          lacing,
          bind(optional("pick_strength_variation", Quantity::Dimensionless, "0", variationRange(),
                        "relative RMS s of each pick pass's tensile strength (load picks)"),
               field<R>(&R::pick_strength_variation)),
      },
      whereOf<R>(),
      singleOf(&Model::drum)};
}

ElementSpec coalElement() {
  using R = CoalParams;
  return {"shearer:coal",
          "robot",
          "exactly one",
          "Tensile and compressive strengths of the coal seams.",
          {
              bind(required("sigma_t_hard", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the hard seam"),
                   field<R>(&R::sigma_t_hard)),
              bind(required("sigma_t_soft", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the soft seam"),
                   field<R>(&R::sigma_t_soft)),
              bind(optional("sigma_c_hard", Quantity::Stress, "30 MPa", positive(),
                            "compressive strength sigma_c of the hard seam (Evans law)"),
                   field<R>(&R::sigma_c_hard)),
              bind(optional("sigma_c_soft", Quantity::Stress, "20 MPa", positive(),
                            "compressive strength sigma_c of the soft seam (Evans law)"),
                   field<R>(&R::sigma_c_soft)),
          },
          whereOf<R>(),
          singleOf(&Model::coal)};
}

std::vector<ElementSpec> buildSchema() {
  // The order of the resolved file (writeModel) and of the single elements' reading.
  return {operatingPointElement(),
          motorElement(),
          driveElement(),
          parallelStageElement(),
          shaftElement(),
          planetaryElement(),
          {"shearer:mesh", "shearer:planetary, shearer:parallel_stage",
           "one per kind in shearer:planetary; one in shearer:parallel_stage",
           "Stiffness, damping, error and backlash of a gear mesh (docs/theory.md "
           "sections 3.1-3.2).",
           meshAttributes(), whereOf<MeshParams>(), nullptr},
          faultElement(),
          drumElement(),
          coalElement()};
}

}  // namespace

bool Range::contains(double v) const {
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

const AttributeSpec* ElementSpec::find(const std::string& attribute) const {
  for (const auto& a : attributes)
    if (a.name == attribute) return &a;
  return nullptr;
}

std::vector<std::string> ElementSpec::attributeNames() const {
  std::vector<std::string> n;
  for (const auto& a : attributes) n.push_back(a.name);
  return n;
}

const std::vector<ElementSpec>& modelSchema() {
  static const std::vector<ElementSpec> schema = buildSchema();
  return schema;
}

const ElementSpec* findElementSpec(const std::string& name) {
  for (const auto& e : modelSchema())
    if (e.name == name) return &e;
  return nullptr;
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
  auto lower = [](std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  const std::string a = lower(name);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& cand : candidates) {
    const std::string b = lower(cand);
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    if (prev[b.size()] < best_d) {
      best_d = prev[b.size()];
      best = cand;
    }
  }
  return best;
}

namespace {

template <class M, class Void>
std::vector<ModelRecordOf<Void>> recordsOf(M& m) {
  std::vector<ModelRecordOf<Void>> r;
  for (const ElementSpec& e : modelSchema())
    if (e.single) r.push_back({&e, e.recordIn(m)});
  const ElementSpec* shaft = findElementSpec("shearer:shaft");
  const ElementSpec* mesh = findElementSpec("shearer:mesh");
  r.push_back({shaft, &m.input_shaft});
  r.push_back({shaft, &m.output_shaft});
  r.push_back({mesh, &m.planetary.sun_planet});
  r.push_back({mesh, &m.planetary.ring_planet});
  for (auto& f : m.planetary.faults) r.push_back({findElementSpec("shearer:fault"), &f});
  for (auto& s : m.stages) {
    r.push_back({findElementSpec("shearer:parallel_stage"), &s});
    r.push_back({mesh, &s.mesh});
  }
  return r;
}

}  // namespace

std::vector<ModelRecord> modelRecords(const Model& m) {
  return recordsOf<const Model, const void>(m);
}

std::vector<ModelRecordOf<void>> modelRecords(Model& m) {
  return recordsOf<Model, void>(m);
}

std::string referenceSection(const ElementSpec& e) {
  std::string place;
  for (std::size_t from = 0; from < e.parent.size();) {
    std::size_t comma = e.parent.find(", ", from);
    if (comma == std::string::npos) comma = e.parent.size();
    place += (place.empty() ? "" : " or ") + ("`<" + e.parent.substr(from, comma - from) + ">`");
    from = comma + 2;
  }
  std::string s =
      "### `" + e.name + "`\n\n" + e.meaning + "\n\nPlace: inside " + place +
      "; count: " + e.count +
      ".\n\n| attribute | meaning | unit(s) | default | range |\n|---|---|---|---|---|\n";
  for (const AttributeSpec& a : e.attributes) {
    std::string unit, range = a.range.text.empty() ? "any" : a.range.text;
    switch (a.kind) {
      case AttrKind::Number:
      case AttrKind::NumberList:
        unit = a.quantity == Quantity::Dimensionless ? "-" : allowedUnitsText(a.quantity);
        if (a.percent) unit += " or % (`0.3` = `30 %`)";
        break;
      case AttrKind::Integer:
        unit = "- (whole number)";
        break;
      case AttrKind::Text:
        unit = "link name";
        range = "a URDF link";
        break;
      case AttrKind::Choice:
        unit = "word";
        range.clear();
        for (const std::string& c : a.choices) range += (range.empty() ? "`" : ", `") + c + "`";
        break;
    }
    if (!a.range_doc.empty()) range = a.range_doc;
    if (!a.unit_doc.empty()) unit = a.unit_doc;
    const std::string def = a.required               ? "required"
                            : !a.default_doc.empty() ? a.default_doc
                                                     : "`" + a.default_value + "`";
    s += "| `" + a.name + "` | " + a.meaning + " | " + unit + " | " + def + " | " + range + " |\n";
  }
  return s;
}

std::vector<double> equallySpacedAngles(int N) {
  std::vector<double> a;
  for (int n = 0; n < N; ++n) a.push_back(2 * kPi * n / N);
  return a;
}

}  // namespace shearer
