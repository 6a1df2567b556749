#include "system/motor_bench.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "forces/param_checks.h"
#include "system/force_params.h"

namespace shearer {
namespace {

/// Largest integrator step under the DTC, s: two RK3 steps per 20 us sample, the step the
/// drive-train scenarios use (docs/pitfalls.md #11). The step is T_s divided into equal parts.
constexpr double kDtcMaxStep = 10e-6;
/// Integrator steps per supply period direct on line (20 us at 50 Hz): RK3's relative
/// error per period is then of order (2 pi / 1000)^3 = 2.5e-7, far below what a parameter
/// check can see.
constexpr double kDolStepsPerPeriod = 1000;
/// Largest integrator step direct on line, s (the 50 Hz value).
constexpr double kDolMaxStep = 20e-6;
/// The constant load's standstill band (BenchLoadParams::w_smooth), rad/s: about 1 r/min,
/// widened when needed so the band's time constant J w_smooth / T_L spans at least
/// kSmoothSteps integrator steps (explicit RK3 stays stable far below its limit).
constexpr double kLoadSmoothSpeed = 0.1;
constexpr double kSmoothSteps = 10;

/// Steps the DTC speed reference to w_ref at t_on (when t_on > 0).
class SpeedReferenceStep : public SimTK::ScheduledEventHandler {
 public:
  SpeedReferenceStep(const DtcInductionMotor& motor, double t_on, double w_ref)
      : motor_(motor), t_on_(t_on), w_ref_(w_ref) {}
  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override {
    const double t = s.getTime();
    return (t < t_on_ || (includeCurrentTime && t == t_on_)) ? t_on_ : SimTK::Infinity;
  }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    motor_.setSpeedReference(s, w_ref_);
  }

 private:
  const DtcInductionMotor& motor_;
  double t_on_, w_ref_;
};

SimTK::Body::Rigid rotorBody(double J) {
  // Only the polar inertia matters on a Pin about z; transverse values keep it valid.
  return SimTK::Body::Rigid(
      SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(0.6 * J, 0.6 * J, J)));
}

}  // namespace

bool motorBenchUsesDtc(const Model& model, const MotorBenchOverrides& o) {
  return o.dtc.value_or(model.drive.type != DriveType::Dol);
}

MotorBenchSpec resolveMotorBench(const Model& m, const MotorBenchOverrides& o) {
  MotorBenchSpec sc;
  sc.model_name = m.name;
  const MotorParams& mo = m.motor;
  InductionMachineParams& mp = sc.machine;
  mp = mo;
  mp.R_s = o.R_s.value_or(mp.R_s);
  mp.R_r = o.R_r.value_or(mp.R_r);
  mp.L_ls = o.L_ls.value_or(mp.L_ls);
  mp.L_lr = o.L_lr.value_or(mp.L_lr);
  mp.L_m = o.L_m.value_or(mp.L_m);
  if (o.poles && *o.poles % 2 != 0)
    throw std::invalid_argument("motor data: the number of poles (2 p) must be even, got " +
                                std::to_string(*o.poles));
  if (o.poles) mp.p = *o.poles / 2;
  mp.validate();
  sc.J_m = o.J_m.value_or(mo.body.J);
  sc.J_load = o.J_load;
  checks::requirePositive("motor data", "rotor plus load inertia", "kg m^2", sc.J_total());
  sc.I_rated = mo.I_rated;
  const double w_sync_rated = kTwoPi * mo.f_rated / mp.p;
  sc.T_rated = mo.P_rated > 0 && w_sync_rated > 0 ? mo.P_rated / w_sync_rated : 0.0;

  sc.dtc = motorBenchUsesDtc(m, o);
  const GridSupply* dol = m.drive.selectedGrid();
  sc.t_on = o.t_on.value_or(dol && !sc.dtc ? dol->t_on : 0.0);
  double w_max = 0;  // largest speed the scenario asks for, rad/s
  if (sc.dtc) {
    const DtcParams* dtc = m.drive.selectedDtc();
    if (!dtc)
      throw std::invalid_argument(
          "motor data: the DTC supply needs the DTC parameters of a type=\"dtc\" shearer:drive; "
          "the model's drive is type=\"dol\" (use --supply dol, or a model with a DTC drive)");
    DtcParams& dp = sc.drive;
    dp = *dtc;
    dp.ramp_max = o.ramp_max.value_or(dp.ramp_max);
    dp.validate();
    sc.w_ref = o.w_ref.value_or(m.op.w_m);
    sc.step = dp.T_s / std::ceil(dp.T_s / kDtcMaxStep * (1 - 1e-9));
    w_max = std::max({std::abs(sc.w_ref), dp.w_base});
  } else {
    GridSupply& gs = sc.grid;
    // A model whose drive is not dol: the grid at the motor's rated voltage and frequency.
    if (dol) {
      gs = *dol;
    } else {
      gs.V_line_rms = mo.V_rated;
      gs.f = mo.f_rated;
    }
    gs.V_line_rms = o.V_line.value_or(gs.V_line_rms);
    gs.f = o.f_grid.value_or(gs.f);
    gs.connection = o.connection.value_or(gs.connection);
    gs.t_on = sc.t_on;
    gs.validate();
    sc.step = std::min(kDolMaxStep, 1.0 / (kDolStepsPerPeriod * gs.f));
    w_max = kTwoPi * gs.f / mp.p;
  }
  sc.load.kind = o.load;
  sc.load.T_L = o.T_L.value_or(sc.T_rated);
  sc.load.w_L = o.w_L.value_or(m.op.w_m);
  if (!(sc.load.w_L > 0)) sc.load.w_L = w_max;
  sc.load.w_smooth =
      std::max(kLoadSmoothSpeed, kSmoothSteps * sc.step * sc.load.T_L / sc.J_total());
  sc.load.validate();
  sc.w_max = w_max;
  return sc;
}

MotorBench::MotorBench(const MotorBenchSpec& spec)
    : spec_(spec),
      matter_(system_),
      forces_(system_),
      rotor_(matter_.Ground(), SimTK::Transform(), rotorBody(spec.J_total()), SimTK::Transform()) {
  if (spec_.dtc) {
    dtc_ = &DtcInductionMotor::add(forces_, rotor_, spec_.machine, spec_.drive);
    motor_ = dtc_;
    if (spec_.t_on > 0)
      system_.addEventHandler(new SpeedReferenceStep(*dtc_, spec_.t_on, spec_.w_ref));
  } else {
    grid_ = &GridInductionMotor::add(forces_, rotor_, spec_.machine, spec_.grid);
    motor_ = grid_;
  }
  load_ = &BenchLoad::add(forces_, rotor_, spec_.load);
  monitor_ = new RunMonitor();
  system_.addEventReporter(monitor_);  // before any State is made (simulate() needs it)
}

SimTK::State MotorBench::makeState() const {
  SimTK::State s = system_.realizeTopology();
  system_.realizeModel(s);
  if (dtc_ && !(spec_.t_on > 0)) dtc_->setSpeedReference(s, spec_.w_ref);
  return s;
}

}  // namespace shearer
