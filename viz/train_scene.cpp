#include "train_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "forces/constants.h"
#include "gear_profile.h"
#include "mesh_builder.h"

namespace shearer::viz {
namespace {

using SimTK::Transform;
using SimTK::Vec3;

// Display proportions. The model gives tooth numbers, module, face width, centre distances,
// drum diameter and picks; the rest of a part's shape is drawn in these proportions.
constexpr double kAxialGap = 0.08;       ///< gap between axial layers, in planetary face widths
constexpr double kPlateThick = 0.25;     ///< carrier plate thickness, in face widths
constexpr double kPinRadius = 0.38;      ///< planet pin radius, in planet root radii
constexpr double kBoreClearance = 1.12;  ///< planet bore radius over pin radius
constexpr double kRingRim = 2.5;         ///< ring rim outside its root circle, in modules
constexpr double kShaftRadius = 0.3;     ///< shaft radius, in the smallest root radius on it
constexpr double kDrumWidth = 0.45;      ///< drum width (web), in drum diameters
constexpr double kDrumHub = 0.3;         ///< hub radius, in drum diameters
constexpr double kVaneTip = 0.44;        ///< vane tip radius, in drum diameters
constexpr double kVaneThick = 0.025;     ///< vane thickness, in drum diameters
constexpr double kVaneWrap = 0.8;        ///< vane wrap over the width, in 2 pi / vanes
constexpr double kPickRadius = 0.012;    ///< pick cone base radius, in drum diameters
constexpr double kSteelDensity = 7850;   ///< for the motor rotor's display size, kg/m^3
constexpr double kCueRadius = 2.2;       ///< tooth colouring around a pitch point, in modules
constexpr double kMarkerSize = 1.2;      ///< marker radius on a gear face, in modules
constexpr int kCoarseSegments = 24;      ///< segments of a round part in the coarse meshes

// Neutral metal colours for the gears, so that the load colours (yellow to red) stand out.
const Vec3 kSunColor(0.80, 0.77, 0.70);
const Vec3 kPlanetColor(0.55, 0.63, 0.76);
const Vec3 kRingColor(0.62, 0.63, 0.66);
const Vec3 kCarrierColor(0.34, 0.38, 0.46);
const Vec3 kStageColor(0.66, 0.69, 0.74);
const Vec3 kMotorColor(0.30, 0.52, 0.42);
const Vec3 kHubColor(0.30, 0.31, 0.34);
const Vec3 kVaneColor(0.90, 0.74, 0.18);
const Vec3 kPickColor(0.20, 0.20, 0.23);
const Vec3 kMarkerColor(0.12, 0.14, 0.18);

ToothForm form(int z, double module, double alpha, double addendum, bool internal) {
  ToothForm f;
  f.z = z;
  f.module = module;
  f.alpha = alpha;
  f.addendum = addendum;
  f.internal = internal;
  return f;
}

Transform rotZ(double angle, const Vec3& p = Vec3(0)) {
  return Transform(SimTK::Rotation(angle, SimTK::ZAxis), p);
}

}  // namespace

PartSet PartSet::parse(const std::string& list) {
  static const std::map<std::string, unsigned> names = {
      {"motor", static_cast<unsigned>(Part::Motor)},
      {"stages", static_cast<unsigned>(Part::Stages)},
      {"sun", static_cast<unsigned>(Part::Sun)},
      {"planets", static_cast<unsigned>(Part::Planets)},
      {"ring", static_cast<unsigned>(Part::Ring)},
      {"carrier", static_cast<unsigned>(Part::Carrier)},
      {"drum", static_cast<unsigned>(Part::Drum)},
      {"all", kAllParts},
      {"gearbox", kAllParts & ~static_cast<unsigned>(Part::Drum)},
      {"gears", static_cast<unsigned>(Part::Stages) | static_cast<unsigned>(Part::Sun) |
                    static_cast<unsigned>(Part::Planets) | static_cast<unsigned>(Part::Ring)},
      {"planetary", static_cast<unsigned>(Part::Sun) | static_cast<unsigned>(Part::Planets) |
                        static_cast<unsigned>(Part::Ring) | static_cast<unsigned>(Part::Carrier)},
  };
  unsigned bits = 0;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    const auto it = names.find(name);
    if (it == names.end())
      throw std::invalid_argument("unknown part '" + name +
                                  "' (motor, stages, sun, planets, ring, carrier, drum, all, "
                                  "gearbox, gears, planetary)");
    bits |= it->second;
  }
  if (bits == 0) throw std::invalid_argument("no part selected");
  return PartSet(bits);
}

std::string PartSet::str() const {
  static const char* names[] = {"motor", "stages", "sun", "planets", "ring", "carrier", "drum"};
  std::string s;
  static_assert(sizeof(names) / sizeof(names[0]) == 7 && kAllParts == (1u << 7) - 1,
                "one name per part");
  for (int i = 0; i < 7; ++i)
    if (bits_ & (1u << i)) s += (s.empty() ? "" : ",") + std::string(names[i]);
  return s;
}

TrainScene::TrainScene(const DriveTrain& train) {
  buildPlanetary(train);
  buildStages(train);
  buildMotor(train);
  buildDrum(train);
}

void TrainScene::addItem(Part part, const std::string& name, const SimTK::MobilizedBody& body,
                         const SimTK::PolygonalMesh& mesh, const Transform& X_BD, const Vec3& color,
                         double specular, const SweptBound& bound,
                         const SimTK::PolygonalMesh& coarse) {
  SceneItem it;
  it.coarse = coarse;
  it.part = part;
  it.name = name;
  it.body = body;
  it.mesh = SimTK::DecorativeMesh(mesh);
  it.mesh.setTransform(X_BD).setColor(color);
  it.specular = specular;
  it.bound = bound;
  items_.push_back(it);
}

double TrainScene::toothPhase(const std::string& item_name) const {
  for (const auto& p : phases_)
    if (p.first == item_name) return p.second;
  throw std::out_of_range("no gear item '" + item_name + "'");
}

SimTK::Vec3 TrainScene::markerCentre(const std::string& gear_name) const {
  for (const auto& m : markers_)
    if (m.first == gear_name) return m.second;
  throw std::out_of_range("no marker on '" + gear_name + "'");
}

void TrainScene::addMarker(Part part, const std::string& gear, const SimTK::MobilizedBody& body,
                           double theta, double radius, double size, double z_face) {
  const Vec3 c(radius * std::cos(theta), radius * std::sin(theta), z_face);
  // It sweeps what its gear sweeps.
  const SweptBound bound = item(gear).bound;
  SimTK::PolygonalMesh m;
  // Standing slightly proud of the face so that it never fights the face for depth.
  addTube(m, Transform(c), 0.0, size, -0.1 * size, 0.15 * size, 24);
  addItem(part, gear + " marker", body, m, Transform(), kMarkerColor, 0.2, bound,
          SimTK::PolygonalMesh());
  markers_.push_back({gear, c});
}

const SceneItem& TrainScene::item(const std::string& name) const {
  for (const SceneItem& it : items_)
    if (it.name == name) return it;
  throw std::out_of_range("no scene item '" + name + "'");
}

void TrainScene::buildPlanetary(const DriveTrain& train) {
  const Model& model = train.getModel();
  const PlanetaryParams& pl = model.planetary;
  const PlanetaryGeometry& g = train.getGeometry();
  const double fw = pl.face_width;
  const double gap = kAxialGap * fw;
  const Vec3 axis(pl.carrier.x, pl.carrier.y, 0);
  face_front_z_ = 0.5 * fw;
  input_front_z_ = face_front_z_;

  const ToothForm fs = form(pl.z_s, pl.module, pl.alpha, pl.addendum, false);
  const ToothForm fp = form(pl.z_p, pl.module, pl.alpha, pl.addendum, false);
  const ToothForm fr = form(pl.z_r, pl.module, pl.alpha, pl.addendum, true);
  const double r_pin = kPinRadius * rootRadius(fp);
  const double r_rim = rootRadius(fr) + kRingRim * pl.module;

  // Load scale: the mesh force at the operating point, from the drum load through the stage.
  double M_d = train.calcOperatingLoad();
  if (!(M_d > 0)) M_d = model.drive.ideal.T_max * std::abs(totalRatio(model));
  const double T_sun = M_d / g.ratio;
  const double F_planet = std::max(1.0, T_sun / (pl.N * g.r_bs));

  // Sun, with its shaft stub towards the input side.
  {
    SimTK::PolygonalMesh m;
    SimTK::PolygonalMesh c;
    addGear(m, fs, 0.0, -0.5 * fw, 0.5 * fw);
    addTube(c, Transform(), 0.0, g.r_s, -0.5 * fw, 0.5 * fw, kCoarseSegments);
    for (SimTK::PolygonalMesh* x : {&m, &c})
      addTube(*x, Transform(), 0.0, 1.6 * kShaftRadius * rootRadius(fs), 0.5 * fw - gap,
              0.5 * fw + 1.5 * gap, x == &m ? 48 : 12);
    phases_.push_back({"sun", 0.0});
    addItem(Part::Sun, "sun", train.getSunBody(), m, rotZ(0.0), kSunColor, 0.5,
            {axis, tipRadius(fs), -0.5 * fw, 0.5 * fw + 1.5 * gap}, c);
    addMarker(Part::Sun, "sun", train.getSunBody(), 0.0, 0.72 * rootRadius(fs),
              kMarkerSize * pl.module, 0.5 * fw);
  }
  // Planets on the carrier: each phased to mesh the sun.
  double theta_p0 = 0;
  for (int n = 0; n < pl.N; ++n) {
    const double phi = pl.planet_angles.at(n);
    const double theta = externalMatePhase(pl.z_s, 0.0, pl.z_p, phi);
    if (n == 0) theta_p0 = theta;
    const std::string name = "planet " + std::to_string(n + 1);
    SimTK::PolygonalMesh m;
    SimTK::PolygonalMesh c;
    addGear(m, fp, kBoreClearance * r_pin, -0.5 * fw, 0.5 * fw);
    addTube(c, Transform(), kBoreClearance * r_pin, g.r_p, -0.5 * fw, 0.5 * fw, kCoarseSegments);
    phases_.push_back({name, theta});
    addItem(Part::Planets, name, train.getPlanetBody(n), m, rotZ(theta), kPlanetColor, 0.5,
            {axis, g.r_c + tipRadius(fp), -0.5 * fw, 0.5 * fw}, c);
    addMarker(Part::Planets, name, train.getPlanetBody(n), theta,
              0.5 * (kBoreClearance * r_pin + rootRadius(fp)), kMarkerSize * pl.module, 0.5 * fw);
  }
  // Ring, phased to mesh planet 1 (the assembly condition makes it mesh all of them).
  {
    const double theta = internalMatePhase(pl.z_p, theta_p0, pl.z_r, pl.planet_angles.at(0));
    SimTK::PolygonalMesh m;
    SimTK::PolygonalMesh c;
    addGear(m, fr, r_rim, -0.5 * fw, 0.5 * fw);
    addTube(c, Transform(), g.r_r, r_rim, -0.5 * fw, 0.5 * fw, 2 * kCoarseSegments);
    phases_.push_back({"ring", theta});
    addItem(Part::Ring, "ring", train.getRingBody(), m, rotZ(theta), kRingColor, 0.3,
            {axis, r_rim, -0.5 * fw, 0.5 * fw}, c);
    addMarker(Part::Ring, "ring", train.getRingBody(), theta, 0.5 * (rootRadius(fr) + r_rim),
              0.8 * kMarkerSize * pl.module, 0.5 * fw);
  }
  // Carrier: back plate, planet pins, output shaft towards the drum.
  const double plate_front = -0.5 * fw - gap, plate_back = plate_front - kPlateThick * fw;
  const double plate_r = std::min(g.r_c + 0.55 * g.r_p, tipRadius(fr) - pl.module);
  drum_front_z_ = plate_back - 3 * gap;
  {
    SimTK::PolygonalMesh fine, coarse;
    for (SimTK::PolygonalMesh* m : {&fine, &coarse}) {
      const int k = m == &fine ? 1 : 3;  // fewer segments in the coarse mesh
      addTube(*m, Transform(), 0.0, plate_r, plate_back, plate_front, 96 / k);
      for (int n = 0; n < pl.N; ++n) {
        const double phi = pl.planet_angles[n];
        const Vec3 c(g.r_c * std::cos(phi), g.r_c * std::sin(phi), 0);
        addTube(*m, Transform(c), 0.0, r_pin, plate_front - 0.5 * gap, 0.5 * fw + gap, 36 / k);
      }
      addTube(*m, Transform(), 0.0, kShaftRadius * 1.6 * rootRadius(fs), drum_front_z_ - gap,
              plate_back + 0.5 * gap, 48 / k);
    }
    addItem(Part::Carrier, "carrier", train.getCarrierBody(), fine, Transform(), kCarrierColor,
            0.35, {axis, plate_r, drum_front_z_ - gap, 0.5 * fw + gap}, coarse);
  }
  // Mesh-force cues at the pitch points, fixed in the carrier frame.
  for (int n = 0; n < pl.N; ++n) {
    const double phi = pl.planet_angles[n];
    const Vec3 u(std::cos(phi), std::sin(phi), 0);
    const int sp = static_cast<int>(contacts_.size());
    contacts_.push_back({&train.getSunPlanetMesh(n), train.getCarrierBody(), g.r_s * u, F_planet,
                         kCueRadius * pl.module});
    contacts_.push_back({&train.getRingPlanetMesh(n), train.getCarrierBody(), g.r_r * u, F_planet,
                         kCueRadius * pl.module});
    for (SceneItem& it : items_) {
      if (it.name == "sun") it.contacts.push_back(sp);
      if (it.name == "ring") it.contacts.push_back(sp + 1);
      if (it.name == "planet " + std::to_string(n + 1))
        it.contacts.insert(it.contacts.end(), {sp, sp + 1});
    }
  }
}

void TrainScene::buildStages(const DriveTrain& train) {
  const Model& model = train.getModel();
  if (model.stages.empty()) return;
  const PlanetaryParams& pl = model.planetary;
  const double gap = kAxialGap * pl.face_width;
  // Bodies by link, and their axes.
  std::map<std::string, std::pair<SimTK::MobilizedBody, Vec3>> bodies;
  bodies[model.motor.body.link] = {train.getMotorBody(),
                                   Vec3(model.motor.body.x, model.motor.body.y, 0)};
  for (std::size_t i = 0; i < model.shafts.size(); ++i)
    bodies[model.shafts[i].link] = {train.getStageBodies().at(i),
                                    Vec3(model.shafts[i].x, model.shafts[i].y, 0)};
  auto body = [&](const std::string& link) -> const std::pair<SimTK::MobilizedBody, Vec3>& {
    const auto it = bodies.find(link);
    if (it == bodies.end()) throw std::invalid_argument("viz: no body for stage link " + link);
    return it->second;
  };
  // Torque each body passes on at the operating point, from the sun backwards: the colour
  // scale of each stage's mesh force.
  double M_d = train.calcOperatingLoad();
  if (!(M_d > 0)) M_d = model.drive.ideal.T_max * std::abs(totalRatio(model));
  std::map<std::string, double> torque;
  torque[model.input_shaft.from] = M_d / train.getGeometry().ratio / model.input_shaft.ratio;
  std::vector<double> F_ref(model.stages.size(), 1.0);
  // Direction each body turns in (the motor forwards; each external pair reverses): the
  // loaded flank, and so the sign of the mesh deflection, follows the driver's direction.
  std::map<std::string, double> turn;
  turn[model.motor.body.link] = 1;
  for (const SpurStageParams& st : model.stages)
    turn[st.driven] = -(turn.count(st.driver) ? turn[st.driver] : 1.0);
  for (std::size_t k = model.stages.size(); k-- > 0;) {
    const SpurStageParams& st = model.stages[k];
    const double T2 = torque.count(st.driven) ? torque[st.driven] : 0.0;
    const double rb2 = 0.5 * st.module * st.z_2 * std::cos(st.alpha);
    F_ref[k] = std::max(1.0, T2 / rb2) * (turn.count(st.driver) ? turn[st.driver] : 1.0);
    torque[st.driver] += T2 * st.z_1 / st.z_2;
  }
  // Layers towards +z, the stage nearest the sun first; each body gets a shaft through all
  // of its gears.
  struct ShaftSpan {
    double z0 = 1e30, z1 = -1e30, r = 1e30;
  };
  std::map<std::string, ShaftSpan> spans;
  double z = face_front_z_ + 2 * gap;
  for (std::size_t k = model.stages.size(); k-- > 0;) {
    const SpurStageParams& st = model.stages[k];
    const auto& b1 = body(st.driver);
    const auto& b2 = body(st.driven);
    const double z0 = z, z1 = z + st.face_width;
    const ToothForm f1 = form(st.z_1, st.module, st.alpha, st.addendum, false);
    const ToothForm f2 = form(st.z_2, st.module, st.alpha, st.addendum, false);
    const Vec3 d = b2.second - b1.second;
    const double beta = std::atan2(d[1], d[0]);
    const double theta2 = externalMatePhase(st.z_1, 0.0, st.z_2, beta);
    for (int side = 0; side < 2; ++side) {
      const ToothForm& f = side == 0 ? f1 : f2;
      const std::string& link = side == 0 ? st.driver : st.driven;
      ShaftSpan& sp = spans[link];
      sp.z0 = std::min(sp.z0, z0);
      sp.z1 = std::max(sp.z1, z1);
      sp.r = std::min(sp.r, kShaftRadius * rootRadius(f));
    }
    const Vec3 tint = kStageColor * (k % 2 == 0 ? 1.0 : 0.9);
    for (int side = 0; side < 2; ++side) {
      const ToothForm& f = side == 0 ? f1 : f2;
      const auto& b = side == 0 ? b1 : b2;
      const std::string name = st.name + (side == 0 ? " pinion" : " wheel");
      const double r_bore = 0.999 * spans[side == 0 ? st.driver : st.driven].r;
      SimTK::PolygonalMesh m, c;
      const double bore = std::min(r_bore, 0.9 * rootRadius(f));
      addGear(m, f, bore, z0, z1);
      addTube(c, Transform(), bore, pitchRadiusOf(f), z0, z1, kCoarseSegments);
      const double theta = side == 0 ? 0.0 : theta2;
      phases_.push_back({name, theta});
      addItem(Part::Stages, name, b.first, m, rotZ(theta), tint, 0.5,
              {b.second, tipRadius(f), z0, z1}, c);
      items_.back().contacts.push_back(static_cast<int>(contacts_.size()));
      addMarker(Part::Stages, name, b.first, theta, 0.5 * (bore + rootRadius(f)),
                kMarkerSize * st.module, z1);
    }
    const double r1 = 0.5 * st.module * st.z_1;
    const Vec3 pitch = b1.second + r1 * d / d.norm() + Vec3(0, 0, 0.5 * (z0 + z1));
    contacts_.push_back({train.getStageMeshes().at(k), train.getMatterSubsystem().getGround(),
                         pitch, F_ref[k], kCueRadius * st.module});
    z = z1 + gap;
  }
  input_front_z_ = z;
  // The body feeding the sun carries its shaft back to the planetary (the input shaft).
  const auto& feed = body(model.input_shaft.from);
  if (spans.count(model.input_shaft.from)) {
    ShaftSpan& sp = spans[model.input_shaft.from];
    if ((feed.second - Vec3(pl.carrier.x, pl.carrier.y, 0)).norm() < 1e-6)
      sp.z0 = face_front_z_ + 0.5 * gap;
  }
  for (const auto& [link, sp] : spans) {
    const auto& b = body(link);
    const bool is_motor = link == model.motor.body.link;
    SimTK::PolygonalMesh m, c;
    addTube(m, Transform(), 0.0, sp.r, sp.z0 - gap, sp.z1 + gap, 32);
    addTube(c, Transform(), 0.0, sp.r, sp.z0 - gap, sp.z1 + gap, 8);
    addItem(is_motor ? Part::Motor : Part::Stages, link + " shaft", b.first, m, Transform(),
            kStageColor * 0.8, 0.3, {b.second, sp.r, sp.z0 - gap, sp.z1 + gap}, c);
  }
}

void TrainScene::buildMotor(const DriveTrain& train) {
  const Model& model = train.getModel();
  const BodyParams& b = model.motor.body;
  const double fw = model.planetary.face_width;
  const double gap = kAxialGap * fw;
  // A solid steel cylinder with the rotor's mass and inertia: J = m r^2 / 2, m = rho pi r^2 L.
  const double r = b.mass > 0 && b.J > 0 ? std::sqrt(2 * b.J / b.mass) : 0.1;
  double L = b.mass > 0 ? b.mass / (kSteelDensity * kPi * r * r) : 2 * r;
  L = std::clamp(L, 0.5 * r, 6 * r);
  const double z0 = input_front_z_ + 2 * gap, z1 = z0 + L;
  SimTK::PolygonalMesh m, c;
  addTube(m, Transform(), 0.3 * r, r, z0, z1, 64);
  addTube(m, Transform(), 0.0, 0.3 * r, z0 - 2 * gap, z1 + 2 * gap, 32);
  addTube(c, Transform(), 0.0, r, z0, z1, kCoarseSegments);
  // Rotor bars along the surface so that its turning shows.
  constexpr int kBars = 8;
  for (int i = 0; i < kBars; ++i)
    addBox(m, rotZ(kTwoPi * i / kBars) * Transform(Vec3(r, 0, 0.5 * (z0 + z1))),
           Vec3(0.08 * r, 0.06 * r, 0.48 * L));
  addItem(Part::Motor, "motor", train.getMotorBody(), m, Transform(), kMotorColor, 0.35,
          {Vec3(b.x, b.y, 0), 1.08 * r, z0 - 2 * gap, z1 + 2 * gap}, c);
}

void TrainScene::buildDrum(const DriveTrain& train) {
  const DrumParams& d = train.getModel().drum;
  const double D = d.D;
  const double W = kDrumWidth * D;
  const double z1 = drum_front_z_, z0 = z1 - W;
  const double r_h = kDrumHub * D, r_v = kVaneTip * D;
  const int vanes = std::max(1, d.m_l);
  const double wrap = kVaneWrap * kTwoPi / vanes;
  const Vec3 axis(d.body.x, d.body.y, 0);
  {
    SimTK::PolygonalMesh m, c;
    addTube(m, Transform(), 0.0, r_h, z0, z1, 128);
    addTube(c, Transform(), 0.0, r_h, z0, z1, 2 * kCoarseSegments);
    addItem(Part::Drum, "drum hub", train.getDrumBody(), m, Transform(), kHubColor, 0.3,
            {axis, r_h, z0, z1}, c);
  }
  {
    SimTK::PolygonalMesh fine, coarse;
    for (SimTK::PolygonalMesh* m : {&fine, &coarse}) {
      const bool f = m == &fine;
      for (int v = 0; v < vanes; ++v)
        addHelicalVane(*m, 0.98 * r_h, r_v, kVaneThick * D, z0, z1, kTwoPi * v / vanes, wrap,
                       f ? 32 : 8);
      // End ring at the coal face.
      addTube(*m, Transform(), 0.0, r_v + 0.01 * D, z0 - 0.04 * D, z0,
              f ? 128 : 2 * kCoarseSegments);
    }
    addItem(Part::Drum, "drum vanes", train.getDrumBody(), fine, Transform(), kVaneColor, 0.25,
            {axis, r_v + 0.01 * D, z0 - 0.04 * D, z1}, coarse);
  }
  // Picks: N_l transversal lines across the width, m_l picks on each (one per vane), the
  // conical tip on the pick-tip circle D/2, leaning into the cut at the attack angle.
  SimTK::PolygonalMesh m, c;
  const double a = d.alpha_a > 0 ? d.alpha_a : kPi / 4;
  const double reach = 0.5 * D - r_v;
  const double len = reach / std::sin(a);
  for (int i = 0; i < d.N_l; ++i) {
    const double u = (i + 0.5) / d.N_l;
    const double z = z0 + u * W;
    for (int v = 0; v < vanes; ++v) {
      const double theta = kTwoPi * v / vanes + wrap * u;
      // In a frame at the pick's angle: x radial, y along the cut (the drum turns +z).
      const SimTK::Rotation R(theta, SimTK::ZAxis);
      const Vec3 tip = R * Vec3(0.5 * D, 0, z);
      const Vec3 axis_dir = R * Vec3(std::sin(a), std::cos(a), 0);
      const Vec3 base = tip - len * axis_dir;
      const SimTK::Rotation Rp(SimTK::UnitVec3(axis_dir), SimTK::ZAxis);
      addCone(m, Transform(Rp, base), kPickRadius * D, len, 12);
      addCone(c, Transform(Rp, base), kPickRadius * D, len, 4);
      addBox(m, Transform(R, R * Vec3(r_v + 0.25 * reach, 0, z)),
             Vec3(0.3 * reach, 0.025 * D, 0.02 * D));
    }
  }
  addItem(Part::Drum, "picks", train.getDrumBody(), m, Transform(), kPickColor, 0.6,
          {axis, 0.5 * D, z0, z1}, c);
}

SceneFrame TrainScene::capture(const SimTK::State& s) const {
  SceneFrame f;
  f.t = s.getTime();
  f.X_GB.reserve(items_.size());
  for (const SceneItem& it : items_) f.X_GB.push_back(it.body.getBodyTransform(s));
  for (const ContactSpot& c : contacts_) {
    f.contact_p.push_back(c.frame.getBodyTransform(s) * c.p_F);
    f.contact_load.push_back(c.mesh->calcMeshForce(s) / c.F_ref);
  }
  return f;
}

}  // namespace shearer::viz
