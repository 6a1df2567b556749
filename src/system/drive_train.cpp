#include "system/drive_train.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "forces/constants.h"
#include "system/steady_state.h"

namespace shearer {
namespace {

// The law of one mesh, its damping from the mean of its stiffness law (docs/theory.md
// section 3.2): the rectangular mean, or the mean of the tooth-geometry stiffness.
GearMeshLaw dampedMeshLaw(const MeshParams& m, double eps, const tvms::GearPair& pair,
                          bool switching, double J1, double r_b1, double J2, double r_b2) {
  GearMeshLaw law = gearMeshLaw(m, eps, pair, switching);
  law.c = meshDamping(m.zeta, law.meanStiffness(), J1, r_b1, J2, r_b2);
  return law;
}

/// Below this drum speed the cutting torque fades out (a pick that does not move forward
/// cuts nothing), rad/s.
constexpr double kCuttingFadeSpeed = 0.01;
/// From rest: the haul starts this long after the drive's run-up, s, and ramps this long, s.
constexpr double kHaulStartDelay = 0.2;
constexpr double kHaulStartRamp = 0.5;

SimTK::Body::Rigid rigidBody(const BodyParams& b) {
  // Only the polar inertia matters on a Pin about z; transverse values keep it valid.
  return SimTK::Body::Rigid(
      SimTK::MassProperties(b.mass, SimTK::Vec3(0), SimTK::Inertia(0.6 * b.J, 0.6 * b.J, b.J)));
}

MeshParams stripped(MeshParams m, const BuildOptions& o) {
  if (!o.damping) m.zeta = 0;
  if (!o.profile_error) m.e_a = 0;
  return m;
}

}  // namespace

DriveTrain::DriveTrain(const Model& model, const BuildOptions& options)
    : model_(model), opt_(options), matter_(system_), forces_(system_) {
  geom_ = planetaryGeometry(model_.planetary);
  if (totalRatio(model_) <= 0)
    throw std::invalid_argument("model '" + model_.name +
                                "': the gear chain turns the drum backwards");
  build();
}

SimTK::MobilizedBody DriveTrain::addPin(SimTK::MobilizedBody& parent, const BodyParams& b, double x,
                                        double y) {
  return SimTK::MobilizedBody::Pin(parent, SimTK::Transform(SimTK::Vec3(x, y, 0)), rigidBody(b),
                                   SimTK::Transform());
}

const SimTK::MobilizedBody& DriveTrain::bodyByLink(const std::string& link) const {
  if (link == model_.motor.body.link) return motor_;
  if (link == model_.planetary.sun.link) return sun_;
  if (link == model_.planetary.carrier.link) return carrier_;
  if (link == model_.planetary.ring.link) return ring_;
  if (link == model_.drum.body.link) return drum_;
  for (std::size_t i = 0; i < stage_links_.size(); ++i)
    if (stage_links_[i] == link) return stage_bodies_[i];
  throw std::invalid_argument("model '" + model_.name + "': no body for link '" + link + "'");
}

void DriveTrain::build() {
  SimTK::MobilizedBody& ground = matter_.updGround();
  const PlanetaryParams& pl = model_.planetary;
  const MotorParams& mo = model_.motor;
  motor_ = addPin(ground, mo.body, mo.body.x, mo.body.y);
  for (const BodyParams& b : model_.shafts) {
    stage_bodies_.push_back(addPin(ground, b, b.x, b.y));
    stage_links_.push_back(b.link);
  }
  const double cx = pl.carrier.x, cy = pl.carrier.y;
  sun_ = addPin(ground, pl.sun, cx, cy);
  carrier_ = addPin(ground, pl.carrier, cx, cy);
  for (int n = 0; n < pl.N; ++n) {
    const double phi = pl.planet_angles.at(n);
    planets_.push_back(
        addPin(carrier_, pl.planet, geom_.r_c * std::cos(phi), geom_.r_c * std::sin(phi)));
  }
  ring_ = addPin(ground, pl.ring, cx, cy);
  drum_ = addPin(ground, model_.drum.body, model_.drum.body.x, model_.drum.body.y);

  // Planetary meshes in the carrier frame.
  const MeshParams sp = stripped(pl.sun_planet, opt_), rp = stripped(pl.ring_planet, opt_);
  const GearMeshLaw law_sp = dampedMeshLaw(sp, geom_.eps_sp, sunPlanetPair(pl), opt_.switching,
                                           pl.sun.J, geom_.r_bs, pl.planet.J, geom_.r_bp);
  const GearMeshLaw law_rp = dampedMeshLaw(rp, geom_.eps_rp, ringPlanetPair(pl), opt_.switching,
                                           pl.ring.J, geom_.r_br, pl.planet.J, geom_.r_bp);
  for (int n = 0; n < pl.N; ++n) {
    const double phi = pl.planet_angles[n];
    const SimTK::Vec2 cp(geom_.r_c * std::cos(phi), geom_.r_c * std::sin(phi));
    GearMeshGeometry ge;
    ge.internal = false;
    ge.r_b1 = geom_.r_bs;
    ge.r_b2 = geom_.r_bp;
    ge.z_1 = pl.z_s;
    ge.gamma = geom_.gamma_s[n];
    ge.alpha = pl.alpha;
    ge.c_2 = cp;
    ge.gear1_absolute = true;
    ge.gear2_absolute = false;
    sp_.push_back(&GearMesh::add(forces_, sun_, planets_[n], carrier_,
                                 withPlanetFaults(law_sp, pl, geom_, n, PlanetMesh::Sun), ge,
                                 opt_.mesh_form));
    GearMeshGeometry gi = ge;
    gi.internal = true;
    gi.r_b1 = geom_.r_br;
    gi.z_1 = pl.z_r;
    gi.gamma = geom_.gamma_r[n];
    rp_.push_back(&GearMesh::add(forces_, ring_, planets_[n], carrier_,
                                 withPlanetFaults(law_rp, pl, geom_, n, PlanetMesh::Ring), gi,
                                 opt_.mesh_form));
  }
  // Explicit parallel stages on fixed axes.
  for (const SpurStageParams& st : model_.stages) {
    const SimTK::MobilizedBody& b1 = bodyByLink(st.driver);
    const SimTK::MobilizedBody& b2 = bodyByLink(st.driven);
    const BodyParams* p1 = st.driver == mo.body.link ? &mo.body : nullptr;
    const BodyParams* p2 = nullptr;
    for (const BodyParams& b : model_.shafts) {
      if (b.link == st.driver) p1 = &b;
      if (b.link == st.driven) p2 = &b;
    }
    if (!p1 || !p2)
      throw std::invalid_argument("parallel stage '" + st.name +
                                  "': driver or driven body missing");
    const double eps = contactRatioExternal(st.module, st.z_1, st.z_2, st.alpha, st.addendum);
    const MeshParams m = stripped(st.mesh, opt_);
    GearMeshGeometry g;
    g.r_b1 = baseRadius(st.module, st.z_1, st.alpha);
    g.r_b2 = baseRadius(st.module, st.z_2, st.alpha);
    g.z_1 = st.z_1;
    g.gamma = st.phase;
    g.alpha = st.alpha;
    g.c_1 = SimTK::Vec2(p1->x, p1->y);
    g.c_2 = SimTK::Vec2(p2->x, p2->y);
    stage_meshes_.push_back(&GearMesh::add(
        forces_, b1, b2, matter_.getGround(),
        dampedMeshLaw(m, eps, stagePair(st), opt_.switching, p1->J, g.r_b1, p2->J, g.r_b2), g,
        opt_.mesh_form));
    stage_gears_.push_back(b1);
  }
  if (opt_.switching && opt_.switch_stops) {
    auto stops = std::make_unique<MeshSwitchStops>();
    for (int n = 0; n < getNumPlanets(); ++n) {
      stops->add(sun_, carrier_, true, *sp_[n]);
      stops->add(ring_, carrier_, true, *rp_[n]);
    }
    for (std::size_t i = 0; i < stage_meshes_.size(); ++i)
      stops->add(stage_gears_[i], matter_.getGround(), true, *stage_meshes_[i]);
    if (!stops->empty()) {
      switch_stops_ = stops.get();
      system_.addEventHandler(stops.release());
    }
  }
  // Shafts and ring support.
  auto shaftLaw = [&](const ShaftParams& sh) { return shaftCouplingLaw(sh, opt_.damping); };
  input_ = &ShaftCoupling::add(forces_, bodyByLink(model_.input_shaft.from),
                               bodyByLink(model_.input_shaft.to), shaftLaw(model_.input_shaft));
  output_ = &ShaftCoupling::add(forces_, bodyByLink(model_.output_shaft.from),
                                bodyByLink(model_.output_shaft.to), shaftLaw(model_.output_shaft));
  ring_support_ = &RingSupport::add(forces_, ring_, pl.k_r, opt_.damping ? pl.c_r : 0.0);

  // Drum load.
  if (opt_.load == LoadKind::Goktan) {
    GoktanDrumLoad::Options lo;
    lo.form = model_.drum.chip_depth == ChipDepthMode::Delayed ? ChipDepthForm::Delayed
                                                               : ChipDepthForm::QuasiStatic;
    lo.sigma_t = model_.op.hard ? model_.coal.sigma_t_hard : model_.coal.sigma_t_soft;
    lo.v_q = model_.op.v_q;
    lo.kappa = model_.drum.kappa;
    lo.bandwidth = model_.drum.fluct_bandwidth;
    lo.seed = opt_.seed;
    lo.fade_speed = kCuttingFadeSpeed;
    lo.pre_history_speed = model_.op.w_m / totalRatio(model_);
    const GoktanParams g = goktanParams(model_.drum, model_.coal);
    if (model_.drum.load == DrumLoadForm::Picks) {
      load_ = &PickDrumLoad::add(system_, forces_, drum_, g, pickLayout(model_.drum), lo);
      static_load_ = addStaticTorque(forces_, drum_);
    } else {
      load_ = &GoktanDrumLoad::add(system_, forces_, drum_, g, lo);
    }
  } else if (opt_.load == LoadKind::Constant) {
    constant_load_ = SimTK::Force::MobilityConstantForce(forces_, drum_, 0, -opt_.M_const);
  }

  monitor_ = new RunMonitor();
  system_.addEventReporter(monitor_);

  // Drive.
  if (!opt_.drive) return;
  static_torque_ = addStaticTorque(forces_, motor_);
  drive_type_ = opt_.use_model_drive ? model_.drive.type : DriveType::Ideal;
  if (drive_type_ == DriveType::Ideal) {
    ideal_ = &IdealSpeedDrive::add(forces_, motor_, model_.drive.ideal, model_.op.w_m);
    return;
  }
  const InductionMachineParams& mp = mo;
  if (const DtcParams* d = model_.drive.selectedDtc()) {
    DtcReferenceRamp ramp;
    ramp.enabled = true;
    ramp.w_ref0 = model_.op.w_m;
    dtc_ = &DtcInductionMotor::add(forces_, motor_, mp, *d,
                                   DtcInductionMotor::Sampling::EventHandler, ramp);
    machine_ = dtc_;
  } else {
    grid_ = &GridInductionMotor::add(forces_, motor_, mp, *model_.drive.selectedGrid());
    machine_ = grid_;
  }
}

RhsParts DriveTrain::calcRhsParts() const {
  RhsParts p;
  for (const auto* list : {&sp_, &rp_, &stage_meshes_})
    for (const GearMesh* m : *list) p.custom.push_back(m);
  p.custom.push_back(input_);
  p.custom.push_back(output_);
  p.custom.push_back(ring_support_);
  if (load_) p.custom.push_back(load_);
  if (ideal_) {
    p.custom.push_back(ideal_);
    p.z_sources.push_back(ideal_);
  }
  if (machine_) {
    p.custom.push_back(machine_);
    p.z_sources.push_back(machine_);
  }
  for (const SimTK::Force* f : {&static_torque_, &static_load_, &constant_load_})
    if (!f->isEmptyHandle()) p.others.push_back(*f);
  // The generalized mesh form applies mobility forces only; every other element does.
  p.mobility_forces_only = opt_.mesh_form == MeshForceForm::Generalized;
  return p;
}

SimTK::State DriveTrain::makeState() {
  SimTK::State s = system_.realizeTopology();
  system_.realizeModel(s);
  return s;
}

void DriveTrain::setSteadyRolling(SimTK::State& s, double w_m) const {
  s.setTime(0);
  s.updQ() = 0;
  s.updU() = shearer::rollingSpeeds(*this, s, w_m);
  setSpeedReference(s, w_m);
  if (load_) load_->setSteadyHistory(s, w_m / totalRatio(model_));
  solveStaticEquilibrium(*this, static_torque_, static_load_, s, w_m);
}

void DriveTrain::setAtRest(SimTK::State& s) const {
  s.setTime(0);
  s.updQ() = 0;
  s.updU() = 0;
  if (ideal_) ideal_->setIntegral(s, 0);
  setSpeedReference(s, model_.op.w_m);
  if (load_) {
    load_->setSteadyHistory(s, load_->getPreHistorySpeed(s));
    // A shearer runs its drum up before it cuts: with the haul on, a slow drum takes ever
    // deeper chips and the load stalls the motor. The haul stays off until the drive has
    // reached the operating speed (at its rate limit, or 0.5 s for the ideal drive), then
    // ramps to the operating haul speed over 0.5 s.
    const double ramp_max = dtc_ ? dtc_->getDtcParams().ramp_max : 0.0;
    const double ramp =
        drive_type_ == DriveType::Dtc && ramp_max > 0 ? model_.op.w_m / ramp_max : 0.5;
    load_->setHaulRamp(s, 0, 0, 0);
    load_->setHaulRamp(s, ramp + kHaulStartDelay, ramp + kHaulStartDelay + kHaulStartRamp,
                       model_.op.v_q);
  }
}

void DriveTrain::setSpeedReference(SimTK::State& s, double w_ref) const {
  if (ideal_) ideal_->setSpeedReference(s, w_ref);
  if (dtc_) dtc_->setSpeedReference(s, w_ref);
}

void DriveTrain::setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const {
  if (ideal_) ideal_->setSpeedRamp(s, t0, t1, w1);
  if (dtc_) dtc_->setSpeedRamp(s, t0, t1, w1);
}

double DriveTrain::getSpeedReference(const SimTK::State& s) const {
  if (ideal_) return ideal_->getSpeedReference(s);
  if (dtc_) return dtc_->getRampedSpeedReference(s);
  return std::numeric_limits<double>::quiet_NaN();
}

double DriveTrain::getFilteredRmsCurrent(const SimTK::State& s) const {
  return machine_ ? machine_->getFilteredRmsCurrent(s) : std::numeric_limits<double>::quiet_NaN();
}

double DriveTrain::calcPhaseCurrentA(const SimTK::State& s) const {
  return machine_ ? machine_->calcPhaseCurrents(s).a : std::numeric_limits<double>::quiet_NaN();
}

double DriveTrain::calcStatorCurrentPeak(const SimTK::State& s) const {
  return machine_ ? machine_->calcStatorCurrentMagnitude(s)
                  : std::numeric_limits<double>::quiet_NaN();
}

double DriveTrain::calcStatorFlux(const SimTK::State& s) const {
  return machine_ ? machine_->calcTrueFluxMagnitude(s) : std::numeric_limits<double>::quiet_NaN();
}

void DriveTrain::setHaulRamp(SimTK::State& s, double t0, double t1, double v1) const {
  if (load_) load_->setHaulRamp(s, t0, t1, v1);
}

double DriveTrain::getHaulSpeed(const SimTK::State& s) const {
  return load_ ? load_->getHaulSpeed(s) : 0.0;
}

void DriveTrain::setTensileStrength(SimTK::State& s, double sigma_t) const {
  if (load_) load_->setTensileStrength(s, sigma_t);
}

double DriveTrain::getDrumAcceleration(const SimTK::State& s) const {
  return drum_.getOneUDot(s, 0);
}

double DriveTrain::calcMotorTorque(const SimTK::State& s) const {
  if (machine_) return machine_->calcTorque(s);
  return ideal_ ? ideal_->calcTorque(s) : 0.0;
}

double DriveTrain::calcCuttingTorque(const SimTK::State& s) const {
  if (load_) return load_->calcCuttingTorque(s);
  if (opt_.load == LoadKind::Constant) return opt_.M_const;
  return 0.0;
}

double DriveTrain::calcDrumShaftTorque(const SimTK::State& s) const {
  return output_->calcTorque(s);
}

double DriveTrain::calcInputShaftTorque(const SimTK::State& s) const {
  return input_->calcTorque(s);
}

double DriveTrain::calcSunTorque(const SimTK::State& s) const {
  return model_.input_shaft.ratio * input_->calcTorque(s);
}

double DriveTrain::calcChipDepth(const SimTK::State& s) const {
  return load_ ? load_->calcChipDepth(s) : 0.0;
}

double DriveTrain::calcKineticEnergy(const SimTK::State& s) const {
  return matter_.calcKineticEnergy(s);
}

double DriveTrain::calcPotentialEnergy(const SimTK::State& s) const {
  return system_.calcPotentialEnergy(s);
}

double DriveTrain::calcDissipatedPower(const SimTK::State& s) const {
  double P = input_->calcDissipatedPower(s) + output_->calcDissipatedPower(s) +
             ring_support_->calcDissipatedPower(s);
  for (const auto* m : sp_) P += m->calcDissipatedPower(s);
  for (const auto* m : rp_) P += m->calcDissipatedPower(s);
  for (const auto* m : stage_meshes_) P += m->calcDissipatedPower(s);
  return P;
}

double DriveTrain::calcDrivePower(const SimTK::State& s) const {
  return calcMotorTorque(s) * getMotorSpeed(s);
}

double DriveTrain::calcLoadPower(const SimTK::State& s) const {
  return calcCuttingTorque(s) * getDrumSpeed(s);
}

double DriveTrain::calcOperatingLoad() const {
  const double w_d = model_.op.w_m / totalRatio(model_);
  return steadyDrumTorque(model_, w_d, model_.op.v_q,
                          model_.op.hard ? model_.coal.sigma_t_hard : model_.coal.sigma_t_soft);
}

}  // namespace shearer

namespace shearer {

double DriveTrain::calcEquivalentInertia() const {
  SimTK::State s = system_.realizeTopology();
  s.updU() = shearer::rollingSpeeds(*this, s, 1.0);
  system_.realize(s, SimTK::Stage::Velocity);
  return 2.0 * matter_.calcKineticEnergy(s);
}

double DriveTrain::calcNoLoadCurrent() const {
  const double L_s = model_.motor.L_ls + model_.motor.L_m;
  if (!(L_s > 0)) return 0.0;
  // The flux the drive holds at no load: the DTC reference; on the grid, the winding voltage
  // over the grid's angular frequency; for the ideal source, the motor's rated flux.
  double psi = 0;
  if (const DtcParams* d = model_.drive.selectedDtc()) {
    psi = d->psi_ref;
  } else if (const GridSupply* g = model_.drive.selectedGrid()) {
    psi = g->calcWindingVoltagePeak() / (kTwoPi * g->f);
  } else {
    psi = std::sqrt(2.0 / 3.0) * model_.motor.V_rated / (2 * kPi * model_.motor.f_rated);
  }
  return psi / L_s / std::sqrt(2.0);
}

}  // namespace shearer
