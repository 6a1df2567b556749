// The schema of the extension elements: names, units, defaults and ranges, the single source
// the loader, the writer and models/README.md follow.
#include "model/schema.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <sstream>

#include "forces/constants.h"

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

// The tooth and steel attributes of the mesh stiffness from the geometry (docs/tvms.md),
// shared by shearer:planetary and shearer:parallel_stage.
AttributeSpec dedendumAttribute() {
  return optional("dedendum", Quantity::Dimensionless, "1.25", dedendumRange(),
                  "dedendum coefficient h_f* (root radius r - h_f* m; ring r + h_f* m)");
}
AttributeSpec youngsModulusAttribute() {
  return optional("youngs_modulus", Quantity::Stress, "206.8 GPa", positive(),
                  "Young's modulus E of the gear steel");
}
AttributeSpec poissonRatioAttribute() {
  return optional("poisson_ratio", Quantity::Dimensionless, "0.3", poissonRange(),
                  "Poisson's ratio nu of the gear steel");
}

AttributeSpec bind(AttributeSpec a, FieldBinding f) {
  a.field = std::move(f);
  return a;
}

// The set_where of a bound element whose struct is the Model member `part`.
template <class Part>
std::function<void(Model&, const SourceRef&)> whereOf(Part Model::*part) {
  return [=](Model& m, const SourceRef& w) { (m.*part).where = w; };
}

std::vector<AttributeSpec> meshAttributes() {
  AttributeSpec kind = choice("kind", {"sun_planet", "ring_planet", "external"}, "",
                              "which mesh: sun_planet or ring_planet inside "
                              "shearer:planetary (one of each), external inside "
                              "shearer:parallel_stage");
  kind.required = false;
  kind.default_doc = "required in shearer:planetary; external in shearer:parallel_stage";
  return {
      kind,
      required("k_single", Quantity::LinearStiffness, positive(),
               "mesh stiffness with one tooth pair in contact, along the line of action"),
      required("k_double", Quantity::LinearStiffness, positive(),
               "mesh stiffness with two tooth pairs in contact; >= k_single"),
      optional("damping_ratio", Quantity::Dimensionless, "0.07", nonNegative(),
               "mesh damping ratio zeta; c = 2 zeta sqrt(k_mean m_e) (docs/theory.md section 3.2)"),
      optional("profile_error", Quantity::Length, "3 um", nonNegative(),
               "amplitude e_a of the profile error e = e_a sin(2 pi xi + phase)"),
      optional("profile_error_phase", Quantity::Angle, "0 rad", anyValue(),
               "phase of the profile error"),
      optional("backlash", Quantity::Length, "0 m", nonNegative(),
               "total backlash b along the line of action (0: no dead band)"),
      choice("shape", {"rectangular", "geometry"}, "rectangular",
             "stiffness over the mesh cycle: `rectangular`, k_double for frac(xi) < eps - 1, "
             "else k_single; `geometry`, the mesh stiffness of the tooth geometry "
             "(docs/tvms.md), k_single and k_double then unused"),
  };
}

std::vector<ElementSpec> buildSchema() {
  std::vector<ElementSpec> s;

  s.push_back({"shearer:operating_point",
               "robot",
               "exactly one",
               "The operating point the model declares: where steady_cut runs and scenarios "
               "start.",
               {
                   bind(required("motor_speed", Quantity::AngularSpeed, positive(),
                                 "motor speed w_m (the drive's speed reference)"),
                        field(&Model::op, &OperatingPoint::w_m)),
                   bind(required("haul_speed", Quantity::LinearSpeed, nonNegative(),
                                 "haul speed v_q of the shearer along the face"),
                        field(&Model::op, &OperatingPoint::v_q)),
                   // hard = true: the words in the order of the bool's values.
                   bind(choice("seam", {"hard", "soft"}, "hard",
                               "which coal strength of shearer:coal is cut"),
                        choiceField({"soft", "hard"}, &Model::op, &OperatingPoint::hard)),
               },
               whereOf(&Model::op)});

  s.push_back(
      {"shearer:motor",
       "robot",
       "exactly one",
       "Squirrel-cage induction motor (docs/theory.md section 5), rotor quantities referred "
       "to the stator. The rotor's inertia is the URDF link named by `link` (with no "
       "explicit stages it includes the lumped parallel stages).",
       {
           bind(text("link", "motor", "URDF link of the rotor"),
                field(&Model::motor, &MotorParams::body, &BodyParams::link)),
           bind(required("R_s", Quantity::Resistance, positive(), "stator resistance"),
                field(&Model::motor, &MotorParams::R_s)),
           bind(required("R_r", Quantity::Resistance, positive(),
                         "rotor resistance referred to the stator"),
                field(&Model::motor, &MotorParams::R_r)),
           bind(required("L_ls", Quantity::Inductance, positive(), "stator leakage inductance"),
                field(&Model::motor, &MotorParams::L_ls)),
           bind(required("L_lr", Quantity::Inductance, positive(),
                         "rotor leakage inductance referred to the stator"),
                field(&Model::motor, &MotorParams::L_lr)),
           bind(required("L_m", Quantity::Inductance, positive(), "magnetising inductance"),
                field(&Model::motor, &MotorParams::L_m)),
           bind(integer("pole_pairs", atLeastOne(), "pole pairs p"),
                field(&Model::motor, &MotorParams::p)),
           bind(required("rated_power", Quantity::Power, positive(),
                         "rated mechanical power (informative)"),
                field(&Model::motor, &MotorParams::P_rated)),
           bind(required("rated_voltage", Quantity::Voltage, positive(),
                         "rated RMS line-to-line voltage"),
                field(&Model::motor, &MotorParams::V_rated)),
           bind(optional("rated_frequency", Quantity::Frequency, "50 Hz", positive(),
                         "rated supply frequency"),
                field(&Model::motor, &MotorParams::f_rated)),
           bind(required("rated_current", Quantity::Current, positive(),
                         "rated RMS line current (the default allowable current)"),
                field(&Model::motor, &MotorParams::I_rated)),
       },
       whereOf(&Model::motor)});

  s.push_back(
      {"shearer:drive",
       "robot",
       "exactly one",
       "The supply of the motor: `ideal` (a PI torque source on the motor speed), `dtc` (the "
       "DTC inverter of docs/theory.md section 6) or `dol` (the grid, direct on line, "
       "docs/theory.md section 5). The attributes of the other types may stay in the file, "
       "so a change of type needs no other edit: they are checked, and the loaded model "
       "keeps the selected type's (and the ideal gains, which a scenario's `--drive ideal` "
       "uses whatever the type).",
       {
           choice("type", {"ideal", "dtc", "dol"}, "", "which supply drives the motor"),
           derived("V_dc", Quantity::Voltage,
                   "3 sqrt(2) / pi x rated_voltage (six-pulse diode bridge)", positive(),
                   "DC link voltage of the inverter"),
           optional("T_s", Quantity::Time, "20 us", positive(), "DTC sampling period"),
           optional("speed_period", Quantity::Time, "100 us", positive(),
                    "speed-loop period of the DTC drive"),
           derived("flux_band", Quantity::Flux, "required for dtc; otherwise 0", nonNegative(),
                   "flux hysteresis half band d_psi (> 0 for dtc)"),
           derived("torque_band", Quantity::Torque, "required for dtc; otherwise 0", nonNegative(),
                   "torque hysteresis half band d_T (> 0 for dtc)"),
           derived("flux_ref", Quantity::Flux,
                   "rated stator flux sqrt(2/3) rated_voltage / (2 pi rated_frequency)", positive(),
                   "stator flux reference psi_ref up to the base speed"),
           derived("base_speed", Quantity::AngularSpeed,
                   "synchronous speed 2 pi rated_frequency / pole_pairs", positive(),
                   "mechanical speed above which the flux reference falls as w_base / w"),
           derived("Kp", Quantity::TorsionalDamping, "required for dtc; otherwise 0", nonNegative(),
                   "speed PI proportional gain of the DTC drive (> 0 for dtc)"),
           derived("Ki", Quantity::TorsionalStiffness, "required for dtc; otherwise 0",
                   nonNegative(), "speed PI integral gain of the DTC drive"),
           derived("torque_max", Quantity::Torque, "required for dtc and ideal; otherwise 0",
                   nonNegative(),
                   "torque reference limit +-T_max of the DTC and of the ideal drive"),
           optional("ramp_max", Quantity::AngularAcceleration, "1000 rpm/s", positive(),
                    "rate limit of the speed reference"),
           choice("flux_source", {"estimator", "true"}, "estimator",
                  "DTC flux from the voltage-model estimator or the machine's true flux"),
           optional("ideal_Kp", Quantity::TorsionalDamping, "2000 N*m*s/rad", nonNegative(),
                    "proportional gain of the ideal drive"),
           optional("ideal_Ki", Quantity::TorsionalStiffness, "1e5 N*m/rad", nonNegative(),
                    "integral gain of the ideal drive"),
           derived("dol_voltage", Quantity::Voltage, "rated_voltage of shearer:motor", positive(),
                   "RMS line-to-line grid voltage of the dol supply"),
           derived("dol_frequency", Quantity::Frequency, "rated_frequency of shearer:motor",
                   positive(), "grid frequency of the dol supply"),
           choice("connection", {"star", "delta"}, "star", "winding connection on the grid"),
           optional("switch_on", Quantity::Time, "0 s", nonNegative(),
                    "time the dol supply is switched on"),
       }});

  {
    AttributeSpec from = text("from", "", "driving body of the coupling");
    from.required = false;
    from.default_doc =
        "input: the driven link of the last shearer:parallel_stage, or the motor link; "
        "output: the carrier link";
    AttributeSpec to = text("to", "", "driven body of the coupling");
    to.required = false;
    to.default_doc = "input: the sun link; output: the drum link";
    AttributeSpec ratio = optional("ratio", Quantity::Dimensionless, "1", positive(),
                                   "speed ratio from/to: i_mp for the lumped input shaft; "
                                   "must be 1 for the output shaft");
    s.push_back({"shearer:shaft",
                 "robot",
                 "exactly two: name=\"input\" and name=\"output\"",
                 "Torsional shaft coupling e = theta_from - ratio theta_to, T = k e + c de/dt "
                 "(docs/theory.md section 2). `input`: motor (or last explicit stage) to sun; "
                 "`output`: carrier to drum.",
                 {
                     choice("name", {"input", "output"}, "", "which shaft"),
                     from,
                     to,
                     ratio,
                     required("stiffness", Quantity::TorsionalStiffness, positive(),
                              "torsional stiffness k (for input: referred to the from side)"),
                     optional("damping", Quantity::TorsionalDamping, "0 N*m*s/rad", nonNegative(),
                              "torsional damping c"),
                 }});
  }

  {
    AttributeSpec angles;
    angles.name = "planet_angles";
    angles.kind = AttrKind::NumberList;
    angles.quantity = Quantity::Angle;
    angles.default_doc = "equally spaced, 2 pi (n - 1) / N";
    angles.range = anyValue();
    angles.meaning =
        "angle phi_n of each planet centre on the carrier, one per planet, e.g. "
        "\"0 90 180 270 deg\"";
    s.push_back(
        {"shearer:planetary",
         "robot",
         "exactly one",
         "The planetary stage: sun input, carrier output, ring held by a torsional support. "
         "Contains one shearer:mesh kind=\"sun_planet\" and one kind=\"ring_planet\". The "
         "URDF has ONE planet link (the template, child of the carrier); `planets` sets how "
         "many there are.",
         {
             integer("planets", planetCount(), "number of planets N"),
             integer("sun_teeth", atLeastOne(), "sun teeth z_s"),
             integer("planet_teeth", atLeastOne(), "planet teeth z_p"),
             integer("ring_teeth", atLeastOne(), "ring teeth z_r = z_s + 2 z_p"),
             required("module", Quantity::Length, positive(), "module m"),
             optional("pressure_angle", Quantity::Angle, "20 deg", openDegrees(45),
                      "pressure angle alpha"),
             required("face_width", Quantity::Length, positive(), "face width b"),
             optional("addendum", Quantity::Dimensionless, "1", positive(),
                      "addendum coefficient h_a* (tip radius r + h_a* m)"),
             dedendumAttribute(),
             youngsModulusAttribute(),
             poissonRatioAttribute(),
             derived("sun_bore_radius", Quantity::Length, "half the sun's root radius", positive(),
                     "bore (hub) radius of the sun, below its root circle"),
             derived("planet_bore_radius", Quantity::Length, "half the planet's root radius",
                     positive(), "bore radius of a planet, below its root circle"),
             derived("ring_rim_radius", Quantity::Length, "the ring's root radius + 4 module",
                     positive(), "outer radius of the ring's rim, above its root circle"),
             angles,
             optional("ring_phase", Quantity::Dimensionless, "0", cycle(),
                      "sun/ring mesh phase offset gamma_rs, in mesh cycles"),
             text("sun", "sun", "URDF link of the sun"),
             text("planet", "planet", "URDF link of the planet template"),
             text("carrier", "carrier", "URDF link of the carrier"),
             text("ring", "ring", "URDF link of the ring"),
             required("ring_support_stiffness", Quantity::TorsionalStiffness, positive(),
                      "torsional stiffness k_r of the ring support to the housing"),
             optional("ring_support_damping", Quantity::TorsionalDamping, "0 N*m*s/rad",
                      nonNegative(), "torsional damping c_r of the ring support"),
         }});
  }

  s.push_back(
      {"shearer:parallel_stage",
       "robot",
       "any number, in chain order",
       "An explicit parallel-axis external spur pair (docs/theory.md section 3.4). "
       "Stages form a chain: the first is driven by the motor link, each next one by "
       "the previous one's driven link; the input shaft starts at the last driven link. "
       "Contains one shearer:mesh.",
       {
           text("name", "", "unique name of the stage"),
           text("driver", "", "URDF link of the driving gear's body"),
           text("driven", "", "URDF link of the driven gear's body"),
           integer("driver_teeth", atLeastOne(), "driver teeth z_1"),
           integer("driven_teeth", atLeastOne(), "driven teeth z_2"),
           required("module", Quantity::Length, positive(), "module m"),
           optional("pressure_angle", Quantity::Angle, "20 deg", openDegrees(45),
                    "pressure angle alpha"),
           required("face_width", Quantity::Length, positive(), "face width b"),
           optional("addendum", Quantity::Dimensionless, "1", positive(),
                    "addendum coefficient h_a*"),
           dedendumAttribute(),
           youngsModulusAttribute(),
           poissonRatioAttribute(),
           derived("driver_bore_radius", Quantity::Length, "half the driver's root radius",
                   positive(), "bore radius of the driving gear, below its root circle"),
           derived("driven_bore_radius", Quantity::Length, "half the driven gear's root radius",
                   positive(), "bore radius of the driven gear, below its root circle"),
           optional("phase", Quantity::Dimensionless, "0", cycle(),
                    "mesh cycle phase at zero angles, in mesh cycles"),
       }});

  s.push_back({"shearer:mesh", "shearer:planetary, shearer:parallel_stage",
               "one per kind in shearer:planetary; one in shearer:parallel_stage",
               "Stiffness, damping, error and backlash of a gear mesh (docs/theory.md "
               "sections 3.1-3.2).",
               meshAttributes()});

  {
    AttributeSpec planet = integer("planet", {0, kMaxPlanets, false, false, "in [0, 32]"},
                                   "planet number 1..N of a planet tooth");
    planet.required = false;
    planet.default_value = "0";
    planet.default_doc = "required for gear planet; otherwise 0";
    AttributeSpec tooth = integer(
        "tooth", nonNegative(), "tooth number, 0..z-1 counter-clockwise (docs/tvms.md section 9)");
    AttributeSpec depth = derived(
        "crack_depth", Quantity::Dimensionless, "required for type root_crack",
        {0, 1, true, false, "in (0, 1] (0 % < value <= 100 %)"},
        "crack depth as a fraction (or %) of the depth at which the crack reaches the tooth "
        "centre line, h_root / sin(crack_angle)");
    s.push_back(
        {"shearer:fault",
         "shearer:planetary",
         "any number, one per tooth",
         "A faulted tooth of the planetary (docs/tvms.md section 4): a root crack, a spall "
         "or a missing tooth, on a named gear and tooth. It acts through the pair "
         "stiffness of the tooth geometry, so the meshes it takes part in need "
         "shape=\"geometry\" (a planet tooth: both; a sun tooth: sun_planet; a ring "
         "tooth: ring_planet).",
         {
             choice("gear", {"sun", "planet", "ring"}, "", "the gear the tooth is on"),
             planet,
             tooth,
             choice("type", {"root_crack", "spall", "missing"}, "", "what is wrong"),
             depth,
             optional("crack_angle", Quantity::Angle, "45 deg",
                      {0, 90 * kRadPerDeg, true, false, "0 < value <= 90 deg"},
                      "angle nu of the straight crack to the tooth centre line"),
             optional("crack_width_fraction", Quantity::Dimensionless, "1",
                      {0, 1, true, false, "in (0, 1]"}, "share of the face width the crack spans"),
             choice("crack_profile", {"uniform", "linear"}, "uniform",
                    "crack depth across its span: the same, or falling linearly to 0"),
             derived("spall_width", Quantity::Length, "required for type spall", positive(),
                     "spall extent across the face, below the face width"),
             derived("spall_length", Quantity::Length, "required for type spall", positive(),
                     "spall extent along the involute profile"),
             optional("spall_position", Quantity::Dimensionless, "0.5",
                      {0, 1, false, false, "in [0, 1]"},
                      "spall centre on the flank: 0 the involute's root end, 1 the tip"),
         }});
  }

  {
    AttributeSpec seam = optional("seam_height", Quantity::Length, "0 m", nonNegative(),
                                  "seam height H (used by the rear drum)");
    seam.default_doc = "0 m; required for position rear, with D < H <= 2 D";
    s.push_back(
        {"shearer:drum",
         "robot",
         "exactly one",
         "The cutting drum, its load element and the force law of its picks (docs/theory.md "
         "section 4).",
         {
             text("link", "drum", "URDF link of the drum"),
             required("diameter", Quantity::Length, positive(), "pick-tip diameter D"),
             integer("lines", atLeastOne(), "transversal pick lines N_l"),
             integer("picks_per_line", atLeastOne(), "picks in one line m_l = N_pi"),
             required("attack_angle", Quantity::Angle, openDegrees(90),
                      "pick attack angle alpha_a"),
             required("friction_angle", Quantity::Angle, halfOpenDegrees(90),
                      "pick-coal friction angle psi"),
             choice("position", {"front", "rear"}, "front",
                    "front drum (phi_u = pi) or rear drum (phi_u from D and H)"),
             seam,
             choice("chip_depth", {"delayed", "quasi_static"}, "delayed",
                    "chip depth from the rotation over the last pick interval, or "
                    "from the instantaneous speed (destabilising: a warning)"),
             optional("fluctuation", Quantity::Dimensionless, "0", nonNegative(),
                      "relative RMS kappa of the random load fluctuation"),
             optional("fluctuation_bandwidth", Quantity::Frequency, "50 Hz", positive(),
                      "bandwidth of the fluctuation process"),
             choice("cutting_law", {"goktan", "evans", "power"}, "goktan",
                    "force law of one pick (docs/theory.md section 4): Goktan's mean force, "
                    "Evans's peak force of conical picks, or a power law in the depth"),
             optional("tip_angle", Quantity::Angle, "80 deg", openDegrees(180),
                      "cone tip angle theta of a pick (Evans law)"),
             optional("power_exponent", Quantity::Dimensionless, "2", powerExponentRange(),
                      "exponent a of the power law F = G sigma_t h_r^2 (h / h_r)^a"),
             optional("power_reference_depth", Quantity::Length, "10 mm", positive(),
                      "reference depth h_r of the power law"),
             choice("load", {"mean", "picks"}, "mean",
                    "load element: the mean torque of the paper's Eq. 8, or the sum "
                    "over the engaged picks"),
             derived("lacing", Quantity::Angle, "360 deg / (lines x picks_per_line)", anyValue(),
                     "angle between the first picks of neighbouring lines (load picks)"),
             optional("pick_strength_variation", Quantity::Dimensionless, "0", variationRange(),
                      "relative RMS s of each pick pass's tensile strength (load picks)"),
         }});
  }

  s.push_back({"shearer:coal",
               "robot",
               "exactly one",
               "Tensile and compressive strengths of the coal seams.",
               {
                   required("sigma_t_hard", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the hard seam"),
                   required("sigma_t_soft", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the soft seam"),
                   optional("sigma_c_hard", Quantity::Stress, "30 MPa", positive(),
                            "compressive strength sigma_c of the hard seam (Evans law)"),
                   optional("sigma_c_soft", Quantity::Stress, "20 MPa", positive(),
                            "compressive strength sigma_c of the soft seam (Evans law)"),
               }});
  return s;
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

std::vector<double> equallySpacedAngles(int N) {
  std::vector<double> a;
  for (int n = 0; n < N; ++n) a.push_back(2 * kPi * n / N);
  return a;
}

}  // namespace shearer
