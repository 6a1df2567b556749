#include "forces/ideal_speed_drive.h"

#include <algorithm>

#include "forces/param_checks.h"

namespace shearer {

namespace {

/// Owner named in every parameter message of this element.
const char* const kOwner = "ideal drive";

}  // namespace

void IdealDriveLaw::validate() const {
  checks::requirePositive(kOwner, "proportional gain Kp", "N m s/rad", Kp);
  checks::requireNonNegative(kOwner, "integral gain Ki", "N m/rad", Ki);
  checks::requireNonNegative(kOwner, "torque limit T_max", "N m", T_max);
}

double IdealDriveLaw::torque(double e, double I) const {
  const double T = Kp * e + Ki * I;
  return T_max > 0 ? std::clamp(T, -T_max, T_max) : T;
}

double IdealDriveLaw::integralRate(double e, double I) const {
  if (T_max <= 0) return e;
  const double T = Kp * e + Ki * I;
  if ((T >= T_max && e > 0) || (T <= -T_max && e < 0)) return 0.0;
  return e;
}

IdealSpeedDrive& IdealSpeedDrive::add(SimTK::GeneralForceSubsystem& forces,
                                      const SimTK::MobilizedBody& motor, const IdealDriveLaw& law,
                                      double w_ref) {
  auto* impl = new IdealSpeedDrive(forces, motor, law, w_ref);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

IdealSpeedDrive::IdealSpeedDrive(const SimTK::GeneralForceSubsystem& forces,
                                 const SimTK::MobilizedBody& motor, const IdealDriveLaw& law,
                                 double w_ref)
    : forces_(&forces), motor_(motor), motor_pin_(motor), law_(law), w_ref0_(w_ref) {
  law_.validate();
}

void IdealSpeedDrive::realizeTopology(SimTK::State& s) const {
  z_index_ = forces_->allocateZ(s, SimTK::Vector(1, 0.0));
  ref_index_ = forces_->allocateDiscreteVariable(
      s, SimTK::Stage::Dynamics, new SimTK::Value<LinearRamp>(LinearRamp{0, 0, w_ref0_, w_ref0_}));
}

double IdealSpeedDrive::getSpeedReference(const SimTK::State& s) const {
  return SimTK::Value<LinearRamp>::downcast(forces_->getDiscreteVariable(s, ref_index_))
      .get()
      .value(s.getTime());
}

void IdealSpeedDrive::setSpeedReference(SimTK::State& s, double w_ref) const {
  SimTK::Value<LinearRamp>::downcast(forces_->updDiscreteVariable(s, ref_index_)).upd() =
      LinearRamp{s.getTime(), s.getTime(), w_ref, w_ref};
}

void IdealSpeedDrive::setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const {
  auto& r = SimTK::Value<LinearRamp>::downcast(forces_->updDiscreteVariable(s, ref_index_)).upd();
  r = r.rampedTo(t0, t1, w1);
}

double IdealSpeedDrive::getIntegral(const SimTK::State& s) const {
  return forces_->getZ(s)[z_index_];
}

void IdealSpeedDrive::setIntegral(SimTK::State& s, double I) const {
  forces_->updZ(s)[z_index_] = I;
}

double IdealSpeedDrive::calcTorque(const SimTK::State& s) const {
  return law_.torque(getSpeedReference(s) - motor_pin_.getU(s), getIntegral(s));
}

double IdealSpeedDrive::calcPower(const SimTK::State& s) const {
  return calcTorque(s) * motor_pin_.getU(s);
}

void IdealSpeedDrive::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                                SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  motor_pin_.applyMobilityForce(s, calcTorque(s), mobilityForces);
}

void IdealSpeedDrive::realizeDynamics(const SimTK::State& s) const {
  const double e = getSpeedReference(s) - motor_pin_.getU(s);
  forces_->updZDot(s)[z_index_] = law_.integralRate(e, getIntegral(s));
}

void IdealSpeedDrive::calcZDot(const SimTK::State& s, double* zdot) const {
  const double e = getSpeedReference(s) - motor_pin_.getU(s);
  zdot[s.getZStart(forces_->getMySubsystemIndex()) + z_index_] =
      law_.integralRate(e, getIntegral(s));
}

void IdealSpeedDrive::realizeModel(SimTK::State& s) const {
  motor_pin_.realizeModel(s);
}

}  // namespace shearer
