// motor_bench: the induction motor of a model file alone on a load (README.md), for checking
// a motor parameter set: a direct-on-line start or a DTC run, the load constant, linear or
// quadratic in speed, extra inertia on the rotor.
//
// The bench is its own small Simbody system: one rotor body on a Pin about z (J_m from the
// model or --J, plus --load-inertia, rigidly coupled), the DtcInductionMotor force element
// (forces/dtc_induction_motor.h), a BenchLoad (forces/bench_load.h) and the RunMonitor the
// run loop needs. Motor and drive data come from --model; the flags override them.
//
// Outputs in --out:
//   timeseries.csv  one row per output sample:
//     time_s, n_m_rpm (rotor speed), T_e_Nm (electromagnetic torque on the rotor),
//     T_load_Nm (load torque, positive when it opposes positive rotation),
//     i_a_A, i_b_A, i_c_A (WINDING currents, the machine model's phase currents),
//     i_line_a_A, i_line_b_A, i_line_c_A (LINE currents: equal to the winding currents in
//       star and under the inverter; winding a minus winding c etc. in delta),
//     i_s_peak_A (stator current space-vector magnitude = winding current peak),
//     i_rms_A (filtered RMS of winding current a, docs/theory.md section 6),
//     psi_s_Wb (true stator flux),
//     P_in_W (electrical input), P_cu_W (copper loss), P_mech_W (T_e w_m),
//     and with the DTC: psi_est_Wb (estimator), T_est_Nm, T_ref_Nm, sector (1..6),
//     S_a, S_b, S_c (held switch states), n_ref_rpm (rate-limited speed reference),
//     f_s_Hz (estimated stator frequency).
//   summary.json    the resolved scenario and motor data, how the run ended, and the key
//     figures (see writeResults below).
#include <Simbody.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "forces/bench_load.h"
#include "forces/dtc_induction_motor.h"
#include "model/model.h"
#include "model/model_io.h"
#include "scenario_common.h"
#include "sim/recorder.h"
#include "sim/simulation.h"
#include "sim/run_monitor.h"

namespace shearer {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kRpm = 2 * kPi / 60;  // rad/s per r/min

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
/// The run stops as a runaway when |w_m| exceeds this multiple of the largest speed the
/// scenario can ask for (synchronous speed, reference, base speed).
constexpr double kRunawayFactor = 2.0;
/// The torque ripple (RMS fluctuation over the mean) is reported only when the mean torque
/// exceeds this fraction of the rated torque (1 N m without a rating): near no load the
/// ratio says nothing.
constexpr double kRippleMinFraction = 0.01;
/// Key figures over the steady part of the run: its last quarter.
constexpr double kSteadyFraction = 0.25;
/// "Time to speed": the speed stays above this fraction of the final speed from then on.
constexpr double kSpeedFraction = 0.95;
/// Below this final speed (rad/s, about 1 r/min) there is no time to speed.
constexpr double kStalledSpeed = 0.1;
/// Samples of the speed history kept for the time to speed; beyond it the history keeps
/// every other sample (its time resolution is reported).
constexpr std::size_t kHistoryCapacity = 1 << 20;

std::string formatValue(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// ---- flags and the resolved scenario -----------------------------------------------------

/// The motor_bench flags as given (units as on the command line).
struct BenchFlags {
  std::string model_path = std::string(SHEARER_SOURCE_DIR) + "/models/shearer.urdf";
  std::string out = "results/motor_bench";
  double duration = 2.0;               ///< s
  unsigned long long seed = 1;         ///< no random process on the bench; recorded for uniformity
  double output_rate = 25000;          ///< Hz (a row every second 20 us step)
  double R_s = 0, R_r = 0;             ///< ohm
  double L_ls = 0, L_lr = 0, L_m = 0;  ///< H
  int poles = 0;                       ///< number of poles, 2 p
  double J = 0;                        ///< rotor inertia, kg m^2
  std::string supply;                  ///< dol|dtc
  double v_line = 0;                   ///< V RMS line-line
  double frequency = 0;                ///< Hz
  std::string connection;              ///< star|delta
  double switch_on = 0;                ///< s
  double speed_ref = 0;                ///< r/min
  double ramp = 0;                     ///< r/min/s
  std::string load = "none";
  double load_torque = 0;   ///< N m
  double load_speed = 0;    ///< r/min
  double load_inertia = 0;  ///< kg m^2
};

/// Which flags were given on the command line.
struct GivenFlags {
  CLI::Option *R_s, *R_r, *L_ls, *L_lr, *L_m, *poles, *J, *supply, *v_line, *frequency, *connection,
      *switch_on, *speed_ref, *ramp, *load_torque, *load_speed;
};

/// Everything the run uses, resolved from the model and the flags. SI units.
struct BenchScenario {
  BenchFlags flags;
  std::string model_name;
  InductionMachineParams machine;
  double J_m = 0;      ///< rotor inertia, kg m^2
  double J_load = 0;   ///< extra load inertia on the rotor, kg m^2
  double I_rated = 0;  ///< rated RMS current of the model, A (0: unknown)
  double T_rated = 0;  ///< P_rated / synchronous speed at the rated frequency, N m
  bool dtc = true;     ///< DTC inverter (true) or direct on line
  DtcParams drive;     ///< inverter data (DTC)
  GridSupply grid;     ///< grid data (DOL)
  double w_ref = 0;    ///< DTC speed reference applied at t_on, rad/s
  double t_on = 0;     ///< switch-on time, s
  BenchLoadParams load;
  double step = 0;   ///< fixed integrator step, s
  double w_max = 0;  ///< largest speed the scenario asks for, rad/s (the runaway guard's base)
  double J_total() const { return J_m + J_load; }
};

void addFlags(CLI::App& app, BenchFlags& f, GivenFlags& g) {
  app.add_option("--model", f.model_path, "model file: motor and drive data are taken from it")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  g.R_s = app.add_option("--Rs", f.R_s, "stator resistance, ohm (default: the model's)")
              ->check(CLI::Range(0.0, 1e3));
  g.R_r = app.add_option("--Rr", f.R_r, "rotor resistance referred to the stator, ohm")
              ->check(CLI::Range(0.0, 1e3));
  g.L_ls =
      app.add_option("--Lls", f.L_ls, "stator leakage inductance, H")->check(CLI::Range(0.0, 10.0));
  g.L_lr = app.add_option("--Llr", f.L_lr, "rotor leakage inductance referred to the stator, H")
               ->check(CLI::Range(0.0, 10.0));
  g.L_m = app.add_option("--Lm", f.L_m, "magnetizing inductance, H")->check(CLI::Range(0.0, 10.0));
  g.poles = app.add_option("--poles", f.poles,
                           "number of poles, 2 p (even; the default motor has 4, p = 2)")
                ->check(CLI::Range(0, 200));
  g.J = app.add_option("--J", f.J, "rotor inertia J_m, kg m^2 (default: the model's motor body)")
            ->check(CLI::Range(0.0, 1e5));
  g.supply = app.add_option("--supply", f.supply,
                            "dol: grid, direct on line; dtc: DTC inverter (default: the model's "
                            "drive, dtc for an ideal drive)")
                 ->check(CLI::IsMember({"dol", "dtc"}));
  g.v_line = app.add_option("--v-line", f.v_line, "DOL: RMS line-line voltage, V")
                 ->check(CLI::Range(1.0, 1e5));
  g.frequency = app.add_option("--frequency", f.frequency, "DOL: frequency, Hz")
                    ->check(CLI::Range(1.0, 400.0));
  g.connection = app.add_option("--connection", f.connection, "DOL: winding connection")
                     ->check(CLI::IsMember({"star", "delta"}));
  g.switch_on = app.add_option("--switch-on", f.switch_on,
                               "switch-on time, s. DOL: the grid is connected then; DTC: the "
                               "inverter magnetizes and holds standstill from t = 0 and the "
                               "speed reference steps to --speed-ref then")
                    ->check(CLI::Range(0.0, 600.0));
  g.speed_ref = app.add_option("--speed-ref", f.speed_ref,
                               "DTC: speed reference, r/min (default: the model's operating point)")
                    ->check(CLI::Range(-20000.0, 20000.0));
  g.ramp = app.add_option("--ramp", f.ramp,
                          "DTC: speed-reference rate limit, r/min/s (default: the model's)")
               ->check(CLI::Range(1e-3, 1e7));
  app.add_option("--load", f.load,
                 "load torque T_L (n / n_L)^k resisting rotation, k = 0, 1, 2 for "
                 "constant, linear, quadratic")
      ->check(CLI::IsMember({"none", "constant", "linear", "quadratic"}))
      ->capture_default_str();
  g.load_torque = app.add_option("--load-torque", f.load_torque,
                                 "T_L, N m (default: P_rated over the synchronous speed)")
                      ->check(CLI::Range(0.0, 1e7));
  g.load_speed = app.add_option("--load-speed", f.load_speed,
                                "n_L, r/min (default: the model's operating-point motor speed)")
                     ->check(CLI::Range(1e-3, 1e5));
  app.add_option("--load-inertia", f.load_inertia, "extra inertia on the rotor, kg m^2")
      ->check(CLI::Range(0.0, 1e5))
      ->capture_default_str();
  app.add_option("--duration", f.duration, "simulated time, s")
      ->check(CLI::Range(1e-3, 600.0))
      ->capture_default_str();
  app.add_option("--output-rate", f.output_rate, "output rows per simulated second, Hz")
      ->check(CLI::Range(1.0, 200000.0))
      ->capture_default_str();
  app.add_option("--out", f.out, "output folder")->capture_default_str();
  app.add_option("--seed", f.seed, "seed (the bench has no random process; recorded only)")
      ->capture_default_str();
}

bool given(const CLI::Option* o) {
  return o->count() > 0;
}

/// Flags that belong to the other supply are refused rather than silently ignored.
void rejectForeignFlags(bool dtc, const GivenFlags& g) {
  const std::vector<std::pair<const CLI::Option*, const char*>> dol_only = {
      {g.v_line, "--v-line"}, {g.frequency, "--frequency"}, {g.connection, "--connection"}};
  const std::vector<std::pair<const CLI::Option*, const char*>> dtc_only = {
      {g.speed_ref, "--speed-ref"}, {g.ramp, "--ramp"}};
  for (const auto& [opt, name] : dtc ? dol_only : dtc_only)
    if (given(opt))
      throw std::invalid_argument(std::string(name) + " applies to --supply " +
                                  (dtc ? "dol" : "dtc") + " only");
}

BenchScenario resolve(const BenchFlags& f, const GivenFlags& g, const Model& m) {
  BenchScenario sc;
  sc.flags = f;
  sc.model_name = m.name;
  const MotorParams& mo = m.motor;
  const DriveParams& d = m.drive;
  InductionMachineParams& mp = sc.machine;
  mp = machineParams(mo);
  mp.R_s = given(g.R_s) ? f.R_s : mo.R_s;
  mp.R_r = given(g.R_r) ? f.R_r : mo.R_r;
  mp.L_ls = given(g.L_ls) ? f.L_ls : mo.L_ls;
  mp.L_lr = given(g.L_lr) ? f.L_lr : mo.L_lr;
  mp.L_m = given(g.L_m) ? f.L_m : mo.L_m;
  if (given(g.poles) && f.poles % 2 != 0)
    throw std::invalid_argument("motor data: --poles (2 p) must be even, got " +
                                std::to_string(f.poles));
  mp.p = given(g.poles) ? f.poles / 2 : mo.p;
  mp.validate();
  sc.J_m = given(g.J) ? f.J : mo.body.J;
  sc.J_load = f.load_inertia;
  if (!(sc.J_total() > 0))
    throw std::invalid_argument("motor data: rotor plus load inertia must be > 0 kg m^2, got " +
                                formatValue(sc.J_total()));
  sc.I_rated = mo.I_rated;
  const double w_sync_rated = 2 * kPi * mo.f_rated / mp.p;
  sc.T_rated = mo.P_rated > 0 && w_sync_rated > 0 ? mo.P_rated / w_sync_rated : 0.0;

  sc.dtc = given(g.supply) ? f.supply == "dtc" : d.type != DriveType::Dol;
  rejectForeignFlags(sc.dtc, g);
  sc.t_on = given(g.switch_on) ? f.switch_on : (sc.dtc ? 0.0 : d.t_on);
  double w_max = 0;  // largest speed the scenario asks for, rad/s
  if (sc.dtc) {
    DtcParams& dp = sc.drive;
    dp = dtcParams(d);
    if (given(g.ramp)) dp.ramp_max = f.ramp * kRpm;
    dp.validate();
    sc.w_ref = given(g.speed_ref) ? f.speed_ref * kRpm : m.op.w_m;
    sc.step = dp.T_s / std::ceil(dp.T_s / kDtcMaxStep * (1 - 1e-9));
    w_max = std::max({std::abs(sc.w_ref), dp.w_base});
  } else {
    GridSupply& gs = sc.grid;
    gs.V_line_rms = given(g.v_line) ? f.v_line : (d.V_line > 0 ? d.V_line : mo.V_rated);
    gs.f = given(g.frequency) ? f.frequency : d.f_grid;
    const bool delta =
        given(g.connection) ? f.connection == "delta" : d.connection == Connection::Delta;
    gs.connection = delta ? WindingConnection::Delta : WindingConnection::Star;
    gs.t_on = sc.t_on;
    gs.validate();
    sc.step = std::min(kDolMaxStep, 1.0 / (kDolStepsPerPeriod * gs.f));
    w_max = 2 * kPi * gs.f / mp.p;
  }
  sc.load.kind = parseBenchLoadKind(f.load);
  sc.load.T_L = given(g.load_torque) ? f.load_torque : sc.T_rated;
  sc.load.w_L = given(g.load_speed) ? f.load_speed * kRpm : m.op.w_m;
  if (!(sc.load.w_L > 0)) sc.load.w_L = w_max;
  sc.load.w_smooth =
      std::max(kLoadSmoothSpeed, kSmoothSteps * sc.step * sc.load.T_L / sc.J_total());
  sc.load.validate();
  sc.w_max = w_max;
  return sc;
}

// ---- the bench system ----------------------------------------------------------------------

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

/// The rotor on its Pin, the motor, the load and the run monitor.
struct Bench {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin rotor;
  const DtcInductionMotor* motor = nullptr;
  const BenchLoad* load = nullptr;
  RunMonitor* monitor = nullptr;

  explicit Bench(const BenchScenario& sc)
      : rotor(matter.Ground(), SimTK::Transform(),
              // Only the polar inertia matters on a Pin about z; transverse values keep it valid.
              SimTK::Body::Rigid(SimTK::MassProperties(
                  1.0, SimTK::Vec3(0),
                  SimTK::Inertia(0.6 * sc.J_total(), 0.6 * sc.J_total(), sc.J_total()))),
              SimTK::Transform()) {
    if (sc.dtc) {
      motor = &DtcInductionMotor::add(forces, rotor, sc.machine, sc.drive);
      if (sc.t_on > 0) system.addEventHandler(new SpeedReferenceStep(*motor, sc.t_on, sc.w_ref));
    } else {
      motor = &DtcInductionMotor::add(forces, rotor, sc.machine, sc.grid);
    }
    load = &BenchLoad::add(forces, rotor, sc.load);
    monitor = new RunMonitor();
    system.addEventReporter(monitor);  // before any State is made (simulate() needs it)
  }
  double speed(const SimTK::State& s) const { return rotor.getOneU(s, 0); }
  double kineticEnergy(const SimTK::State& s) const { return matter.calcKineticEnergy(s); }
};

std::vector<Column> benchColumns(const Bench& b, bool dtc) {
  const DtcInductionMotor& m = *b.motor;
  std::vector<Column> c;
  c.push_back({"time_s", [](const SimTK::State& s) { return s.getTime(); }});
  c.push_back({"n_m_rpm", [&b](const SimTK::State& s) { return b.speed(s) / kRpm; }});
  c.push_back({"T_e_Nm", [&m](const SimTK::State& s) { return m.calcTorque(s); }});
  c.push_back({"T_load_Nm", [&b](const SimTK::State& s) { return -b.load->calcTorque(s); }});
  c.push_back({"i_a_A", [&m](const SimTK::State& s) { return m.calcPhaseCurrents(s).a; }});
  c.push_back({"i_b_A", [&m](const SimTK::State& s) { return m.calcPhaseCurrents(s).b; }});
  c.push_back({"i_c_A", [&m](const SimTK::State& s) { return m.calcPhaseCurrents(s).c; }});
  c.push_back({"i_line_a_A", [&m](const SimTK::State& s) { return m.calcLineCurrents(s).a; }});
  c.push_back({"i_line_b_A", [&m](const SimTK::State& s) { return m.calcLineCurrents(s).b; }});
  c.push_back({"i_line_c_A", [&m](const SimTK::State& s) { return m.calcLineCurrents(s).c; }});
  c.push_back(
      {"i_s_peak_A", [&m](const SimTK::State& s) { return m.calcStatorCurrentMagnitude(s); }});
  c.push_back({"i_rms_A", [&m](const SimTK::State& s) { return m.getFilteredRmsCurrent(s); }});
  c.push_back({"psi_s_Wb", [&m](const SimTK::State& s) { return m.calcTrueFluxMagnitude(s); }});
  c.push_back({"P_in_W", [&m](const SimTK::State& s) { return m.calcInputPower(s); }});
  c.push_back({"P_cu_W", [&m](const SimTK::State& s) { return m.calcCopperLoss(s); }});
  c.push_back({"P_mech_W", [&m](const SimTK::State& s) { return m.calcMechanicalPower(s); }});
  if (dtc) {
    c.push_back(
        {"psi_est_Wb", [&m](const SimTK::State& s) { return m.getEstimatedFluxMagnitude(s); }});
    c.push_back({"T_est_Nm", [&m](const SimTK::State& s) { return m.getEstimatedTorque(s); }});
    c.push_back({"T_ref_Nm", [&m](const SimTK::State& s) { return m.getTorqueReference(s); }});
    c.push_back({"sector", [&m](const SimTK::State& s) { return double(m.getSector(s)); }});
    c.push_back({"S_a", [&m](const SimTK::State& s) { return double(m.getSwitches(s).S_a); }});
    c.push_back({"S_b", [&m](const SimTK::State& s) { return double(m.getSwitches(s).S_b); }});
    c.push_back({"S_c", [&m](const SimTK::State& s) { return double(m.getSwitches(s).S_c); }});
    c.push_back(
        {"n_ref_rpm", [&m](const SimTK::State& s) { return m.getRampedSpeedReference(s) / kRpm; }});
    c.push_back(
        {"f_s_Hz", [&m](const SimTK::State& s) { return m.getEstimatedStatorFrequency(s); }});
  }
  return c;
}

/// (t, |n|) samples for the time to speed, thinned by two whenever it fills up.
class SpeedHistory {
 public:
  void add(double t, double w) {
    if (count_++ % stride_ != 0) return;
    if (samples_.size() == kHistoryCapacity) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < samples_.size(); i += 2) samples_[k++] = samples_[i];
      samples_.resize(k);
      stride_ *= 2;
    }
    samples_.emplace_back(t, std::abs(w));
  }
  /// First sample time from which |w| stays >= w_threshold (the last sample's time if the
  /// last sample is below it); NaN for an empty history.
  double timeAbove(double w_threshold) const {
    double t = std::numeric_limits<double>::quiet_NaN();
    for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
      if (it->second < w_threshold) break;
      t = it->first;
    }
    if (std::isnan(t) && !samples_.empty()) t = samples_.back().first;
    return t;
  }
  long stride() const { return stride_; }

 private:
  std::vector<std::pair<double, double>> samples_;
  long count_ = 0;
  long stride_ = 1;
};

/// Everything collected while the run goes.
struct Collected {
  RunningStats i_peak, torque;           // whole run
  RunningStats n_w, T_w, irms_w, psi_w;  // steady window
  SpeedHistory history;
  bool window_started = false;
  long window_samples = 0;      // DTC controller samples at the window start
  long window_transitions = 0;  // switch transitions (all legs) at the window start
};

long totalTransitions(const DtcState& st) {
  return st.transitions[0] + st.transitions[1] + st.transitions[2];
}

// ---- results ---------------------------------------------------------------------------------

nlohmann::json statsJson(const ColumnStats& c) {
  return {{"mean", c.mean}, {"rms_fluct", c.rms_fluct}, {"min", c.min},
          {"max", c.max},   {"t_min_s", c.t_min},       {"t_max_s", c.t_max}};
}

nlohmann::json nullIfNan(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json scenarioJson(const BenchScenario& sc) {
  const BenchFlags& f = sc.flags;
  const InductionMachineParams& m = sc.machine;
  nlohmann::json j;
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["scenario"] = {{"name", "motor_bench"},
                   {"model", f.model_path},
                   {"model_name", sc.model_name},
                   {"duration_s", f.duration},
                   {"seed", f.seed},
                   {"output_rate_Hz", f.output_rate},
                   {"integrator", "rk3"},
                   {"step_s", sc.step},
                   {"supply", sc.dtc ? "dtc" : "dol"},
                   {"switch_on_s", sc.t_on},
                   {"steady_window_from_s", (1 - kSteadyFraction) * f.duration}};
  j["motor"] = {{"R_s_ohm", m.R_s},    {"R_r_ohm", m.R_r},        {"L_ls_H", m.L_ls},
                {"L_lr_H", m.L_lr},    {"L_m_H", m.L_m},          {"pole_pairs", m.p},
                {"J_m_kg_m2", sc.J_m}, {"I_rated_A", sc.I_rated}, {"T_rated_Nm", sc.T_rated}};
  if (sc.dtc) {
    const DtcParams& d = sc.drive;
    j["drive"] = {{"V_dc_V", d.V_dc},
                  {"T_s_s", d.T_s},
                  {"T_speed_s", d.T_speed},
                  {"d_psi_Wb", d.d_psi},
                  {"d_T_Nm", d.d_T},
                  {"psi_ref_Wb", d.psi_ref},
                  {"n_base_rpm", d.w_base / kRpm},
                  {"Kp_Nms_rad", d.Kp},
                  {"Ki_Nm_rad", d.Ki},
                  {"T_max_Nm", d.T_max},
                  {"ramp_rpm_s", d.ramp_max / kRpm},
                  {"flux_source", d.true_flux ? "true flux" : "estimator"},
                  {"n_ref_rpm", sc.w_ref / kRpm}};
  } else {
    const GridSupply& g = sc.grid;
    j["drive"] = {{"V_line_V", g.V_line_rms},
                  {"frequency_Hz", g.f},
                  {"connection", g.connection == WindingConnection::Star ? "star" : "delta"},
                  {"winding_voltage_rms_V", g.calcWindingVoltagePeak() / std::sqrt(2.0)},
                  {"currents", g.connection == WindingConnection::Star
                                   ? "winding = line"
                                   : "i_a_A..i_c_A winding, i_line_a_A..i_line_c_A line"}};
  }
  j["load"] = {{"kind", toString(sc.load.kind)},
               {"exponent", sc.load.exponent()},
               {"T_L_Nm", sc.load.T_L},
               {"n_L_rpm", sc.load.w_L / kRpm},
               {"standstill_band_rpm", sc.load.w_smooth / kRpm},
               {"J_load_kg_m2", sc.J_load}};
  return j;
}

}  // namespace
}  // namespace shearer

int main(int argc, char** argv) {
  using namespace shearer;
  CLI::App app{"motor_bench: the model's induction motor alone on a load, DOL or DTC"};
  BenchFlags f;
  GivenFlags g{};
  addFlags(app, f, g);
  if (const int rc = shearer::parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain("motor_bench", [&] {
    std::vector<std::string> warnings;
    const Model model = loadModel(f.model_path, &warnings);
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
    const BenchScenario sc = resolve(f, g, model);

    Bench bench(sc);
    const DtcInductionMotor& motor = *bench.motor;
    SimTK::State s = bench.system.realizeTopology();
    bench.system.realizeModel(s);
    if (sc.dtc && !(sc.t_on > 0)) motor.setSpeedReference(s, sc.w_ref);

    std::filesystem::create_directories(f.out);
    CsvRecorder csv(f.out + "/timeseries.csv", benchColumns(bench, sc.dtc));
    const int col_i_peak = csv.find("i_s_peak_A"), col_T = csv.find("T_e_Nm");
    const int col_n = csv.find("n_m_rpm"), col_irms = csv.find("i_rms_A");
    const int col_psi = csv.find("psi_s_Wb");
    const double t_window = (1 - kSteadyFraction) * f.duration;
    Collected acc;
    const double w_guard = kRunawayFactor * sc.w_max;

    RunHooks hooks;
    hooks.output_period = 1.0 / f.output_rate;
    hooks.progress = isatty(2) != 0;
    hooks.output = [&](const SimTK::State& st) {
      bench.system.realize(st, SimTK::Stage::Acceleration);
      csv.write(st);
      const std::vector<double>& r = csv.lastRow();
      const double t = st.getTime();
      acc.i_peak.add(t, r[col_i_peak]);
      acc.torque.add(t, r[col_T]);
      acc.history.add(t, bench.speed(st));
      if (t >= t_window) {
        if (!acc.window_started && sc.dtc) {
          const DtcState& c = motor.getDtcState(st);
          acc.window_samples = c.counted_samples;
          acc.window_transitions = totalTransitions(c);
        }
        acc.window_started = true;
        acc.n_w.add(t, r[col_n]);
        acc.T_w.add(t, r[col_T]);
        acc.irms_w.add(t, r[col_irms]);
        acc.psi_w.add(t, r[col_psi]);
      }
    };
    hooks.guard = [&](const SimTK::State& st) -> std::string {
      for (int i = 0; i < st.getNY(); ++i)
        if (!std::isfinite(st.getY()[i]))
          return "non-finite state at t = " + std::to_string(st.getTime()) + " s";
      if (std::abs(bench.speed(st)) > w_guard)
        return "runaway: speed " + std::to_string(bench.speed(st) / kRpm) +
               " r/min at t = " + std::to_string(st.getTime()) + " s";
      return {};
    };
    installStopSignalHandlers();
    const auto cpu0 = std::clock();
    const RunResult res = simulate(bench.system, *bench.monitor, s, f.duration,
                                   IntegratorSettings{"rk3", sc.step}, hooks);
    const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    csv.flush();

    // Key figures.
    const double w_final = bench.speed(s);
    const double i_rms_final = motor.getFilteredRmsCurrent(s);
    const ColumnStats ip = acc.i_peak.get(), tq = acc.torque.get();
    const double t95 = std::abs(w_final) > kStalledSpeed
                           ? acc.history.timeAbove(kSpeedFraction * std::abs(w_final))
                           : std::numeric_limits<double>::quiet_NaN();
    const double i_rated_peak = std::sqrt(2.0) * sc.I_rated;
    const double peak_ratio =
        i_rated_peak > 0 ? ip.max / i_rated_peak : std::numeric_limits<double>::quiet_NaN();
    const ColumnStats Tw = acc.T_w.get();
    // Ripple relative to the mean torque, where there is a mean to speak of.
    const double T_meaningful = sc.T_rated > 0 ? kRippleMinFraction * sc.T_rated : 1.0;
    const double ripple = Tw.count > 0 && std::abs(Tw.mean) > T_meaningful
                              ? Tw.rms_fluct / std::abs(Tw.mean)
                              : std::numeric_limits<double>::quiet_NaN();
    // Energy: E_in = E_cu + W_mag + KE + W_load (everything starts at zero).
    bench.system.realize(s, SimTK::Stage::Acceleration);
    const double E_in = motor.getInputEnergy(s), E_cu = motor.getCopperLossEnergy(s);
    const double W_mag = motor.calcMagneticEnergy(s), KE = bench.kineticEnergy(s);
    const double W_load = bench.load->getAbsorbedEnergy(s);
    const double residual = E_in - E_cu - W_mag - KE - W_load;

    nlohmann::json j = scenarioJson(sc);
    j["run"] = {
        {"ended_by", res.ended_by}, {"completed", res.completed},
        {"t_end_s", res.t_end},     {"wall_s", res.wall_s},
        {"cpu_s", cpu_s},           {"wall_per_sim_s", res.t_end > 0 ? res.wall_s / res.t_end : 0},
        {"steps", res.steps},       {"realizations", res.realizations},
        {"rows", csv.rows()},       {"timeseries", "timeseries.csv"}};
    nlohmann::json r;
    r["final_speed_rpm"] = w_final / kRpm;
    r["final_i_rms_A"] = nullIfNan(i_rms_final);
    r["i_s_peak_max_A"] = ip.max;
    r["i_s_peak_max_time_s"] = ip.t_max;
    r["peak_current_ratio_to_rated_peak"] = nullIfNan(peak_ratio);
    r["T_e_max_Nm"] = tq.max;
    r["T_e_max_time_s"] = tq.t_max;
    r["T_e_min_Nm"] = tq.min;
    r["T_e_min_time_s"] = tq.t_min;
    r["time_to_95pct_final_speed_s"] = nullIfNan(t95);
    r["time_to_speed_resolution_s"] = double(acc.history.stride()) / f.output_rate;
    r["steady_window"] = {{"from_s", t_window},
                          {"n_m_rpm", statsJson(acc.n_w.get())},
                          {"T_e_Nm", statsJson(Tw)},
                          {"i_rms_A", statsJson(acc.irms_w.get())},
                          {"psi_s_Wb", statsJson(acc.psi_w.get())},
                          {"torque_ripple_rms_fraction", nullIfNan(ripple)}};
    double f_sw_window = std::numeric_limits<double>::quiet_NaN();
    if (sc.dtc) {
      const DtcState& c = motor.getDtcState(s);
      r["mean_switching_frequency_Hz"] = motor.getMeanSwitchingFrequency(s);
      r["leg_switching_frequency_Hz"] = {motor.getLegSwitchingFrequency(s, 0),
                                         motor.getLegSwitchingFrequency(s, 1),
                                         motor.getLegSwitchingFrequency(s, 2)};
      const long n = c.counted_samples - acc.window_samples;
      if (acc.window_started && n > 0)
        f_sw_window = double(totalTransitions(c) - acc.window_transitions) / 3.0 / 2.0 /
                      (double(n) * sc.drive.T_s);
      r["steady_window"]["mean_switching_frequency_Hz"] = nullIfNan(f_sw_window);
    }
    r["energy"] = {{"E_in_J", E_in},
                   {"E_cu_J", E_cu},
                   {"W_mag_J", W_mag},
                   {"KE_J", KE},
                   {"W_load_J", W_load},
                   {"residual_J", residual},
                   {"residual_fraction", E_in != 0 ? residual / std::abs(E_in) : 0.0}};
    j["results"] = r;
    std::ofstream(f.out + "/summary.json") << j.dump(2) << "\n";

    // The short table.
    std::printf("motor_bench: %s, motor of %s, load %s", sc.dtc ? "DTC" : "DOL",
                sc.model_name.c_str(), toString(sc.load.kind).c_str());
    if (sc.load.kind != BenchLoadKind::None) std::printf(" %.0f N m", sc.load.T_L);
    std::printf(", %s at t = %.4g s (wall %.2f s, CPU %.2f s)\n", res.ended_by.c_str(), res.t_end,
                res.wall_s, cpu_s);
    std::printf("  %-30s %12.2f r/min\n", "final speed", w_final / kRpm);
    std::printf("  %-30s %12.2f A\n", "final i_rms", i_rms_final);
    std::printf("  %-30s %12.1f A at %.4f s", "peak |i_s| (winding peak)", ip.max, ip.t_max);
    if (std::isfinite(peak_ratio)) std::printf(" (%.2f x rated peak)", peak_ratio);
    std::printf("\n  %-30s %12.1f N m at %.4f s\n", "peak T_e", tq.max, tq.t_max);
    if (std::isfinite(t95))
      std::printf("  %-30s %12.4f s\n", "time to 95 % of final speed", t95);
    else
      std::printf("  %-30s %12s\n", "time to 95 % of final speed", "-");
    std::printf("  %-30s %12.1f N m, fluctuation %.1f N m RMS", "T_e over the last quarter",
                Tw.mean, Tw.rms_fluct);
    if (std::isfinite(ripple)) std::printf(" (%.2f %%)", 100 * ripple);
    std::printf("\n");
    if (sc.dtc)
      std::printf("  %-30s %12.0f Hz (last quarter %.0f Hz)\n", "mean switching frequency",
                  motor.getMeanSwitchingFrequency(s), f_sw_window);
    std::printf("  %-30s %12.3g of E_in\n", "energy balance residual",
                E_in != 0 ? residual / std::abs(E_in) : 0.0);
    std::printf("results in %s/ (timeseries.csv, summary.json)\n", f.out.c_str());
    return res.completed ? kExitCompleted : kExitStopped;
  });
}
