#include "forces/grid_induction_motor.h"

#include <cmath>
#include <stdexcept>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {

namespace {

constexpr const char* kOwner = "grid supply";

// Samples the RMS meter at a fixed period.
class MeterSampler : public SimTK::PeriodicEventHandler {
 public:
  MeterSampler(const GridInductionMotor& motor, double period)
      : SimTK::PeriodicEventHandler(period), motor_(motor) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { motor_.sampleMeter(s); }

 private:
  const GridInductionMotor& motor_;
};

// Stops the integrator at t_on and switches the grid on there.
class GridSwitchOn : public SimTK::ScheduledEventHandler {
 public:
  GridSwitchOn(const GridInductionMotor& motor, double t_on) : motor_(motor), t_on_(t_on) {}
  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override {
    const double t = s.getTime();
    if (t < t_on_ || (includeCurrentTime && t == t_on_)) return t_on_;
    return SimTK::Infinity;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    motor_.setSwitchedOn(s, true);
  }

 private:
  const GridInductionMotor& motor_;
  double t_on_;
};

}  // namespace

// ---- GridSupply --------------------------------------------------------------------------

void GridSupply::validate() const {
  checks::requirePositive(kOwner, "line voltage V_line_rms", "V", V_line_rms);
  checks::requirePositive(kOwner, "frequency f", "Hz", f);
  checks::requireNonNegative(kOwner, "switch-on time t_on", "s", t_on);
  if (!std::isfinite(phase_on)) checks::reject(kOwner, "phase_on must be finite", phase_on);
  checks::requireNonNegative(kOwner, "meter period T_meter", "s", T_meter);
}

double GridSupply::calcWindingVoltagePeak() const {
  const double v_peak_line = std::sqrt(2.0) * V_line_rms;
  return connection == WindingConnection::Star ? v_peak_line / std::sqrt(3.0) : v_peak_line;
}

double GridSupply::calcWindingVoltageAngleAtSwitchOn() const {
  return phase_on + (connection == WindingConnection::Delta ? kTwoPi / 12.0 : 0.0);
}

// ---- construction ------------------------------------------------------------------------

GridInductionMotor::GridInductionMotor(const SimTK::GeneralForceSubsystem& forces,
                                       const SimTK::MobilizedBody& motor,
                                       const InductionMachineParams& machine,
                                       const GridSupply& grid)
    : InductionMotorElement(forces, motor, machine), grid_(grid) {
  grid_.validate();
  if (grid_.T_meter > 0) {
    RmsMeterParams meter;
    meter.T_sample = grid_.T_meter;
    setMeter(meter);
  }
}

GridInductionMotor& GridInductionMotor::add(SimTK::GeneralForceSubsystem& forces,
                                            const SimTK::MobilizedBody& motor,
                                            const InductionMachineParams& machine,
                                            const GridSupply& grid) {
  auto* impl = new GridInductionMotor(forces, motor, machine, grid);
  SimTK::Force::Custom(forces, impl);
  if (grid.T_meter > 0) forces.updSystem().addEventHandler(new MeterSampler(*impl, grid.T_meter));
  if (grid.t_on > 0) forces.updSystem().addEventHandler(new GridSwitchOn(*impl, grid.t_on));
  return *impl;
}

void GridInductionMotor::allocateSupplyState(SimTK::State& s) const {
  on_index_ = s.allocateDiscreteVariable(getForcesIndex(), SimTK::Stage::Dynamics,
                                         new SimTK::Value<bool>(!(grid_.t_on > 0)));
}

// ---- setup and commands ------------------------------------------------------------------

void GridInductionMotor::initializeSteadyState(SimTK::State& s, double w_m) const {
  const double t = s.getTime();
  if (t < grid_.t_on)
    throw std::invalid_argument(
        "induction motor: grid steady state at t = " + checks::formatValue(t) +
        " s is before the switch-on time " + checks::formatValue(grid_.t_on) + " s");
  const double w_e = kTwoPi * grid_.f;
  const double angle = w_e * (t - grid_.t_on) + grid_.calcWindingVoltageAngleAtSwitchOn();
  const MachineSteadyState ss =
      calcSteadyStateAtVoltage(getMachineParams(), grid_.calcWindingVoltagePeak(), w_e, w_m, angle);
  setMachineState(s, ss.psi, w_m);
  setSwitchedOn(s, true);
  if (hasMeter())
    updMeter(s).preload(magnitude(ss.i.i_s), grid_.f, std::atan2(ss.i.i_s.beta, ss.i.i_s.alpha));
}

void GridInductionMotor::setSwitchedOn(SimTK::State& s, bool on) const {
  SimTK::Value<bool>::updDowncast(s.updDiscreteVariable(getForcesIndex(), on_index_)).upd() = on;
}

void GridInductionMotor::sampleMeter(SimTK::State& s) const {
  if (!hasMeter()) return;
  const MachineCurrents i = calcCurrents(s);
  updMeter(s).addSample(i.i_s.alpha, grid_.f);
}

// ---- signals -----------------------------------------------------------------------------

bool GridInductionMotor::isSwitchedOn(const SimTK::State& s) const {
  return SimTK::Value<bool>::downcast(s.getDiscreteVariable(getForcesIndex(), on_index_)).get();
}

AlphaBeta GridInductionMotor::calcSupplyVoltage(const SimTK::State& s) const {
  if (!isSwitchedOn(s)) return {};
  const double angle =
      kTwoPi * grid_.f * (s.getTime() - grid_.t_on) + grid_.calcWindingVoltageAngleAtSwitchOn();
  const double v = grid_.calcWindingVoltagePeak();
  return {v * std::cos(angle), v * std::sin(angle)};
}

PhaseValues GridInductionMotor::calcLineCurrents(const SimTK::State& s) const {
  const PhaseValues w = calcPhaseCurrents(s);
  if (grid_.connection == WindingConnection::Delta) return {w.a - w.c, w.b - w.a, w.c - w.b};
  return w;
}

}  // namespace shearer
