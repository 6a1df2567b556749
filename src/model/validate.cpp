#include "model/validate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <map>
#include <sstream>

#include "forces/gear_mesh.h"
#include "forces/goktan_drum_load.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"

namespace shearer {

const char* const kShearerNamespace = "urn:shearer-sim:model:1";

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Warning thresholds (models/README.md, "Warnings").
constexpr double kMeshStiffnessLow = 1e7;  // N/m: below, a mesh is softer than any steel spur mesh
constexpr double kMeshStiffnessHigh = 1e11;  // N/m: above, stiffer than any steel spur mesh
constexpr double kDtcPeriodHigh = 200e-6;    // s: above, the DTC torque ripple grows large

// Real planetary stages carry 3 to 12 planets; the cap keeps the pairwise layout checks, the
// built system (two meshes per planet) and the CSV (two columns per planet) bounded whatever
// the file says (1e9 planets would take 8 GB of angles and 1e18 pair checks).
constexpr int kMaxPlanets = 32;

// Check tolerances.
constexpr double kAngleTol = 1e-9;     // rad: two planet angles closer than this are the same
constexpr double kToothTol = 1e-3;     // teeth: "whole number" within a thousandth of a tooth,
                                       // far below assembly tolerances; angles may be rounded
constexpr double kPositionTol = 1e-6;  // m: joint origins agree with the gear geometry within this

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
Range openDegrees(double hi_deg) {
  std::ostringstream s;
  s << "0 < value < " << hi_deg << " deg";
  return {0, hi_deg * kDeg, true, true, s.str()};
}
Range halfOpenDegrees(double hi_deg) {
  std::ostringstream s;
  s << "0 <= value < " << hi_deg << " deg";
  return {0, hi_deg * kDeg, false, true, s.str()};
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
      choice("shape", {"rectangular"}, "rectangular",
             "stiffness wave over one mesh cycle: k_double for frac(xi) < eps - 1, else "
             "k_single"),
  };
}

std::vector<ElementSpec> buildSchema() {
  std::vector<ElementSpec> s;

  s.push_back(
      {"shearer:operating_point",
       "robot",
       "exactly one",
       "The operating point the model declares: where steady_cut runs and scenarios "
       "start.",
       {
           required("motor_speed", Quantity::AngularSpeed, positive(),
                    "motor speed w_m (the drive's speed reference)"),
           required("haul_speed", Quantity::LinearSpeed, nonNegative(),
                    "haul speed v_q of the shearer along the face"),
           choice("seam", {"hard", "soft"}, "hard", "which coal strength of shearer:coal is cut"),
       }});

  s.push_back(
      {"shearer:motor",
       "robot",
       "exactly one",
       "Squirrel-cage induction motor (docs/theory.md section 5), rotor quantities referred "
       "to the stator. The rotor's inertia is the URDF link named by `link` (with no "
       "explicit stages it includes the lumped parallel stages).",
       {
           text("link", "motor", "URDF link of the rotor"),
           required("R_s", Quantity::Resistance, positive(), "stator resistance"),
           required("R_r", Quantity::Resistance, positive(),
                    "rotor resistance referred to the stator"),
           required("L_ls", Quantity::Inductance, positive(), "stator leakage inductance"),
           required("L_lr", Quantity::Inductance, positive(),
                    "rotor leakage inductance referred to the stator"),
           required("L_m", Quantity::Inductance, positive(), "magnetising inductance"),
           integer("pole_pairs", atLeastOne(), "pole pairs p"),
           required("rated_power", Quantity::Power, positive(),
                    "rated mechanical power (informative)"),
           required("rated_voltage", Quantity::Voltage, positive(),
                    "rated RMS line-to-line voltage"),
           optional("rated_frequency", Quantity::Frequency, "50 Hz", positive(),
                    "rated supply frequency"),
           required("rated_current", Quantity::Current, positive(),
                    "rated RMS line current (the default allowable current)"),
       }});

  s.push_back(
      {"shearer:drive",
       "robot",
       "exactly one",
       "The supply of the motor: `ideal` (a PI torque source on the motor speed), `dtc` (the "
       "DTC inverter of docs/theory.md section 6) or `dol` (the grid, direct on line, "
       "docs/theory.md section 5).",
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

  s.push_back({"shearer:parallel_stage",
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
                   optional("phase", Quantity::Dimensionless, "0", cycle(),
                            "mesh cycle phase at zero angles, in mesh cycles"),
               }});

  s.push_back({"shearer:mesh", "shearer:planetary, shearer:parallel_stage",
               "one per kind in shearer:planetary; one in shearer:parallel_stage",
               "Stiffness, damping, error and backlash of a gear mesh (docs/theory.md "
               "sections 3.1-3.2).",
               meshAttributes()});

  {
    AttributeSpec seam = optional("seam_height", Quantity::Length, "0 m", nonNegative(),
                                  "seam height H (used by the rear drum)");
    seam.default_doc = "0 m; required for position rear, with D < H <= 2 D";
    s.push_back({"shearer:drum",
                 "robot",
                 "exactly one",
                 "The cutting drum and its Goktan load law (docs/theory.md section 4).",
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
                 }});
  }

  s.push_back({"shearer:coal",
               "robot",
               "exactly one",
               "Tensile strengths of the coal seams.",
               {
                   required("sigma_t_hard", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the hard seam"),
                   required("sigma_t_soft", Quantity::Stress, positive(),
                            "tensile strength sigma_t of the soft seam"),
               }});
  return s;
}

// ---- check helpers ---------------------------------------------------------------------------

std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string mm(double v) {
  return num(v * 1e3) + " mm";
}
std::string deg(double v) {
  return num(v / kDeg) + " deg";
}

class Checker {
 public:
  Checker(const AttributeLocator& locate, std::vector<std::string>* warnings)
      : locate_(locate), warnings_(warnings) {}

  [[noreturn]] void fail(const SourceRef& where, const std::string& attribute,
                         const std::string& problem, const std::string& expected) const {
    throw ModelError(at(where, attribute), attribute, problem, expected);
  }

  void warn(const SourceRef& where, const std::string& attribute,
            const std::string& message) const {
    if (warnings_) warnings_->push_back(formatWarning(at(where, attribute), attribute, message));
  }

 private:
  SourceRef at(const SourceRef& where, const std::string& attribute) const {
    SourceRef r = where;
    if (locate_ && !attribute.empty()) r.line = locate_(where, attribute);
    return r;
  }
  const AttributeLocator& locate_;
  std::vector<std::string>* warnings_;
};

void checkMesh(const Checker& c, const MeshParams& m, const std::string& what) {
  if (!(m.k_double >= m.k_single))
    c.fail(m.where, "k_double",
           what + " k_double " + num(m.k_double) + " N/m is below k_single " + num(m.k_single) +
               " N/m",
           "k_double >= k_single (two tooth pairs are stiffer than one)");
  for (const char* attr : {"k_single", "k_double"}) {
    const double k = std::string(attr) == "k_single" ? m.k_single : m.k_double;
    if (k < kMeshStiffnessLow || k > kMeshStiffnessHigh)
      c.warn(m.where, attr,
             what + " stiffness " + num(k) + " N/m is outside the usual range " +
                 num(kMeshStiffnessLow) + " .. " + num(kMeshStiffnessHigh) + " N/m");
  }
}

void checkContactRatio(const Checker& c, const SourceRef& where, double eps,
                       const std::string& what) {
  if (!(eps >= 1.0))
    c.fail(where, "addendum", what + " contact ratio " + num(eps, 3) + " is below 1",
           "a contact ratio of at least 1 (more teeth, a smaller pressure angle or a larger "
           "addendum)");
  // The rectangular stiffness law alternates one and two pairs in contact; from a contact
  // ratio of 2 on, two and three pairs alternate and that law would be a constant.
  if (eps >= kMaxRectangularContactRatio)
    c.fail(where, "addendum",
           what + " contact ratio " + num(eps, 3) + " is 2 or more: two and three tooth pairs " +
               "alternate, which the mesh stiffness law (one and two pairs) does not model",
           "a contact ratio below 2 (fewer teeth, a larger pressure angle or a smaller "
           "addendum)");
}

double angleBetween(double a, double b) {
  return std::fabs(std::remainder(a - b, 2 * kPi));
}

const BodyParams* findBody(const Model& m, const std::string& link) {
  if (m.motor.body.link == link) return &m.motor.body;
  for (const auto& b : m.shafts)
    if (b.link == link) return &b;
  return nullptr;
}

void checkPlanetary(const Checker& c, const PlanetaryParams& p) {
  // Teeth may be up to 1e9 each (parseInteger): sums in long long cannot overflow.
  const long long z_r_expected = static_cast<long long>(p.z_s) + 2LL * p.z_p;
  if (p.z_r != z_r_expected)
    c.fail(p.where, "ring_teeth",
           "ring_teeth = " + std::to_string(p.z_r) +
               " but sun_teeth + 2 planet_teeth = " + std::to_string(z_r_expected),
           "ring_teeth = " + std::to_string(z_r_expected) + " (gears without profile shift)");
  const int N = p.N;
  if (static_cast<int>(p.planet_angles.size()) != N)
    c.fail(p.where, "planet_angles",
           std::to_string(p.planet_angles.size()) + " angles given for " + std::to_string(N) +
               " planets",
           "one angle per planet (" + std::to_string(N) + ")");
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      if (angleBetween(p.planet_angles[i], p.planet_angles[j]) < kAngleTol)
        c.fail(p.where, "planet_angles",
               "planets " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                   " are both at " + deg(p.planet_angles[i]),
               "distinct planet angles");

  const bool equal = p.planet_angles == equallySpacedAngles(N);
  const long long zsum = static_cast<long long>(p.z_s) + p.z_r;
  if (equal) {
    if (zsum % N != 0) {
      std::string divisors;
      for (long long d = 1; d <= std::min(zsum, 12LL); ++d)
        if (zsum % d == 0) divisors += (divisors.empty() ? "" : ", ") + std::to_string(d);
      c.fail(p.where, "planets",
             "(sun_teeth + ring_teeth) / planets = " + std::to_string(zsum) + " / " +
                 std::to_string(N) + " is not a whole number, so " + std::to_string(N) +
                 " equally spaced planets cannot be assembled",
             "a number of planets that divides " + std::to_string(zsum) + " (" + divisors +
                 ", ...), or planet_angles");
    }
  } else {
    for (int i = 0; i < N; ++i) {
      const double t = zsum * p.planet_angles[i] / (2 * kPi);
      if (std::fabs(t - std::round(t)) > kToothTol)
        c.fail(p.where, "planet_angles",
               "planet " + std::to_string(i + 1) + " at " + deg(p.planet_angles[i]) +
                   " cannot be assembled: (sun_teeth + ring_teeth) phi / 360 deg = " + num(t, 6) +
                   " is not a whole number",
               "angles that are multiples of 360 deg / " + std::to_string(zsum) + " = " +
                   num(360.0 / zsum, 6) + " deg");
    }
  }

  const PlanetaryGeometry g = planetaryGeometry(p);
  const double tip = 2 * (g.r_p + p.addendum * p.module);  // planet tip diameter
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) {
      const double d =
          2 * g.r_c * std::sin(0.5 * angleBetween(p.planet_angles[i], p.planet_angles[j]));
      if (d > tip) continue;
      if (equal) {
        int most = 1;
        while (most < kMaxPlanets && 2 * g.r_c * std::sin(kPi / (most + 1)) > tip) ++most;
        c.fail(p.where, "planets",
               std::to_string(N) + " planets overlap: centre distance 2 r_c sin(pi/N) = " + mm(d) +
                   " is not more than the planet tip diameter " + mm(tip),
               "at most " + std::to_string(most) + " planets for this geometry");
      }
      c.fail(p.where, "planet_angles",
             "planets " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                 " overlap: centre distance " + mm(d) +
                 " is not more than the planet tip diameter " + mm(tip),
             "planet centres more than " + mm(tip) + " apart");
    }

  if (ringTipInsideBase(p.module, p.z_r, p.alpha, p.addendum))
    c.fail(p.where, "addendum",
           "the ring's tip circle (radius " + mm(ringTipRadius(p.module, p.z_r, p.addendum)) +
               ") lies inside its base circle (radius " + mm(baseRadius(p.module, p.z_r, p.alpha)) +
               "): the ring has no involute flank",
           "a ring tip radius above its base radius (a larger pressure angle, more ring teeth "
           "or a smaller addendum)");
  checkContactRatio(c, p.where, g.eps_sp, "sun-planet");
  checkContactRatio(c, p.where, g.eps_rp, "ring-planet");
  checkMesh(c, p.sun_planet, "sun-planet mesh");
  checkMesh(c, p.ring_planet, "ring-planet mesh");

  // Joint origins place the bodies; the simulator takes the geometry from the teeth.
  for (const BodyParams* b : {&p.sun, &p.ring}) {
    if (std::hypot(b->x - p.carrier.x, b->y - p.carrier.y) > kPositionTol)
      c.warn(b->where, "",
             "link '" + b->link + "' is not on the carrier axis: its joint origin is " +
                 mm(std::hypot(b->x - p.carrier.x, b->y - p.carrier.y)) +
                 " from the carrier's (the simulator uses the gear geometry)");
  }
  const double r = std::hypot(p.planet.x - p.carrier.x, p.planet.y - p.carrier.y);
  if (std::fabs(r - g.r_c) > kPositionTol)
    c.warn(p.planet.where, "",
           "planet template joint origin is " + mm(r) +
               " from the carrier axis, but r_c = " + mm(g.r_c) + " (the simulator uses r_c)");
}

void checkChain(const Checker& c, const Model& m) {
  const PlanetaryParams& p = m.planetary;
  const std::map<std::string, std::string> reserved = {{p.sun.link, "the sun"},
                                                       {p.planet.link, "the planet"},
                                                       {p.carrier.link, "the carrier"},
                                                       {p.ring.link, "the ring"},
                                                       {m.drum.body.link, "the drum"}};
  std::string expected = m.motor.body.link;
  std::string why = "the motor link";
  std::vector<std::string> used = {expected};
  for (const auto& s : m.stages) {
    if (s.driver != expected)
      c.fail(s.where, "driver", "stage '" + s.name + "' is driven by '" + s.driver + "'",
             "driver=\"" + expected + "\" (" + why + "): stages form a chain in file order");
    if (reserved.count(s.driven))
      c.fail(s.where, "driven", "link '" + s.driven + "' is " + reserved.at(s.driven),
             "a link of its own for the stage's driven gear");
    if (std::find(used.begin(), used.end(), s.driven) != used.end())
      c.fail(s.where, "driven", "link '" + s.driven + "' is already in the chain",
             "a new link (the chain cannot loop)");
    used.push_back(s.driven);
    expected = s.driven;
    why = "the driven link of stage '" + s.name + "'";

    const double eps = contactRatioExternal(s.module, s.z_1, s.z_2, s.alpha, s.addendum);
    checkContactRatio(c, s.where, eps, "stage '" + s.name + "'");
    checkMesh(c, s.mesh, "stage '" + s.name + "' mesh");
    const BodyParams* b1 = findBody(m, s.driver);
    const BodyParams* b2 = findBody(m, s.driven);
    if (b1 && b2) {
      const double a = pitchRadius(s.module, s.z_1) + pitchRadius(s.module, s.z_2);
      const double d = std::hypot(b2->x - b1->x, b2->y - b1->y);
      if (std::fabs(d - a) > kPositionTol)
        c.warn(s.where, "",
               "joint origins put '" + s.driven + "' " + mm(d) + " from '" + s.driver +
                   "', but the centre distance m (z_1 + z_2) / 2 is " + mm(a) +
                   " (the simulator uses the gear geometry)");
    }
  }
  const ShaftParams& in = m.input_shaft;
  if (in.from != expected)
    c.fail(in.where, "from", "the input shaft starts at '" + in.from + "'",
           "from=\"" + expected + "\" (" + why + ")");
  if (in.to != p.sun.link)
    c.fail(in.where, "to", "the input shaft ends at '" + in.to + "'",
           "to=\"" + p.sun.link + "\" (the sun link)");
  const ShaftParams& out = m.output_shaft;
  if (out.from != p.carrier.link)
    c.fail(out.where, "from", "the output shaft starts at '" + out.from + "'",
           "from=\"" + p.carrier.link + "\" (the carrier link)");
  if (out.to != m.drum.body.link)
    c.fail(out.where, "to", "the output shaft ends at '" + out.to + "'",
           "to=\"" + m.drum.body.link + "\" (the drum link)");
  if (out.ratio != 1.0)
    c.fail(out.where, "ratio", "output shaft ratio " + num(out.ratio),
           "1 (the carrier drives the drum directly)");
  const double total = totalRatio(m);
  if (!(total > 0)) {
    const SourceRef& where = m.stages.empty() ? in.where : m.stages.back().where;
    c.fail(where, "",
           "the " + std::to_string(m.stages.size()) +
               " explicit external stages would turn the drum backwards (total ratio " +
               num(total) + ")",
           "a positive total ratio: an even number of external stages (add an idler stage)");
  }
}

void checkDrive(const Checker& c, const DriveParams& d) {
  if (d.type == DriveType::Dtc) {
    const std::pair<const char*, double> must[] = {
        {"flux_band", d.d_psi}, {"torque_band", d.d_T}, {"Kp", d.Kp}, {"torque_max", d.T_max}};
    for (const auto& [attr, v] : must)
      if (!(v > 0))
        c.fail(d.where, attr, std::string(attr) + " = " + num(v) + " for a DTC drive",
               "a value > 0 for type=\"dtc\"");
    // Derived from the motor's rated values when not given: they must come out usable.
    const std::pair<const char*, double> derived_values[] = {
        {"V_dc", d.V_dc}, {"flux_ref", d.psi_ref}, {"base_speed", d.w_base}};
    for (const auto& [attr, v] : derived_values)
      if (!(v > 0) || !std::isnormal(v))
        c.fail(d.where, attr,
               std::string(attr) + " = " + num(v) +
                   " (given, or derived from the rated values of shearer:motor)",
               "a normal value > 0: give " + std::string(attr) + " or realistic rated values");
    if (d.T_s > kDtcPeriodHigh)
      c.warn(d.where, "T_s",
             "DTC period " + num(d.T_s * 1e6) + " us is above " + num(kDtcPeriodHigh * 1e6) +
                 " us: large torque ripple");
    if (d.T_speed < d.T_s)
      c.warn(d.where, "speed_period", "speed-loop period is shorter than the DTC period T_s");
  }
  if (d.type == DriveType::Ideal && !(d.T_max > 0))
    c.fail(d.where, "torque_max", "torque_max = " + num(d.T_max) + " for an ideal drive",
           "a value > 0 for type=\"ideal\"");
}

void checkDrum(const Checker& c, const DrumParams& d) {
  const double x = 0.5 * (0.5 * kPi - d.alpha_a) + d.psi;
  if (!(x < 0.5 * kPi))
    c.fail(d.where, "friction_angle", "0.5 (90 deg - attack_angle) + friction_angle = " + deg(x),
           "less than 90 deg (the Goktan law divides by its cosine)");
  if (d.position == DrumPosition::Rear && !rearSeamHeightProblem(d.D, d.H).empty())
    c.fail(d.where, "seam_height",
           "seam height " + num(d.H) + " m for a rear drum of diameter " + num(d.D) + " m",
           "D < seam_height <= 2 D for the rear drum (above " + num(d.D) + " m, at most " +
               num(2 * d.D) + " m: at H = D the drum does not reach the coal)");
  if (d.chip_depth == ChipDepthMode::QuasiStatic)
    c.warn(d.where, "chip_depth",
           "the quasi-static chip depth is a negative damping of the drum mode and "
           "destabilises it (docs/theory.md section 4); delayed is the default");
}

void checkRoles(const Checker& c, const Model& m) {
  const PlanetaryParams& p = m.planetary;
  struct Role {
    const SourceRef* where;
    const char* attribute;
    const std::string* link;
  };
  const Role roles[] = {{&m.motor.where, "link", &m.motor.body.link},
                        {&p.where, "sun", &p.sun.link},
                        {&p.where, "planet", &p.planet.link},
                        {&p.where, "carrier", &p.carrier.link},
                        {&p.where, "ring", &p.ring.link},
                        {&m.drum.where, "link", &m.drum.body.link}};
  for (std::size_t i = 0; i < std::size(roles); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (*roles[i].link == *roles[j].link)
        c.fail(*roles[i].where, roles[i].attribute,
               "link '" + *roles[i].link + "' is already the " + roles[j].attribute + " link",
               "a link of its own for each body");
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

std::string formatWarning(const SourceRef& where, const std::string& attribute,
                          const std::string& message) {
  std::string s = where.file;
  if (where.line > 0) s += ":" + std::to_string(where.line);
  s += ": <" + where.element + ">";
  if (!attribute.empty()) s += " " + attribute;
  return s + ": warning: " + message;
}

void checkModel(const Model& model, const AttributeLocator& locate,
                std::vector<std::string>* warnings) {
  const Checker c(locate, warnings);
  checkRoles(c, model);
  checkPlanetary(c, model.planetary);
  checkChain(c, model);
  checkDrive(c, model.drive);
  checkDrum(c, model.drum);
  if (model.coal.sigma_t_soft > model.coal.sigma_t_hard)
    c.warn(model.coal.where, "sigma_t_soft", "the soft seam is stronger than the hard seam");
}

}  // namespace shearer
