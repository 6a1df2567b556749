#include "forces/dtc_induction_motor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {

namespace {

// Samples the controller at a fixed period.
class ControllerSampler : public SimTK::PeriodicEventHandler {
 public:
  ControllerSampler(const DtcInductionMotor& motor, double period)
      : SimTK::PeriodicEventHandler(period), motor_(motor) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    motor_.sampleController(s);
  }

 private:
  const DtcInductionMotor& motor_;
};

}  // namespace

// Feeds the reference ramp to the controller every T_speed, while the ramp runs and once at
// its end, so a constant reference set by setSpeedReference is not overwritten.
class DtcInductionMotor::RampUpdater : public SimTK::PeriodicEventHandler {
 public:
  explicit RampUpdater(const DtcInductionMotor& motor)
      : SimTK::PeriodicEventHandler(motor.dtc_.T_speed), motor_(motor) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    const LinearRamp& ramp = motor_.getRamp(s);
    if (s.getTime() <= ramp.t1 + motor_.dtc_.T_speed)
      motor_.commandSpeedReference(s, ramp.value(s.getTime()));
  }

 private:
  const DtcInductionMotor& motor_;
};

// ---- construction ------------------------------------------------------------------------

DtcInductionMotor::DtcInductionMotor(const SimTK::GeneralForceSubsystem& forces,
                                     const SimTK::MobilizedBody& motor,
                                     const InductionMachineParams& machine, const DtcParams& dtc,
                                     const DtcReferenceRamp& ramp)
    : InductionMotorElement(forces, motor, machine), dtc_(dtc), ramp_(ramp) {
  dtc_.validate();
  RmsMeterParams meter;
  meter.T_sample = dtc_.T_s;
  setMeter(meter);
}

DtcInductionMotor& DtcInductionMotor::add(SimTK::GeneralForceSubsystem& forces,
                                          const SimTK::MobilizedBody& motor,
                                          const InductionMachineParams& machine,
                                          const DtcParams& dtc, Sampling sampling,
                                          const DtcReferenceRamp& ramp) {
  auto* impl = new DtcInductionMotor(forces, motor, machine, dtc, ramp);
  SimTK::Force::Custom(forces, impl);
  if (sampling == Sampling::EventHandler)
    forces.updSystem().addEventHandler(new ControllerSampler(*impl, dtc.T_s));
  // After the sampler: at a common time the controller samples first, then takes the ramp.
  if (ramp.enabled) forces.updSystem().addEventHandler(new RampUpdater(*impl));
  return *impl;
}

void DtcInductionMotor::allocateSupplyState(SimTK::State& s) const {
  // The switch states feed the flux derivatives: a change invalidates Dynamics.
  dtc_index_ = s.allocateDiscreteVariable(getForcesIndex(), SimTK::Stage::Dynamics,
                                          new SimTK::Value<DtcState>(DtcState{}));
  if (ramp_.enabled) {
    ramp_index_ = s.allocateDiscreteVariable(
        getForcesIndex(), SimTK::Stage::Dynamics,
        new SimTK::Value<LinearRamp>(LinearRamp{0, 0, ramp_.w_ref0, ramp_.w_ref0}));
  }
}

// ---- helpers -----------------------------------------------------------------------------

DtcState& DtcInductionMotor::updDtcState(SimTK::State& s) const {
  return SimTK::Value<DtcState>::updDowncast(s.updDiscreteVariable(getForcesIndex(), dtc_index_))
      .upd();
}

const DtcState& DtcInductionMotor::getDtcState(const SimTK::State& s) const {
  return SimTK::Value<DtcState>::downcast(s.getDiscreteVariable(getForcesIndex(), dtc_index_))
      .get();
}

LinearRamp& DtcInductionMotor::updRamp(SimTK::State& s) const {
  return SimTK::Value<LinearRamp>::updDowncast(s.updDiscreteVariable(getForcesIndex(), ramp_index_))
      .upd();
}

const LinearRamp& DtcInductionMotor::getRamp(const SimTK::State& s) const {
  return SimTK::Value<LinearRamp>::downcast(s.getDiscreteVariable(getForcesIndex(), ramp_index_))
      .get();
}

// ---- setup and commands ------------------------------------------------------------------

void DtcInductionMotor::setSpeedReference(SimTK::State& s, double w_ref) const {
  if (!std::isfinite(w_ref))
    checks::reject("induction motor", "speed reference must be finite", w_ref);
  if (ramp_.enabled) updRamp(s) = LinearRamp{s.getTime(), s.getTime(), w_ref, w_ref};
  commandSpeedReference(s, w_ref);
}

void DtcInductionMotor::setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const {
  if (!ramp_.enabled)
    throw std::logic_error("induction motor: setSpeedRamp needs the reference ramp");
  LinearRamp& r = updRamp(s);
  r = r.rampedTo(t0, t1, w1);
}

void DtcInductionMotor::commandSpeedReference(SimTK::State& s, double w_ref) const {
  const double w_m = getSpeed(s);
  DtcState& st = updDtcState(s);
  if (st.torque_mode) {
    st.torque_mode = false;
    st.pi_integral = st.T_ref;
    st.w_ramped = w_m;
  }
  st.w_target = w_ref;
}

void DtcInductionMotor::setTorqueReference(SimTK::State& s, double T_ref) const {
  if (!std::isfinite(T_ref))
    checks::reject("induction motor", "torque reference must be finite", T_ref);
  DtcState& st = updDtcState(s);
  st.torque_mode = true;
  st.T_command = T_ref;
}

void DtcInductionMotor::initializeAtOperatingPoint(SimTK::State& s, double w_m,
                                                   double T_load) const {
  const double psi_target = calcFluxReference(dtc_.psi_ref, dtc_.w_base, w_m);
  const MachineSteadyState ss = calcSteadyStateAtFlux(getMachineParams(), psi_target, T_load, w_m);
  setMachineState(s, ss.psi, w_m);

  DtcState& st = updDtcState(s);
  st = DtcState{};
  st.psi_est = ss.psi.psi_s;
  st.psi_mag = magnitude(ss.psi.psi_s);
  st.psi_target = psi_target;
  st.sector = calcSector(ss.psi.psi_s);
  st.T_est = ss.T_e;
  st.T_ref = std::clamp(T_load, -dtc_.T_max, dtc_.T_max);
  st.pi_integral = st.T_ref;
  st.w_target = st.w_ramped = w_m;
  st.w_s_est = ss.w_e;
  st.last_angle = std::atan2(ss.psi.psi_s.beta, ss.psi.psi_s.alpha);

  RmsMeter& meter = updMeter(s);
  meter.preload(magnitude(ss.i.i_s), ss.w_e / kTwoPi, std::atan2(ss.i.i_s.beta, ss.i.i_s.alpha));
}

void DtcInductionMotor::resetSwitchingCounters(SimTK::State& s) const {
  DtcState& st = updDtcState(s);
  st.counted_samples = 0;
  st.transitions = {0, 0, 0};
}

void DtcInductionMotor::sampleController(SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  const MachineCurrents i = shearer::calcCurrents(getMachineParams(), psi);
  const DtcMeasurement meas{i.i_s, getSpeed(s), psi.psi_s};
  DtcState& st = updDtcState(s);
  stepDtc(dtc_, getMachineParams().R_s, getMachineParams().p, meas, st);
  const double f_est = st.w_s_est / kTwoPi;
  updMeter(s).addSample(i.i_s.alpha, f_est);
}

// ---- signals -----------------------------------------------------------------------------

AlphaBeta DtcInductionMotor::calcSupplyVoltage(const SimTK::State& s) const {
  return calcInverterVoltage(dtc_.V_dc, getDtcState(s).switches);
}

double DtcInductionMotor::getEstimatedFluxMagnitude(const SimTK::State& s) const {
  return magnitude(getDtcState(s).psi_est);
}

double DtcInductionMotor::getEstimatedTorque(const SimTK::State& s) const {
  return getDtcState(s).T_est;
}

double DtcInductionMotor::getEstimatedStatorFrequency(const SimTK::State& s) const {
  return getDtcState(s).w_s_est / kTwoPi;
}

int DtcInductionMotor::getSector(const SimTK::State& s) const {
  return getDtcState(s).sector;
}

InverterSwitches DtcInductionMotor::getSwitches(const SimTK::State& s) const {
  return getDtcState(s).switches;
}

double DtcInductionMotor::getMeanSwitchingFrequency(const SimTK::State& s) const {
  const DtcState& st = getDtcState(s);
  double sum = 0;
  for (int leg = 0; leg < 3; ++leg) sum += calcLegSwitchingFrequency(dtc_, st, leg);
  return sum / 3.0;
}

double DtcInductionMotor::getLegSwitchingFrequency(const SimTK::State& s, int leg) const {
  return calcLegSwitchingFrequency(dtc_, getDtcState(s), leg);
}

double DtcInductionMotor::getSpeedReference(const SimTK::State& s) const {
  return getDtcState(s).w_target;
}

double DtcInductionMotor::getRampedSpeedReference(const SimTK::State& s) const {
  return getDtcState(s).w_ramped;
}

double DtcInductionMotor::getTorqueReference(const SimTK::State& s) const {
  return getDtcState(s).T_ref;
}

}  // namespace shearer
