// The cross-field checks of a loaded model whose single values are already in range.
#include "model/model_checks.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <sstream>

#include "forces/constants.h"
#include "forces/gear_mesh.h"
#include "forces/goktan_drum_load.h"
#include "model/gear_geometry.h"
#include "model/model_io.h"
#include "model/schema.h"

namespace shearer {

namespace {

// Warning thresholds (models/README.md, "Warnings").
constexpr double kMeshStiffnessLow = 1e7;  // N/m: below, a mesh is softer than any steel spur mesh
constexpr double kMeshStiffnessHigh = 1e11;  // N/m: above, stiffer than any steel spur mesh
constexpr double kDtcPeriodHigh = 200e-6;    // s: above, the DTC torque ripple grows large

// Check tolerances.
constexpr double kAngleTol = 1e-9;     // rad: two planet angles closer than this are the same
constexpr double kToothTol = 1e-3;     // teeth: "whole number" within a thousandth of a tooth,
                                       // far below assembly tolerances; angles may be rounded
constexpr double kPositionTol = 1e-6;  // m: joint origins agree with the gear geometry within this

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
  return num(v / kRadPerDeg) + " deg";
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

// The contact ratio of `pair` (tvms::contactRatio, the one the simulator and the tooth
// geometry use): at least 1, and below 2 for the rectangular law.
void checkContactRatio(const Checker& c, const SourceRef& where, const tvms::GearPair& pair,
                       const std::string& what) {
  const tvms::PathOfContact path = tvms::contactPath(pair);
  const double eps = path.contactRatio();
  if (!(eps >= 1.0) && path.interference)
    c.fail(where, "addendum",
           what + " contact ratio " + num(eps, 3) +
               " is below 1: a tip circle reaches past the line of action's tangent point "
               "(interference), so the path of contact ends there",
           "a contact ratio of at least 1 (more teeth on the smaller gear or a larger "
           "pressure angle, which move the tangent point out)");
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

// A bore inside the root circle of external teeth, or a ring's rim outside its root circle.
void checkBody(const Checker& c, const SourceRef& where, const char* attr, const char* gear,
               double radius, double module, int z, double dedendum, bool internal) {
  const double r_f = rootRadius(module, z, dedendum, internal);
  if (internal ? !(radius > r_f) : !(radius > 0 && radius < r_f))
    c.fail(where, attr,
           std::string(attr) + " " + mm(radius) + " of the " + gear + " is " +
               (internal ? "not outside" : "not inside") + " its root circle (radius " + mm(r_f) +
               ")",
           internal ? "a rim radius above the ring's root radius"
                    : "a bore radius between 0 and the gear's root radius");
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
  checkContactRatio(c, p.where, externalToothPair(p.module, p.z_s, p.z_p, p.alpha, p.addendum),
                    "sun-planet");
  checkContactRatio(c, p.where, internalToothPair(p.module, p.z_p, p.z_r, p.alpha, p.addendum),
                    "ring-planet");
  checkMesh(c, p.sun_planet, "sun-planet mesh");
  checkMesh(c, p.ring_planet, "ring-planet mesh");
  const double h = p.teeth.dedendum;
  checkBody(c, p.where, "sun_bore_radius", "sun", p.r_bore_sun, p.module, p.z_s, h, false);
  checkBody(c, p.where, "planet_bore_radius", "planet", p.r_bore_planet, p.module, p.z_p, h, false);
  checkBody(c, p.where, "ring_rim_radius", "ring", p.r_rim_ring, p.module, p.z_r, h, true);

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

    checkContactRatio(c, s.where, externalToothPair(s.module, s.z_1, s.z_2, s.alpha, s.addendum),
                      "stage '" + s.name + "'");
    checkMesh(c, s.mesh, "stage '" + s.name + "' mesh");
    checkBody(c, s.where, "driver_bore_radius", "driver", s.r_bore_1, s.module, s.z_1,
              s.teeth.dedendum, false);
    checkBody(c, s.where, "driven_bore_radius", "driven gear", s.r_bore_2, s.module, s.z_2,
              s.teeth.dedendum, false);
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

void checkDrive(const Checker& c, const DriveParams& drive) {
  if (const DtcParams* dtc = drive.selectedDtc()) {
    const DtcParams& d = *dtc;
    const std::pair<const char*, double> must[] = {
        {"flux_band", d.d_psi}, {"torque_band", d.d_T}, {"Kp", d.Kp}, {"torque_max", d.T_max}};
    for (const auto& [attr, v] : must)
      if (!(v > 0))
        c.fail(drive.where, attr, std::string(attr) + " = " + num(v) + " for a DTC drive",
               "a value > 0 for type=\"dtc\"");
    // Derived from the motor's rated values when not given: they must come out usable.
    const std::pair<const char*, double> derived_values[] = {
        {"V_dc", d.V_dc}, {"flux_ref", d.psi_ref}, {"base_speed", d.w_base}};
    for (const auto& [attr, v] : derived_values)
      if (!(v > 0) || !std::isnormal(v))
        c.fail(drive.where, attr,
               std::string(attr) + " = " + num(v) +
                   " (given, or derived from the rated values of shearer:motor)",
               "a normal value > 0: give " + std::string(attr) + " or realistic rated values");
    if (d.T_s > kDtcPeriodHigh)
      c.warn(drive.where, "T_s",
             "DTC period " + num(d.T_s * 1e6) + " us is above " + num(kDtcPeriodHigh * 1e6) +
                 " us: large torque ripple");
    if (d.T_speed < d.T_s)
      c.warn(drive.where, "speed_period", "speed-loop period is shorter than the DTC period T_s");
  }
  if (drive.type == DriveType::Ideal && !(drive.ideal.T_max > 0))
    c.fail(drive.where, "torque_max",
           "torque_max = " + num(drive.ideal.T_max) + " for an ideal drive",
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
  if (d.load == DrumLoadForm::Mean && d.pick_strength_variation > 0)
    c.warn(d.where, "pick_strength_variation",
           "acts only with load=\"picks\"; the mean-torque element ignores it");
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

const char* gearName(FaultGear g) {
  return g == FaultGear::Sun ? "sun" : g == FaultGear::Ring ? "ring" : "planet";
}

// A fault needs its tooth on its gear and the geometry stiffness on the meshes it meets.
void checkFaults(const Checker& c, const PlanetaryParams& p) {
  for (std::size_t i = 0; i < p.faults.size(); ++i) {
    const ToothFaultParams& f = p.faults[i];
    const int z = faultGearTeeth(p, f.gear);
    if (f.tooth >= z)
      c.fail(f.where, "tooth",
             "tooth " + std::to_string(f.tooth) + " on a " + gearName(f.gear) + " of " +
                 std::to_string(z) + " teeth",
             "a tooth number from 0 to " + std::to_string(z - 1));
    if (f.gear == FaultGear::Planet && f.planet > p.N)
      c.fail(f.where, "planet",
             "planet " + std::to_string(f.planet) + " of a stage with " + std::to_string(p.N) +
                 " planets",
             "a planet number from 1 to " + std::to_string(p.N));
    const std::pair<const MeshParams*, const char*> meshes[] = {{&p.sun_planet, "sun_planet"},
                                                                {&p.ring_planet, "ring_planet"}};
    for (const auto& [mesh, kind] : meshes) {
      const bool meets = f.gear == FaultGear::Planet ||
                         (f.gear == FaultGear::Sun) == (std::string(kind) == "sun_planet");
      if (meets && mesh->shape != StiffnessShape::Geometry)
        c.fail(f.where, "gear",
               std::string("a ") + gearName(f.gear) + " tooth fault meets the " + kind +
                   " mesh, whose shape is rectangular",
               std::string("shape=\"geometry\" on the ") + kind +
                   " mesh (a fault acts through the pair stiffness of the tooth geometry)");
    }
    if (f.type == FaultType::Spall && !(f.spall_width < p.face_width))
      c.fail(
          f.where, "spall_width",
          "spall width " + mm(f.spall_width) + " is not below the face width " + mm(p.face_width),
          "a spall narrower than the face");
    for (std::size_t j = 0; j < i; ++j) {
      const ToothFaultParams& g = p.faults[j];
      if (g.gear == f.gear && g.planet == f.planet && g.tooth == f.tooth)
        c.fail(f.where, "tooth",
               std::string("a second fault on ") + gearName(f.gear) + " tooth " +
                   std::to_string(f.tooth) +
                   (f.gear == FaultGear::Planet ? " of planet " + std::to_string(f.planet) : ""),
               "one fault per tooth (the first is at line " + std::to_string(g.where.line) + ")");
    }
  }
}

}  // namespace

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
  checkFaults(c, model.planetary);
  checkChain(c, model);
  checkDrive(c, model.drive);
  checkDrum(c, model.drum);
  if (model.coal.sigma_t_soft > model.coal.sigma_t_hard)
    c.warn(model.coal.where, "sigma_t_soft", "the soft seam is stronger than the hard seam");
}

}  // namespace shearer
