#include "sim/motor_bench_run.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include "forces/constants.h"
#include "sim/format.h"
#include "sim/guards.h"
#include "sim/hdf5_recorder.h"

namespace shearer {
namespace {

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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// (t, |w|) samples for the time to speed, thinned by two whenever it fills up.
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
    double t = kNaN;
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
  // The last row written: what a stopped run reports as its final values.
  double t_last = kNaN, w_last = kNaN, irms_last = kNaN;
};

long totalTransitions(const DtcState& st) {
  return st.transitions[0] + st.transitions[1] + st.transitions[2];
}

nlohmann::json statsJson(const ColumnStats& c) {
  return {{"mean", c.mean}, {"rms_fluct", c.rms_fluct}, {"min", c.min},
          {"max", c.max},   {"t_min_s", c.t_min},       {"t_max_s", c.t_max}};
}

nlohmann::json nullIfNan(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// Appends printf-formatted text to `to`.
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void appendf(std::string& to, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  if (n < 0) return;
  if (std::size_t(n) < sizeof buffer) {
    to.append(buffer, std::size_t(n));
    return;
  }
  std::string big(std::size_t(n) + 1, '\0');
  va_start(args, format);
  std::vsnprintf(big.data(), big.size(), format, args);
  va_end(args);
  to.append(big.data(), std::size_t(n));
}

/// The key figures from the collected statistics and the state the run ended in.
MotorBenchFigures figuresOf(MotorBench& bench, const MotorBenchRunOptions& o, const Collected& acc,
                            const SimTK::State& s) {
  const MotorBenchSpec& sc = bench.getSpec();
  const InductionMotorElement& motor = bench.getMotor();
  MotorBenchFigures k;
  k.w_final = bench.getSpeed(s);
  k.i_rms_final = motor.getFilteredRmsCurrent(s);
  k.i_peak = acc.i_peak.get();
  k.torque = acc.torque.get();
  k.t95 = std::abs(k.w_final) > kStalledSpeed
              ? acc.history.timeAbove(kSpeedFraction * std::abs(k.w_final))
              : kNaN;
  k.t95_resolution = double(acc.history.stride()) / o.output_rate;
  const double i_rated_peak = std::sqrt(2.0) * sc.I_rated;
  k.peak_ratio = i_rated_peak > 0 ? k.i_peak.max / i_rated_peak : kNaN;
  k.t_window = (1 - kSteadyFraction) * o.duration;
  k.n_window = acc.n_w.get();
  k.T_window = acc.T_w.get();
  k.i_rms_window = acc.irms_w.get();
  k.psi_window = acc.psi_w.get();
  // Ripple relative to the mean torque, where there is a mean to speak of.
  const double T_meaningful = sc.T_rated > 0 ? kRippleMinFraction * sc.T_rated : 1.0;
  k.ripple = k.T_window.count > 0 && std::abs(k.T_window.mean) > T_meaningful
                 ? k.T_window.rms_fluct / std::abs(k.T_window.mean)
                 : kNaN;
  // Energy: E_in = E_cu + W_mag + KE + W_load (everything starts at zero).
  bench.getSystem().realize(s, SimTK::Stage::Acceleration);
  k.E_in = motor.getInputEnergy(s);
  k.E_cu = motor.getCopperLossEnergy(s);
  k.W_mag = motor.calcMagneticEnergy(s);
  k.KE = bench.calcKineticEnergy(s);
  k.W_load = bench.getLoad().getAbsorbedEnergy(s);
  k.residual = k.E_in - k.E_cu - k.W_mag - k.KE - k.W_load;
  k.f_sw_mean = kNaN;
  k.f_sw_leg = {kNaN, kNaN, kNaN};
  k.f_sw_window = kNaN;
  if (const DtcInductionMotor* dtc = bench.getDtcMotor()) {
    const DtcState& c = dtc->getDtcState(s);
    k.f_sw_mean = dtc->getMeanSwitchingFrequency(s);
    for (int leg = 0; leg < 3; ++leg) k.f_sw_leg[leg] = dtc->getLegSwitchingFrequency(s, leg);
    const long n = c.counted_samples - acc.window_samples;
    if (acc.window_started && n > 0)
      k.f_sw_window = double(totalTransitions(c) - acc.window_transitions) / 3.0 / 2.0 /
                      (double(n) * sc.drive.T_s);
  }
  return k;
}

}  // namespace

double MotorBenchFigures::residualFraction() const {
  if (!std::isfinite(E_in) || !std::isfinite(residual)) return kNaN;
  return E_in != 0 ? residual / std::abs(E_in) : 0.0;
}

std::vector<Column> motorBenchColumns(const MotorBench& b) {
  const InductionMotorElement& m = b.getMotor();
  std::vector<Column> c;
  c.push_back({"time_s", [](const SimTK::State& s) { return s.getTime(); }});
  c.push_back({"n_m_rpm", [&b](const SimTK::State& s) { return b.getSpeed(s) / kRadPerSPerRpm; }});
  c.push_back({"T_e_Nm", [&m](const SimTK::State& s) { return m.calcTorque(s); }});
  c.push_back({"T_load_Nm", [&b](const SimTK::State& s) { return -b.getLoad().calcTorque(s); }});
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
  if (const DtcInductionMotor* d = b.getDtcMotor()) {
    c.push_back(
        {"psi_est_Wb", [d](const SimTK::State& s) { return d->getEstimatedFluxMagnitude(s); }});
    c.push_back({"T_est_Nm", [d](const SimTK::State& s) { return d->getEstimatedTorque(s); }});
    c.push_back({"T_ref_Nm", [d](const SimTK::State& s) { return d->getTorqueReference(s); }});
    c.push_back({"sector", [d](const SimTK::State& s) { return double(d->getSector(s)); }});
    c.push_back({"S_a", [d](const SimTK::State& s) { return double(d->getSwitches(s).S_a); }});
    c.push_back({"S_b", [d](const SimTK::State& s) { return double(d->getSwitches(s).S_b); }});
    c.push_back({"S_c", [d](const SimTK::State& s) { return double(d->getSwitches(s).S_c); }});
    c.push_back({"n_ref_rpm", [d](const SimTK::State& s) {
                   return d->getRampedSpeedReference(s) / kRadPerSPerRpm;
                 }});
    c.push_back(
        {"f_s_Hz", [d](const SimTK::State& s) { return d->getEstimatedStatorFrequency(s); }});
  }
  return c;
}

MotorBenchRun runMotorBench(MotorBench& bench, const MotorBenchRunOptions& o) {
  const MotorBenchSpec& sc = bench.getSpec();
  const DtcInductionMotor* dtc = bench.getDtcMotor();
  MotorBenchRun run;
  run.state = bench.makeState();

  std::filesystem::create_directories(o.out);
  const std::unique_ptr<Recorder> recorder =
      makeRecorder(o.format, o.out, motorBenchColumns(bench));
  Recorder& csv = *recorder;
  const int col_i_peak = csv.find("i_s_peak_A"), col_T = csv.find("T_e_Nm");
  const int col_n = csv.find("n_m_rpm"), col_irms = csv.find("i_rms_A");
  const int col_psi = csv.find("psi_s_Wb");
  const double t_window = (1 - kSteadyFraction) * o.duration;
  Collected acc;
  const double w_guard = kRunawayFactor * sc.w_max;

  // The columns evaluated once more before a row is written: a row with a non-finite value
  // (a state that is finite but that the machine's equations cannot use) is not written, and
  // the guard stops the run there with the column named.
  const std::vector<Column> checked = motorBenchColumns(bench);
  std::string row_problem;

  RunHooks hooks;
  hooks.output_period = 1.0 / o.output_rate;
  hooks.progress = o.progress;
  hooks.output = [&](const SimTK::State& st) {
    // A state the guard stops the run at (non-finite, a runaway) gives no row.
    if (!row_problem.empty() || !checkFiniteState(st).empty() ||
        std::abs(bench.getSpeed(st)) > w_guard)
      return;
    bench.getSystem().realize(st, SimTK::Stage::Acceleration);
    for (const Column& c : checked) {
      const double v = c.get(st);
      if (!std::isfinite(v)) {
        row_problem = "non-finite " + c.name + " (" + std::to_string(v) +
                      ") at t = " + formatFixed(st.getTime(), 6) + " s";
        return;
      }
    }
    csv.write(st);
    const std::vector<double>& r = csv.lastRow();
    const double t = st.getTime();
    acc.i_peak.add(t, r[col_i_peak]);
    acc.torque.add(t, r[col_T]);
    acc.history.add(t, bench.getSpeed(st));
    acc.t_last = t;
    acc.w_last = bench.getSpeed(st);
    acc.irms_last = r[col_irms];
    if (t >= t_window) {
      if (!acc.window_started && sc.dtc) {
        const DtcState& c = dtc->getDtcState(st);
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
  // The scenarios' guards (src/sim/guards.h) that apply to a motor alone: a finite state,
  // and a speed below the runaway limit; and the row check above.
  hooks.guard = [&](const SimTK::State& st) -> std::string {
    if (std::string why = checkFiniteState(st); !why.empty()) return why;
    if (!row_problem.empty()) return row_problem;
    if (std::abs(bench.getSpeed(st)) > w_guard)
      return "runaway: motor speed " + shortNumber(bench.getSpeed(st) / kRadPerSPerRpm) +
             " r/min above the limit " + shortNumber(w_guard / kRadPerSPerRpm) + " r/min (" +
             shortNumber(kRunawayFactor) +
             " x the largest speed of the run) at t = " + formatFixed(st.getTime(), 6) + " s";
    return {};
  };
  installStopSignalHandlers();
  const auto cpu0 = std::clock();
  run.result = simulate(bench.updSystem(), bench.updMonitor(), run.state, o.duration,
                        IntegratorSettings{"rk3", sc.step}, hooks);
  run.cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  csv.flush();
  run.rows = csv.rows();
  run.figures = figuresOf(bench, o, acc, run.state);
  if (!run.result.completed && run.result.ended_by.rfind("guard: ", 0) == 0) {
    // The state the guard stopped at cannot be trusted: the final values are the last row's,
    // and the energies (of that state) are not given.
    MotorBenchFigures& k = run.figures;
    k.w_final = acc.w_last;
    k.i_rms_final = acc.irms_last;
    k.t95 = std::abs(k.w_final) > kStalledSpeed
                ? acc.history.timeAbove(kSpeedFraction * std::abs(k.w_final))
                : kNaN;
    k.E_in = k.E_cu = k.W_mag = k.KE = k.W_load = k.residual = kNaN;
  }
  run.t_last_row = acc.t_last;
  return run;
}

nlohmann::json motorBenchSummary(const MotorBenchSpec& sc, const MotorBenchRunOptions& o,
                                 const MotorBenchRun& run) {
  const InductionMachineParams& m = sc.machine;
  const RunResult& res = run.result;
  const MotorBenchFigures& k = run.figures;
  nlohmann::json j;
  j["software"] = {{"name", "shearer-sim"}, {"version", SHEARER_VERSION}};
  j["scenario"] = {{"name", "motor_bench"},
                   {"model", o.model_path},
                   {"model_name", sc.model_name},
                   {"duration_s", o.duration},
                   {"seed", o.seed},
                   {"output_rate_Hz", o.output_rate},
                   {"integrator", "rk3"},
                   {"step_s", sc.step},
                   {"supply", sc.dtc ? "dtc" : "dol"},
                   {"switch_on_s", sc.t_on},
                   {"steady_window_from_s", (1 - kSteadyFraction) * o.duration}};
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
                  {"n_base_rpm", d.w_base / kRadPerSPerRpm},
                  {"Kp_Nms_rad", d.Kp},
                  {"Ki_Nm_rad", d.Ki},
                  {"T_max_Nm", d.T_max},
                  {"ramp_rpm_s", d.ramp_max / kRadPerSPerRpm},
                  {"flux_source", d.true_flux ? "true flux" : "estimator"},
                  {"n_ref_rpm", sc.w_ref / kRadPerSPerRpm}};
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
               {"n_L_rpm", sc.load.w_L / kRadPerSPerRpm},
               {"standstill_band_rpm", sc.load.w_smooth / kRadPerSPerRpm},
               {"J_load_kg_m2", sc.J_load}};
  j["run"] = {
      {"ended_by", res.ended_by}, {"completed", res.completed},
      {"t_end_s", res.t_end},     {"wall_s", res.wall_s},
      {"cpu_s", run.cpu_s},       {"wall_per_sim_s", res.t_end > 0 ? res.wall_s / res.t_end : 0},
      {"steps", res.steps},       {"realizations", res.realizations},
      {"rows", run.rows},         {"timeseries", timeseriesFile(o.format)}};
  nlohmann::json r;
  r["final_speed_rpm"] = nullIfNan(k.w_final / kRadPerSPerRpm);
  r["final_i_rms_A"] = nullIfNan(k.i_rms_final);
  r["i_s_peak_max_A"] = nullIfNan(k.i_peak.max);
  r["i_s_peak_max_time_s"] = nullIfNan(k.i_peak.t_max);
  r["peak_current_ratio_to_rated_peak"] = nullIfNan(k.peak_ratio);
  r["T_e_max_Nm"] = nullIfNan(k.torque.max);
  r["T_e_max_time_s"] = nullIfNan(k.torque.t_max);
  r["T_e_min_Nm"] = nullIfNan(k.torque.min);
  r["T_e_min_time_s"] = nullIfNan(k.torque.t_min);
  r["time_to_95pct_final_speed_s"] = nullIfNan(k.t95);
  r["time_to_speed_resolution_s"] = k.t95_resolution;
  r["steady_window"] = {{"from_s", k.t_window},
                        {"n_m_rpm", statsJson(k.n_window)},
                        {"T_e_Nm", statsJson(k.T_window)},
                        {"i_rms_A", statsJson(k.i_rms_window)},
                        {"psi_s_Wb", statsJson(k.psi_window)},
                        {"torque_ripple_rms_fraction", nullIfNan(k.ripple)}};
  if (sc.dtc) {
    r["mean_switching_frequency_Hz"] = nullIfNan(k.f_sw_mean);
    r["leg_switching_frequency_Hz"] = {nullIfNan(k.f_sw_leg[0]), nullIfNan(k.f_sw_leg[1]),
                                       nullIfNan(k.f_sw_leg[2])};
    r["steady_window"]["mean_switching_frequency_Hz"] = nullIfNan(k.f_sw_window);
  }
  r["energy"] = {{"E_in_J", nullIfNan(k.E_in)},
                 {"E_cu_J", nullIfNan(k.E_cu)},
                 {"W_mag_J", nullIfNan(k.W_mag)},
                 {"KE_J", nullIfNan(k.KE)},
                 {"W_load_J", nullIfNan(k.W_load)},
                 {"residual_J", nullIfNan(k.residual)},
                 {"residual_fraction", nullIfNan(k.residualFraction())}};
  j["results"] = r;
  return j;
}

void writeMotorBenchSummary(const nlohmann::json& summary, const MotorBenchRunOptions& o) {
  std::ofstream(o.out + "/summary.json") << summary.dump(2) << "\n";
  if (o.format == "hdf5")
    attachSummary(o.out + "/" + timeseriesFile(o.format), summary.dump(2) + "\n");
}

std::string motorBenchReport(const MotorBenchSpec& sc, const MotorBenchRunOptions& o,
                             const MotorBenchRun& run) {
  const RunResult& res = run.result;
  const MotorBenchFigures& k = run.figures;
  // A figure the run could not give (a non-finite state, no sample in the window) is "n/a".
  auto num = [](double v, const char* format) {
    if (!std::isfinite(v)) return std::string("n/a");
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b);
  };
  std::string t;
  appendf(t, "motor_bench: %s, motor of %s, load %s", sc.dtc ? "DTC" : "DOL", sc.model_name.c_str(),
          toString(sc.load.kind).c_str());
  if (sc.load.kind != BenchLoadKind::None) appendf(t, " %.0f N m", sc.load.T_L);
  appendf(t, ", %s at t = %.4g s (wall %.2f s, CPU %.2f s)\n", res.ended_by.c_str(), res.t_end,
          res.wall_s, run.cpu_s);
  if (!res.completed)
    appendf(t, "  the run stopped early: the figures below are those of the rows up to t = %s s\n",
            num(run.t_last_row, "%.6g").c_str());
  appendf(t, "  %-30s %12s r/min\n", "final speed",
          num(k.w_final / kRadPerSPerRpm, "%.2f").c_str());
  appendf(t, "  %-30s %12s A\n", "final i_rms", num(k.i_rms_final, "%.2f").c_str());
  appendf(t, "  %-30s %12s A at %s s", "peak |i_s| (winding peak)",
          num(k.i_peak.max, "%.1f").c_str(), num(k.i_peak.t_max, "%.4f").c_str());
  if (std::isfinite(k.peak_ratio)) appendf(t, " (%.2f x rated peak)", k.peak_ratio);
  appendf(t, "\n  %-30s %12s N m at %s s\n", "T_e min", num(k.torque.min, "%.1f").c_str(),
          num(k.torque.t_min, "%.4f").c_str());
  appendf(t, "  %-30s %12s N m at %s s\n", "T_e max", num(k.torque.max, "%.1f").c_str(),
          num(k.torque.t_max, "%.4f").c_str());
  // No time to speed (never reached, or a stopped run): a dash, with no unit.
  if (std::isfinite(k.t95))
    appendf(t, "  %-30s %12s s\n", "time to 95 % of final speed", num(k.t95, "%.4f").c_str());
  else
    appendf(t, "  %-30s %12s\n", "time to 95 % of final speed", "-");
  appendf(t, "  %-30s %12s N m, fluctuation %s N m RMS", "T_e over the last quarter",
          num(k.T_window.mean, "%.1f").c_str(), num(k.T_window.rms_fluct, "%.1f").c_str());
  if (std::isfinite(k.ripple)) appendf(t, " (%.2f %%)", 100 * k.ripple);
  appendf(t, "\n");
  if (sc.dtc)
    appendf(t, "  %-30s %12s Hz (last quarter %s Hz)\n", "mean switching frequency",
            num(k.f_sw_mean, "%.0f").c_str(), num(k.f_sw_window, "%.0f").c_str());
  appendf(t, "  %-30s %12s of E_in\n", "energy balance residual",
          num(k.residualFraction(), "%.3g").c_str());
  appendf(t, "results in %s/ (%s, summary.json)\n", o.out.c_str(),
          timeseriesFile(o.format).c_str());
  return t;
}

}  // namespace shearer
