#include "scheme_common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "analysis/modal.h"
#include "analysis/stft.h"

namespace shearer {
namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;
/// i_rms within this fraction of its final value counts as settled (its DTC ripple is about
/// 0.1 %).
constexpr double kSettleBand = 0.01;
/// A rise of i_rms above its pre-change value larger than this fraction is a rise a
/// current-watching loop would act on (the steady ripple is about 0.1 %).
constexpr double kRiseBand = 0.005;
/// A ridge within 2 % of a natural frequency is that mode (the bands between single- and
/// double-tooth contact are 4-7 % wide; the 8 kHz map's bins are 50 Hz, 1 % at 5 kHz).
constexpr double kModeMatchRel = 0.02;
/// Window of the 0-600 Hz map, s (5 Hz bins: the mesh frequency is 33.5 Hz).
constexpr double kStft600WindowS = 0.2;
/// Ridges reported per map (the eight strongest tracks).
constexpr int kRidgeCount = 8;
/// Two ridges closer than this are one (spectral peaks within it are one peak), Hz: the
/// mesh-order lines that pass the highest modes are 4 f_mesh = 134 Hz apart.
constexpr double kRidgeSeparationHz = 100.0;
/// The band of the highest modes' ridges reaches this fraction below the lowest and above
/// the highest of their frequencies over the meshing conditions (the 2 % match tolerance
/// and a 3 % margin), -.
constexpr double kTopBandMargin = 0.05;

const char* coordinatedStageName(CoordinatedStage s) {
  switch (s) {
    case CoordinatedStage::Watching:
      return "watching";
    case CoordinatedStage::MakingRoom:
      return "making_room";
    case CoordinatedStage::Raising:
      return "raising";
    case CoordinatedStage::Holding:
      return "holding";
  }
  return "";
}

}  // namespace

void addSchemeFlags(CLI::App& app, SchemeFlags& f) {
  app.add_option("--rise", f.rise_pct, "motor (drum) speed rise, % of the operating speed")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  app.add_option("--t-change", f.t_change, "start of the scheme, s")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  app.add_option("--ramp-time", f.ramp_s, "duration of each ramp, s")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_option("--haul-low", f.haul_low,
                 "reduced haul speed of scheme 2, m/min (0: 2/3 of the operating haul speed)")
      ->check(CLI::Range(0.0, 30.0))
      ->capture_default_str();
  app.add_option("--allowable-current", f.I_allow,
                 "allowable filtered RMS current, A (0: the motor's rated current)")
      ->check(CLI::Range(0.0, 1e5))
      ->capture_default_str();
  app.add_option("--stft-window", f.stft_window, "window of the 0-8000 Hz map, s")
      ->check(CLI::Range(1e-3, 1.0))
      ->capture_default_str();
}

int runFigureScript(const std::string& script, const std::string& args) {
  const std::string py = "/usr/bin/python3";
  if (std::system((py + " -c 'import matplotlib' 2>/dev/null").c_str()) != 0) {
    std::cerr << "figures skipped: " << py
              << " has no matplotlib (apt-get install python3-matplotlib)\n";
    return 1;
  }
  const std::string cmd =
      py + " " + std::string(SHEARER_SOURCE_DIR) + "/viz/" + script + " " + args;
  return std::system(cmd.c_str());
}

namespace {

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

/// Why a window ending at t_needed (s) is not inside a run that ended at t_end (s).
std::string missingWhy(const RunResult& r, double t_end_requested, double t_needed) {
  const std::string ends = r.completed ? "the run ends at " + fixed(t_end_requested, 2) + " s"
                                       : "the run stopped at " + fixed(r.t_end, 3) + " s";
  return ends + "; this window needs " + fixed(t_needed, 2) + " s";
}

/// A window's figure: the value when the window is inside the run, else the reason.
WindowedValue windowed(bool inside, double v, const std::string& why) {
  WindowedValue w;
  if (inside)
    w.value = v;
  else
    w.why = why;
  return w;
}

nlohmann::json jsonOf(const WindowedValue& w) {
  return w.has() ? nlohmann::json(*w) : nlohmann::json(nullptr);
}

}  // namespace

std::string formatMetric(const WindowedValue& w, int digits, double scale, bool with_reason) {
  if (w.has()) return fixed(*w * scale, digits);
  return with_reason ? "n/a (" + w.why + ")" : "n/a";
}

double minimumSchemeDuration(const Scenario& sc) {
  return sc.t_change_end + kAfterSettleS + kMinAfterWindowS;
}

nlohmann::json toJson(const SchemeMetrics& m) {
  const std::pair<const char*, const WindowedValue*> fields[] = {
      {"adjusting_time_s", &m.t_adjust},
      {"i_rms_before_A", &m.i_before},
      {"i_rms_after_A", &m.i_after},
      {"i_rms_peak_A", &m.i_peak},
      {"i_rms_peak_time_s", &m.t_i_peak},
      {"time_above_allowable_s", &m.time_above_allow},
      {"M_d_before_Nm", &m.M_before},
      {"M_d_after_Nm", &m.M_after},
      {"T_cd_before_Nm", &m.Tcd_before},
      {"T_cd_after_Nm", &m.Tcd_after},
      {"T_cd_rms_fluct_before_Nm", &m.Tcd_rms_before},
      {"T_cd_rms_fluct_after_Nm", &m.Tcd_rms_after},
      {"F_sp1_before_N", &m.F_before},
      {"F_sp1_after_N", &m.F_after},
      {"F_sp1_rms_fluct_before_N", &m.F_rms_before},
      {"F_sp1_rms_fluct_after_N", &m.F_rms_after},
      {"load_ratio", &m.load_ratio},
      {"load_ratio_goktan", &m.load_ratio_predicted},
      {"n_m_before_rpm", &m.n_m_before},
      {"n_m_after_rpm", &m.n_m_after},
      {"n_d_before_rpm", &m.n_d_before},
      {"n_d_after_rpm", &m.n_d_after}};
  nlohmann::json j, missing = nlohmann::json::object();
  for (const auto& [key, w] : fields) {
    j[key] = jsonOf(*w);
    if (!w->has()) missing[key] = w->why;
  }
  j["allowable_current_A"] = m.I_allow;
  j["i_rms_peak_over_allowable"] =
      m.i_peak.has() && m.I_allow > 0 ? nlohmann::json(*m.i_peak / m.I_allow) : nullptr;
  if (m.closed_loop)
    j["closed_loop_verdict"] = {
        {"objective_reached", m.objective_reached ? nlohmann::json(*m.objective_reached) : nullptr},
        {"below_allowable_from_s", m.t_below_from},
        {"margin_rel", kObjectiveMarginRel},
        {"hold_s", kObjectiveHoldS},
        {"time_above_allowable_s", jsonOf(m.time_above_allow)},
        {"i_rms_peak_A", jsonOf(m.i_peak)},
        {"i_rms_final_A", jsonOf(m.i_after)},
        {"n_m_final_rpm", jsonOf(m.n_m_after)},
        {"speed_limit_reached", m.speed_limit_reached},
        {"t_speed_limit_s", m.t_speed_limit}};
  else
    j["stable_under_current_feedback"] = m.stable ? nlohmann::json(*m.stable) : nullptr;
  j["verdict"] = m.verdict;
  j["missing"] = missing;
  return j;
}

void printMetrics(const std::string& title, const SchemeMetrics& m) {
  // One figure a line: "n/a (why)" stands where a window was not inside the run.
  auto line = [](const char* name, const WindowedValue& w, int digits, const char* unit,
                 double scale = 1.0) {
    const std::string v = formatMetric(w, digits, scale);
    std::printf("  %-28s %s%s%s\n", name, v.c_str(), w.has() ? " " : "", w.has() ? unit : "");
  };
  std::printf("%s\n", title.c_str());
  line("adjusting time", m.t_adjust, 3, "s");
  line("i_rms before", m.i_before, 1, "A");
  line("i_rms after", m.i_after, 1, "A");
  if (m.i_peak.has())
    std::printf("  %-28s %.1f A at %.3f s (%.1f %% of allowable %.0f A)\n",
                "i_rms peak (from change)", *m.i_peak, *m.t_i_peak,
                m.I_allow > 0 ? 100 * *m.i_peak / m.I_allow : 0.0, m.I_allow);
  else
    line("i_rms peak (from change)", m.i_peak, 1, "A");
  line("time above allowable", m.time_above_allow, 3, "s");
  line("drum load M_d before", m.M_before, 1, "kN m", 1e-3);
  line("drum load M_d after", m.M_after, 1, "kN m", 1e-3);
  line("drum load ratio", m.load_ratio, 3, "");
  line("  Goktan prediction", m.load_ratio_predicted, 3, "");
  line("mesh force F_sp1 before", m.F_before, 1, "kN", 1e-3);
  line("mesh force F_sp1 after", m.F_after, 1, "kN", 1e-3);
  line("  RMS fluctuation before", m.F_rms_before, 2, "kN", 1e-3);
  line("  RMS fluctuation after", m.F_rms_after, 2, "kN", 1e-3);
  line("motor speed before", m.n_m_before, 1, "r/min");
  line("motor speed after", m.n_m_after, 1, "r/min");
  line("drum speed before", m.n_d_before, 2, "r/min");
  line("drum speed after", m.n_d_after, 2, "r/min");
  std::printf("  verdict: %s\n", m.verdict.c_str());
}

nlohmann::json runScheme(const CommonOptions& o, const SchemeFlags& f,
                         const ScenarioFactory& factory, SchemeMetrics* metrics_out) {
  Scenario sc;
  const SupervisorLog* log = nullptr;
  double I_allow = f.I_allow;
  ScenarioRun run = prepareRun(o, [&](DriveTrain& t) {
    if (I_allow <= 0) I_allow = t.model().motor.I_rated;
    sc = factory(t, I_allow);
    sc.duration = o.duration;
    log = &attachScenario(t, sc);
  });
  // A run that ends before the scheme starts shows nothing of it, and a change inside the
  // start-up transient has no steady "before": refuse both now.
  const double t_min = minimumSchemeDuration(sc);
  if (!(sc.t_change > sc.t_settle))
    throw InputError("--t-change " + fixed(sc.t_change, 3) +
                     " s lies inside the start-up transient, which ends at " +
                     fixed(sc.t_settle, 2) + " s; give a later --t-change");
  if (!(o.duration > sc.t_change))
    throw InputError("--duration " + fixed(o.duration, 3) + " s ends before the scheme starts at " +
                     fixed(sc.t_change, 2) + " s (--t-change); give more than " +
                     fixed(sc.t_change, 2) + " s, and at least " + fixed(t_min, 2) +
                     " s for every metric");
  if (o.duration < t_min)
    std::cerr << "note: --duration " << o.duration << " s is shorter than the " << fixed(t_min, 2)
              << " s the after-change figures need; they are reported as n/a\n";
  writeResolvedModel(run, o);
  run.allowable_A = I_allow;
  run.phase_at = [&sc](double t) {
    for (const Phase& p : sc.phases)
      if (t >= p.t0 && t < p.t1) return p.name;
    return std::string();
  };
  const double t_after0 = std::max(sc.t_change_end + kAfterSettleS, o.duration - 1.0);
  std::vector<StatsWindow> windows = {{"before", sc.t_settle, sc.t_change},
                                      {"after", t_after0, o.duration}};
  std::vector<double> ramp_ends;
  for (const RampEvent& r : sc.speed) ramp_ends.push_back(r.t1 + kAfterSettleS);
  std::cout << sc.name << ": " << sc.description << " (model " << run.model.name << ", "
            << o.duration << " s)\n";
  RecordedRun rec = runAndRecord(run, o, sc.t_settle, windows, true, ramp_ends);
  const RunResult& res = rec.result;

  // Which windows lie inside the run.
  const bool before_in = res.completed || res.t_end >= sc.t_change;
  const bool change_in = res.completed && o.duration >= sc.t_change_end + kAfterSettleS;
  const bool after_in = res.completed && o.duration >= t_min;
  const std::string why_before = missingWhy(res, o.duration, sc.t_change);
  const std::string why_change = missingWhy(res, o.duration, sc.t_change_end + kAfterSettleS);
  const std::string why_after = missingWhy(res, o.duration, t_min);

  SchemeMetrics m;
  m.I_allow = I_allow;
  m.closed_loop = sc.supervisor.kind != Supervisor::None;
  const bool have_i = run.train->inductionMotor() != nullptr;
  const std::string why_no_i = "no stator current with the ideal drive";
  auto before = [&](const char* col, bool fluct = false) {
    const ColumnStats& c = rec.at("before", col);
    return windowed(before_in && c.count > 0, fluct ? c.rms_fluct : c.mean, why_before);
  };
  auto after = [&](const char* col, bool fluct = false) {
    const ColumnStats& c = rec.at("after", col);
    return windowed(after_in && c.count > 0, fluct ? c.rms_fluct : c.mean, why_after);
  };
  m.i_before = have_i ? before("i_rms_A") : windowed(false, 0, why_no_i);
  m.i_after = have_i ? after("i_rms_A") : windowed(false, 0, why_no_i);
  m.M_before = before("M_d_Nm");
  m.M_after = after("M_d_Nm");
  m.Tcd_before = before("T_cd_Nm");
  m.Tcd_after = after("T_cd_Nm");
  m.Tcd_rms_before = before("T_cd_Nm", true);
  m.Tcd_rms_after = after("T_cd_Nm", true);
  m.F_before = before("F_sp1_N");
  m.F_after = after("F_sp1_N");
  m.F_rms_before = before("F_sp1_N", true);
  m.F_rms_after = after("F_sp1_N", true);
  const WindowedValue n0 = before("n_m_rpm"), n1 = after("n_m_rpm");
  m.n_m_before = n0;
  m.n_m_after = n1;
  m.n_d_before = before("n_d_rpm");
  m.n_d_after = after("n_d_rpm");
  const WindowedValue v0 = before("v_q_m_min"), v1 = after("v_q_m_min");
  const bool both = n0.has() && n1.has();
  m.load_ratio = windowed(both && m.M_before.has() && *m.M_before > 0,
                          both ? *m.M_after / *m.M_before : 0, n1.has() ? n0.why : n1.why);
  m.load_ratio_predicted =
      windowed(both, both ? std::pow(*n0 * *v1 / (*n1 * *v0), 2) : 0, n1.has() ? n0.why : n1.why);

  // Peak, time above allowable and settling from the recorded current (or motor speed),
  // over the change window [t_change, end of the run].
  if (change_in) {
    const std::vector<double>& sig = have_i ? rec.i_rms : rec.n_m;
    const double final_v = have_i ? (m.i_after.has() ? *m.i_after : NAN) : (n1.has() ? *n1 : NAN);
    double peak = -HUGE_VAL, t_peak = 0, above = 0, t_last_out = sc.t_change;
    for (std::size_t k = 0; k < rec.t.size(); ++k) {
      const double t = rec.t[k];
      if (t < sc.t_change) continue;
      if (sig[k] > peak) {
        peak = sig[k];
        t_peak = t;
      }
      if (have_i && sig[k] > I_allow && k > 0) above += t - rec.t[k - 1];
      if (std::isfinite(final_v) && std::abs(sig[k] - final_v) > kSettleBand * std::abs(final_v))
        t_last_out = t;
    }
    if (have_i) {
      m.i_peak = windowed(true, peak, "");
      m.t_i_peak = windowed(true, t_peak, "");
      m.time_above_allow = windowed(true, above, "");
    } else {
      m.i_peak = m.t_i_peak = m.time_above_allow = windowed(false, 0, why_no_i);
    }
    const double t_from = log && log->t_trigger >= 0 ? log->t_trigger : sc.t_change;
    m.t_adjust = windowed(after_in && std::isfinite(final_v),
                          std::max(t_last_out, sc.t_change_end) - t_from, why_after);
  } else {
    m.i_peak = m.t_i_peak = m.time_above_allow = windowed(false, 0, why_change);
    m.t_adjust = windowed(false, 0, why_after);
  }

  // The verdict, only for a run that did what the scheme asked.
  if (!res.completed)
    m.verdict =
        "no verdict: the run stopped at t = " + fixed(res.t_end, 3) + " s (" + res.ended_by + ")";
  else if (!rec.drive.followed)
    m.verdict =
        "no verdict: the drive did not follow its speed reference, so the change "
        "did not happen as scheduled (" +
        rec.drive.warning.substr(0, rec.drive.warning.find('\n')) + ")";
  else if (!have_i)
    m.verdict = "no verdict: no stator current with the ideal drive";
  else if (!(m.i_before.has() && m.i_after.has() && m.i_peak.has()))
    m.verdict = "no verdict: " + why_after;
  else if (m.closed_loop) {
    // The final stretch below the allowable value less the margin: from the first sample
    // after the last one at or above it.
    const double level = (1.0 - kObjectiveMarginRel) * I_allow;
    double t_from = sc.supervisor.t_arm;
    for (std::size_t k = 0; k < rec.t.size(); ++k)
      if (rec.t[k] >= sc.supervisor.t_arm && !(rec.i_rms[k] < level))
        t_from = k + 1 < rec.t.size() ? rec.t[k + 1] : o.duration;
    m.t_below_from = o.duration - t_from > 0 ? t_from : -1;
    m.objective_reached = m.t_below_from >= 0 && o.duration - t_from >= kObjectiveHoldS;
    m.t_speed_limit = log ? log->t_limit : -1;
    m.speed_limit_reached = m.t_speed_limit >= 0;
    char lim[120];
    if (m.speed_limit_reached)
      std::snprintf(lim, sizeof lim, "RUNAWAY: the speed reference ran to its limit at %.2f s",
                    m.t_speed_limit);
    else
      std::snprintf(lim, sizeof lim, "the speed reference stayed below its limit");
    char buf[400];
    if (*m.objective_reached)
      std::snprintf(buf, sizeof buf,
                    "objective reached: i_rms below the allowable %.1f A (less %.1f %%) from "
                    "%.2f s to the end; %.3f s above it, peak %.1f A, final %.1f A; %s",
                    I_allow, 100 * kObjectiveMarginRel, m.t_below_from, *m.time_above_allow,
                    *m.i_peak, *m.i_after, lim);
    else
      std::snprintf(buf, sizeof buf,
                    "objective not reached: i_rms not below the allowable %.1f A (less %.1f "
                    "%%) over the last %.1f s; %.3f s above it, peak %.1f A, final %.1f A; %s",
                    I_allow, 100 * kObjectiveMarginRel, kObjectiveHoldS, *m.time_above_allow,
                    *m.i_peak, *m.i_after, lim);
    m.verdict = buf;
  } else {
    const double rise = *m.i_peak - *m.i_before;
    m.stable = rise <= kRiseBand * *m.i_before;
    char buf[400];
    if (*m.stable)
      std::snprintf(buf, sizeof buf,
                    "stable under current feedback: i_rms never rose above its %.1f A start "
                    "(peak %.1f A); it ends at %.1f A (%s the allowable %.0f A)",
                    *m.i_before, *m.i_peak, *m.i_after, *m.i_after <= I_allow ? "below" : "above",
                    I_allow);
    else
      std::snprintf(buf, sizeof buf,
                    "unstable under current feedback: i_rms rose %.1f A above its %.1f A start "
                    "at %.2f s; a loop that reads the current as load would raise the speed "
                    "again",
                    rise, *m.i_before, *m.t_i_peak);
    m.verdict = buf;
  }

  nlohmann::json j = summaryBase(sc.name, o, run, rec);
  j["scenario"]["definition"] = toJson(sc);
  j["phases"] = nlohmann::json::array();
  for (const Phase& p : sc.phases)
    j["phases"].push_back({{"name", p.name}, {"t0_s", p.t0}, {"t1_s", std::min(p.t1, o.duration)}});
  j["allowable_current_A"] = I_allow;
  j["metrics"] = toJson(m);
  if (log) {
    j["supervisor"] = {{"t_trigger_s", log->t_trigger},
                       {"t_limit_s", log->t_limit},
                       {"n_ref_max_rpm", log->w_ref_max / kRpm},
                       {"n_target_rpm", log->w_target / kRpm},
                       {"T_load_estimate_Nm", log->T_load_est},
                       {"T_allow_Nm", log->T_allow},
                       {"scheme2_cycles", log->cycles},
                       {"v_min_m_min", log->v_min * 60},
                       {"coordinated_stage", coordinatedStageName(log->stage)}};
  }

  // Time-frequency maps of the drum angular acceleration (the paper's Figs. 21-22) and of
  // the sun angular acceleration, the signal the highest modes show in most
  // (docs/vibration.md), when the run holds at least one window of each.
  const double fs = rec.t.size() > 2 ? 1.0 / (rec.t[2] - rec.t[1]) : 0.0;
  StftOptions s8;
  s8.window_s = f.stft_window;
  s8.f_max = std::min(8000.0, 0.5 * fs);
  s8.remove_mean = true;
  StftOptions s6 = s8;
  s6.window_s = kStft600WindowS;
  s6.f_max = std::min(600.0, 0.5 * fs);
  const double span = rec.t.size() > 1 ? rec.t.back() - rec.t.front() : 0.0;
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [name, opt] : {std::pair<std::string, const StftOptions*>{"8k", &s8},
                                  std::pair<std::string, const StftOptions*>{"600", &s6}}) {
    if (span >= opt->window_s && fs > 0) continue;
    skipped[name] = "the run holds " + fixed(span, 3) + " s of rows; the map needs one " +
                    fixed(opt->window_s, 3) + " s window";
    std::cerr << "note: time-frequency map " << name
              << " skipped: " << skipped[name].get<std::string>() << "\n";
  }
  // Natural frequencies of the same model (the figures mark the uniform conditions').
  const ModalResult modes = analyzeModes(run.model);
  j["modes_Hz"] = nlohmann::json::object();
  for (std::size_t c = 0; c < modes.conditions.size(); ++c) {
    const std::string& name = modes.conditions[c].name;
    if (name != "single" && name != "double") continue;
    nlohmann::json list = nlohmann::json::array();
    for (const ModeInfo& mi : modes.modes[c])
      if (mi.kind != "rigid") list.push_back(mi.f_hz);
    j["modes_Hz"][name] = list;
  }
  // Each ridge against the natural frequencies of every meshing condition and the mesh
  // order that excites it at its time.
  const double ratio = totalRatio(run.model);
  const double z_r = run.model.planetary.z_r;
  auto ridgesJson = [&](const Stft& map, int count) {
    nlohmann::json out = nlohmann::json::array();
    for (const Ridge& r : strongestRidges(map, count, kRidgeSeparationHz)) {
      std::size_t k = 0;
      while (k + 1 < rec.t.size() && rec.t[k] < r.t) ++k;
      const double f_mesh = z_r * std::abs(rec.n_m[k]) / 60.0 / ratio;
      const RidgeMatch mt = matchRidges(modes, {r.f}, f_mesh, kModeMatchRel).front();
      out.push_back({{"t_s", r.t},
                     {"f_Hz", r.f},
                     {"amplitude_rad_s2", r.amp},
                     {"f_mesh_Hz", f_mesh},
                     {"mesh_order", mt.mesh_order},
                     {"nearest_mode_Hz", mt.f_mode},
                     {"mode_condition", mt.condition},
                     {"mode_index", mt.mode_index},
                     {"mode_relative_error", mt.relative_error}});
    }
    return out;
  };
  // The band of the highest mode over every meshing condition, widened by the match
  // tolerance: where the paper's two ridges lie.
  double f_top_lo = HUGE_VAL, f_top_hi = 0;
  for (const std::vector<ModeInfo>& ms : modes.modes) {
    f_top_lo = std::min(f_top_lo, ms.back().f_hz);
    f_top_hi = std::max(f_top_hi, ms.back().f_hz);
  }
  StftOptions s_top = s8;
  s_top.f_min = (1.0 - kTopBandMargin) * f_top_lo;
  s_top.f_max = std::min(s8.f_max, (1.0 + kTopBandMargin) * f_top_hi);
  const bool top_in = !skipped.contains("8k") && s_top.f_max > s_top.f_min;
  if (top_in) j["stft_top_modes_band_Hz"] = {s_top.f_min, s_top.f_max};
  const std::pair<const char*, const std::vector<double>*> signals[] = {{"alpha_d", &rec.alpha_d},
                                                                        {"alpha_s", &rec.alpha_s}};
  for (const auto& [sym, trace] : signals) {
    const std::string signal = std::string(sym) + "_rad_s2";
    const std::string suffix = std::string(sym) == "alpha_d" ? "" : "_" + std::string(sym);
    if (!skipped.contains("8k")) {
      Stft map8 = computeStft(*trace, fs, rec.t.front(), s8);
      map8.signal = signal;
      writeStftBinary(map8, o.out + "/stft_" + sym + "_8k.stft");
      j["stft_ridges" + suffix] = ridgesJson(map8, kRidgeCount);
    }
    if (top_in) {
      Stft top = computeStft(*trace, fs, rec.t.front(), s_top);
      top.signal = signal;
      j["stft_ridges_top_modes" + suffix] = ridgesJson(top, kRidgeCount);
    }
    if (!skipped.contains("600")) {
      Stft map6 = computeStft(*trace, fs, rec.t.front(), s6);
      map6.signal = signal;
      writeStftBinary(map6, o.out + "/stft_" + sym + "_600.stft");
    }
  }
  if (!skipped.empty()) j["stft_skipped"] = skipped;
  writeSummary(j, o);
  if (o.figures) runFigureScript("figures.py", o.out + " --stft-scale db");
  if (metrics_out) *metrics_out = m;
  return j;
}

}  // namespace shearer
