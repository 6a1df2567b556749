#include "forces/dtc_induction_motor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace shearer {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kNumZ = DtcInductionMotor::kZCount;  // psi_s, psi_r (alpha, beta), E_in, E_cu
constexpr int kEnergyIn = 4;
constexpr int kEnergyCu = 5;

std::string formatValue(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// Samples the controller (inverter) or the RMS meter (grid) at a fixed period.
class MotorSampler : public SimTK::PeriodicEventHandler {
 public:
  MotorSampler(const DtcInductionMotor& motor, double period)
      : SimTK::PeriodicEventHandler(period), motor_(motor) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    motor_.sampleController(s);
  }

 private:
  const DtcInductionMotor& motor_;
};

// Stops the integrator at t_on and switches the grid on there.
class GridSwitchOn : public SimTK::ScheduledEventHandler {
 public:
  GridSwitchOn(const DtcInductionMotor& motor, double t_on) : motor_(motor), t_on_(t_on) {}
  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override {
    const double t = s.getTime();
    if (t < t_on_ || (includeCurrentTime && t == t_on_)) return t_on_;
    return SimTK::Infinity;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    motor_.setGridSwitchedOn(s, true);
  }

 private:
  const DtcInductionMotor& motor_;
  double t_on_;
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

// ---- GridSupply --------------------------------------------------------------------------

void GridSupply::validate() const {
  if (!(V_line_rms > 0) || !std::isfinite(V_line_rms))
    throw std::invalid_argument("grid supply: line voltage V_line_rms must be > 0 V, got " +
                                formatValue(V_line_rms));
  if (!(f > 0) || !std::isfinite(f))
    throw std::invalid_argument("grid supply: frequency f must be > 0 Hz, got " + formatValue(f));
  if (!(t_on >= 0) || !std::isfinite(t_on))
    throw std::invalid_argument("grid supply: switch-on time t_on must be >= 0 s, got " +
                                formatValue(t_on));
  if (!std::isfinite(phase_on))
    throw std::invalid_argument("grid supply: phase_on must be finite, got " +
                                formatValue(phase_on));
  if (!(T_meter >= 0) || !std::isfinite(T_meter))
    throw std::invalid_argument("grid supply: meter period T_meter must be >= 0 s, got " +
                                formatValue(T_meter));
}

double GridSupply::calcWindingVoltagePeak() const {
  const double v_peak_line = std::sqrt(2.0) * V_line_rms;
  return connection == WindingConnection::Star ? v_peak_line / std::sqrt(3.0) : v_peak_line;
}

double GridSupply::calcWindingVoltageAngleAtSwitchOn() const {
  return phase_on + (connection == WindingConnection::Delta ? kTwoPi / 12.0 : 0.0);
}

// ---- construction ------------------------------------------------------------------------

DtcInductionMotor::DtcInductionMotor(const SimTK::GeneralForceSubsystem& forces,
                                     const SimTK::MobilizedBody& motor,
                                     const InductionMachineParams& machine, Supply supply,
                                     const DtcParams& dtc, const GridSupply& grid,
                                     const DtcReferenceRamp& ramp)
    : forces_index_(forces.getMySubsystemIndex()),
      motor_(motor),
      machine_(machine),
      supply_(supply),
      dtc_(dtc),
      grid_(grid),
      ramp_(ramp) {
  machine_.validate();
  if (supply_ == Supply::Inverter) {
    dtc_.validate();
    has_meter_ = true;
    meter_params_.T_sample = dtc_.T_s;
  } else {
    grid_.validate();
    has_meter_ = grid_.T_meter > 0;
    meter_params_.T_sample = has_meter_ ? grid_.T_meter : 1.0;
  }
  if (has_meter_) meter_params_.validate();
}

DtcInductionMotor& DtcInductionMotor::add(SimTK::GeneralForceSubsystem& forces,
                                          const SimTK::MobilizedBody& motor,
                                          const InductionMachineParams& machine,
                                          const DtcParams& dtc, Sampling sampling,
                                          const DtcReferenceRamp& ramp) {
  auto* impl =
      new DtcInductionMotor(forces, motor, machine, Supply::Inverter, dtc, GridSupply{}, ramp);
  SimTK::Force::Custom(forces, impl);
  if (sampling == Sampling::EventHandler)
    forces.updSystem().addEventHandler(new MotorSampler(*impl, dtc.T_s));
  // After the sampler: at a common time the controller samples first, then takes the ramp.
  if (ramp.enabled) forces.updSystem().addEventHandler(new RampUpdater(*impl));
  return *impl;
}

DtcInductionMotor& DtcInductionMotor::add(SimTK::GeneralForceSubsystem& forces,
                                          const SimTK::MobilizedBody& motor,
                                          const InductionMachineParams& machine,
                                          const GridSupply& grid) {
  auto* impl = new DtcInductionMotor(forces, motor, machine, Supply::Grid, DtcParams{}, grid,
                                     DtcReferenceRamp{});
  SimTK::Force::Custom(forces, impl);
  if (grid.T_meter > 0) forces.updSystem().addEventHandler(new MotorSampler(*impl, grid.T_meter));
  if (grid.t_on > 0) forces.updSystem().addEventHandler(new GridSwitchOn(*impl, grid.t_on));
  return *impl;
}

void DtcInductionMotor::realizeTopology(SimTK::State& s) const {
  z_index_ = s.allocateZ(forces_index_, SimTK::Vector(kNumZ, 0.0));
  if (supply_ == Supply::Inverter) {
    // The switch states feed the flux derivatives: a change invalidates Dynamics.
    dtc_index_ = s.allocateDiscreteVariable(forces_index_, SimTK::Stage::Dynamics,
                                            new SimTK::Value<DtcState>(DtcState{}));
  } else {
    grid_on_index_ = s.allocateDiscreteVariable(forces_index_, SimTK::Stage::Dynamics,
                                                new SimTK::Value<bool>(!(grid_.t_on > 0)));
  }
  if (has_meter_) {
    // The meter feeds nothing the dynamics uses.
    meter_index_ = s.allocateDiscreteVariable(forces_index_, SimTK::Stage::Report,
                                              new SimTK::Value<RmsMeter>(RmsMeter(meter_params_)));
  }
  if (ramp_.enabled) {
    ramp_index_ = s.allocateDiscreteVariable(
        forces_index_, SimTK::Stage::Dynamics,
        new SimTK::Value<LinearRamp>(LinearRamp{0, 0, ramp_.w_ref0, ramp_.w_ref0}));
  }
}

// ---- helpers -----------------------------------------------------------------------------

void DtcInductionMotor::requireInverter(const char* what) const {
  if (supply_ != Supply::Inverter)
    throw std::logic_error(std::string("induction motor: ") + what +
                           " needs the DTC inverter supply, this motor is on the grid");
}

double DtcInductionMotor::getSpeed(const SimTK::State& s) const {
  return motor_.getOneU(s, SimTK::MobilizerUIndex(0));
}

DtcState& DtcInductionMotor::updDtcState(SimTK::State& s) const {
  return SimTK::Value<DtcState>::updDowncast(s.updDiscreteVariable(forces_index_, dtc_index_))
      .upd();
}

RmsMeter& DtcInductionMotor::updMeter(SimTK::State& s) const {
  return SimTK::Value<RmsMeter>::updDowncast(s.updDiscreteVariable(forces_index_, meter_index_))
      .upd();
}

const RmsMeter* DtcInductionMotor::findMeter(const SimTK::State& s) const {
  if (!has_meter_) return nullptr;
  return &SimTK::Value<RmsMeter>::downcast(s.getDiscreteVariable(forces_index_, meter_index_))
              .get();
}

const DtcState& DtcInductionMotor::getDtcState(const SimTK::State& s) const {
  requireInverter("getDtcState");
  return SimTK::Value<DtcState>::downcast(s.getDiscreteVariable(forces_index_, dtc_index_)).get();
}

bool DtcInductionMotor::isGridSwitchedOn(const SimTK::State& s) const {
  if (supply_ != Supply::Grid)
    throw std::logic_error("induction motor: isGridSwitchedOn needs the grid supply");
  return SimTK::Value<bool>::downcast(s.getDiscreteVariable(forces_index_, grid_on_index_)).get();
}

// ---- setup and commands ------------------------------------------------------------------

LinearRamp& DtcInductionMotor::updRamp(SimTK::State& s) const {
  return SimTK::Value<LinearRamp>::updDowncast(s.updDiscreteVariable(forces_index_, ramp_index_))
      .upd();
}

const LinearRamp& DtcInductionMotor::getRamp(const SimTK::State& s) const {
  return SimTK::Value<LinearRamp>::downcast(s.getDiscreteVariable(forces_index_, ramp_index_))
      .get();
}

void DtcInductionMotor::setSpeedReference(SimTK::State& s, double w_ref) const {
  requireInverter("setSpeedReference");
  if (!std::isfinite(w_ref))
    throw std::invalid_argument("induction motor: speed reference must be finite, got " +
                                formatValue(w_ref));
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
  requireInverter("setTorqueReference");
  if (!std::isfinite(T_ref))
    throw std::invalid_argument("induction motor: torque reference must be finite, got " +
                                formatValue(T_ref));
  DtcState& st = updDtcState(s);
  st.torque_mode = true;
  st.T_command = T_ref;
}

void DtcInductionMotor::setFluxes(SimTK::State& s, const MachineFluxes& psi) const {
  SimTK::Vector& z = s.updZ(forces_index_);
  z[z_index_ + 0] = psi.psi_s.alpha;
  z[z_index_ + 1] = psi.psi_s.beta;
  z[z_index_ + 2] = psi.psi_r.alpha;
  z[z_index_ + 3] = psi.psi_r.beta;
}

void DtcInductionMotor::initializeAtOperatingPoint(SimTK::State& s, double w_m,
                                                   double T_load) const {
  requireInverter("initializeAtOperatingPoint");
  const double psi_target = calcFluxReference(dtc_.psi_ref, dtc_.w_base, w_m);
  const MachineSteadyState ss = calcSteadyStateAtFlux(machine_, psi_target, T_load, w_m);
  setFluxes(s, ss.psi);
  s.updZ(forces_index_)[z_index_ + kEnergyIn] = 0;
  s.updZ(forces_index_)[z_index_ + kEnergyCu] = 0;
  motor_.setOneU(s, 0, w_m);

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

void DtcInductionMotor::initializeGridSteadyState(SimTK::State& s, double w_m) const {
  if (supply_ != Supply::Grid)
    throw std::logic_error("induction motor: initializeGridSteadyState needs the grid supply");
  const double t = s.getTime();
  if (t < grid_.t_on)
    throw std::invalid_argument("induction motor: grid steady state at t = " + formatValue(t) +
                                " s is before the switch-on time " + formatValue(grid_.t_on) +
                                " s");
  const double w_e = kTwoPi * grid_.f;
  const double angle = w_e * (t - grid_.t_on) + grid_.calcWindingVoltageAngleAtSwitchOn();
  const MachineSteadyState ss =
      calcSteadyStateAtVoltage(machine_, grid_.calcWindingVoltagePeak(), w_e, w_m, angle);
  setFluxes(s, ss.psi);
  s.updZ(forces_index_)[z_index_ + kEnergyIn] = 0;
  s.updZ(forces_index_)[z_index_ + kEnergyCu] = 0;
  motor_.setOneU(s, 0, w_m);
  setGridSwitchedOn(s, true);
  if (has_meter_)
    updMeter(s).preload(magnitude(ss.i.i_s), grid_.f, std::atan2(ss.i.i_s.beta, ss.i.i_s.alpha));
}

void DtcInductionMotor::setGridSwitchedOn(SimTK::State& s, bool on) const {
  if (supply_ != Supply::Grid)
    throw std::logic_error("induction motor: setGridSwitchedOn needs the grid supply");
  SimTK::Value<bool>::updDowncast(s.updDiscreteVariable(forces_index_, grid_on_index_)).upd() = on;
}

void DtcInductionMotor::resetSwitchingCounters(SimTK::State& s) const {
  requireInverter("resetSwitchingCounters");
  DtcState& st = updDtcState(s);
  st.counted_samples = 0;
  st.transitions = {0, 0, 0};
}

void DtcInductionMotor::sampleController(SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  const MachineCurrents i = shearer::calcCurrents(machine_, psi);
  if (supply_ == Supply::Inverter) {
    const DtcMeasurement meas{i.i_s, getSpeed(s), psi.psi_s};
    DtcState& st = updDtcState(s);
    stepDtc(dtc_, machine_.R_s, machine_.p, meas, st);
    const double f_est = st.w_s_est / kTwoPi;
    updMeter(s).addSample(i.i_s.alpha, f_est);
  } else if (has_meter_) {
    updMeter(s).addSample(i.i_s.alpha, grid_.f);
  }
}

// ---- signals -----------------------------------------------------------------------------

MachineFluxes DtcInductionMotor::getFluxes(const SimTK::State& s) const {
  const SimTK::Vector& z = s.getZ(forces_index_);
  MachineFluxes psi;
  psi.psi_s = {z[z_index_ + 0], z[z_index_ + 1]};
  psi.psi_r = {z[z_index_ + 2], z[z_index_ + 3]};
  return psi;
}

MachineCurrents DtcInductionMotor::calcCurrents(const SimTK::State& s) const {
  return shearer::calcCurrents(machine_, getFluxes(s));
}

PhaseValues DtcInductionMotor::calcPhaseCurrents(const SimTK::State& s) const {
  return toPhases(calcCurrents(s).i_s);
}

PhaseValues DtcInductionMotor::calcLineCurrents(const SimTK::State& s) const {
  const PhaseValues w = calcPhaseCurrents(s);
  if (supply_ == Supply::Grid && grid_.connection == WindingConnection::Delta)
    return {w.a - w.c, w.b - w.a, w.c - w.b};
  return w;
}

double DtcInductionMotor::calcStatorCurrentMagnitude(const SimTK::State& s) const {
  return magnitude(calcCurrents(s).i_s);
}

double DtcInductionMotor::calcTrueFluxMagnitude(const SimTK::State& s) const {
  return magnitude(getFluxes(s).psi_s);
}

double DtcInductionMotor::calcTorque(const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  return shearer::calcTorque(machine_, psi.psi_s, shearer::calcCurrents(machine_, psi).i_s);
}

AlphaBeta DtcInductionMotor::calcSupplyVoltage(const SimTK::State& s) const {
  if (supply_ == Supply::Inverter) return calcInverterVoltage(dtc_.V_dc, getDtcState(s).switches);
  if (!isGridSwitchedOn(s)) return {};
  const double angle =
      kTwoPi * grid_.f * (s.getTime() - grid_.t_on) + grid_.calcWindingVoltageAngleAtSwitchOn();
  const double v = grid_.calcWindingVoltagePeak();
  return {v * std::cos(angle), v * std::sin(angle)};
}

double DtcInductionMotor::calcInputPower(const SimTK::State& s) const {
  return shearer::calcInputPower(calcSupplyVoltage(s), calcCurrents(s).i_s);
}

double DtcInductionMotor::calcCopperLoss(const SimTK::State& s) const {
  return shearer::calcCopperLoss(machine_, calcCurrents(s));
}

double DtcInductionMotor::calcMechanicalPower(const SimTK::State& s) const {
  return calcTorque(s) * getSpeed(s);
}

double DtcInductionMotor::calcMagneticEnergy(const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  return shearer::calcMagneticEnergy(psi, shearer::calcCurrents(machine_, psi));
}

double DtcInductionMotor::getInputEnergy(const SimTK::State& s) const {
  return s.getZ(forces_index_)[z_index_ + kEnergyIn];
}

double DtcInductionMotor::getCopperLossEnergy(const SimTK::State& s) const {
  return s.getZ(forces_index_)[z_index_ + kEnergyCu];
}

double DtcInductionMotor::getFilteredRmsCurrent(const SimTK::State& s) const {
  const RmsMeter* m = findMeter(s);
  return m ? m->getFilteredRms() : std::numeric_limits<double>::quiet_NaN();
}

double DtcInductionMotor::getWindowRmsCurrent(const SimTK::State& s) const {
  const RmsMeter* m = findMeter(s);
  return m ? m->getWindowRms() : std::numeric_limits<double>::quiet_NaN();
}

double DtcInductionMotor::getEstimatedFluxMagnitude(const SimTK::State& s) const {
  return magnitude(getDtcState(s).psi_est);
}

double DtcInductionMotor::getEstimatedTorque(const SimTK::State& s) const {
  return getDtcState(s).T_est;
}

double DtcInductionMotor::getEstimatedStatorFrequency(const SimTK::State& s) const {
  if (supply_ == Supply::Grid) return grid_.f;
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

// ---- Force::Custom::Implementation -------------------------------------------------------

void DtcInductionMotor::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                                  SimTK::Vector_<SimTK::Vec3>&,
                                  SimTK::Vector& mobilityForces) const {
  // T_e depends on z only; computed here from the state (no Dynamics cache, docs/pitfalls.md #2).
  motor_.applyOneMobilityForce(s, 0, calcTorque(s), mobilityForces);
}

std::array<double, DtcInductionMotor::kZCount> DtcInductionMotor::calcZRates(
    const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  const MachineCurrents i = shearer::calcCurrents(machine_, psi);
  const AlphaBeta v = calcSupplyVoltage(s);
  const MachineFluxes d = calcFluxDerivatives(machine_, psi, i, v, getSpeed(s));
  std::array<double, kNumZ> r{};
  r[0] = d.psi_s.alpha;
  r[1] = d.psi_s.beta;
  r[2] = d.psi_r.alpha;
  r[3] = d.psi_r.beta;
  r[kEnergyIn] = shearer::calcInputPower(v, i.i_s);
  r[kEnergyCu] = shearer::calcCopperLoss(machine_, i);
  return r;
}

void DtcInductionMotor::calcZDot(const SimTK::State& s, double* zdot) const {
  const std::array<double, kNumZ> r = calcZRates(s);
  const int z0 = s.getZStart(forces_index_) + z_index_;
  for (int k = 0; k < kNumZ; ++k) zdot[z0 + k] = r[k];
}

void DtcInductionMotor::realizeAcceleration(const SimTK::State& s) const {
  const std::array<double, kNumZ> r = calcZRates(s);
  SimTK::Vector& zdot = s.updZDot(forces_index_);
  for (int k = 0; k < kNumZ; ++k) zdot[z_index_ + k] = r[k];
}

}  // namespace shearer
