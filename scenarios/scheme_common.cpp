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

nlohmann::json toJson(const SchemeMetrics& m) {
  nlohmann::json j = {{"adjusting_time_s", m.t_adjust},
                      {"i_rms_before_A", m.i_before},
                      {"i_rms_after_A", m.i_after},
                      {"i_rms_peak_A", m.i_peak},
                      {"i_rms_peak_time_s", m.t_i_peak},
                      {"i_rms_peak_over_allowable", m.I_allow > 0 ? m.i_peak / m.I_allow : 0.0},
                      {"allowable_current_A", m.I_allow},
                      {"time_above_allowable_s", m.time_above_allow},
                      {"M_d_before_Nm", m.M_before},
                      {"M_d_after_Nm", m.M_after},
                      {"T_cd_before_Nm", m.Tcd_before},
                      {"T_cd_after_Nm", m.Tcd_after},
                      {"T_cd_rms_fluct_before_Nm", m.Tcd_rms_before},
                      {"T_cd_rms_fluct_after_Nm", m.Tcd_rms_after},
                      {"F_sp1_before_N", m.F_before},
                      {"F_sp1_after_N", m.F_after},
                      {"F_sp1_rms_fluct_before_N", m.F_rms_before},
                      {"F_sp1_rms_fluct_after_N", m.F_rms_after},
                      {"load_ratio", m.M_before > 0 ? m.M_after / m.M_before : 0.0},
                      {"load_ratio_goktan", m.load_ratio_predicted},
                      {"n_m_before_rpm", m.n_m_before},
                      {"n_m_after_rpm", m.n_m_after},
                      {"n_d_before_rpm", m.n_d_before},
                      {"n_d_after_rpm", m.n_d_after}};
  if (m.closed_loop)
    j["closed_loop_verdict"] = {{"objective_reached", m.objective_reached},
                                {"below_allowable_from_s", m.t_below_from},
                                {"margin_rel", kObjectiveMarginRel},
                                {"hold_s", kObjectiveHoldS},
                                {"time_above_allowable_s", m.time_above_allow},
                                {"i_rms_peak_A", m.i_peak},
                                {"i_rms_final_A", m.i_after},
                                {"n_m_final_rpm", m.n_m_after},
                                {"speed_limit_reached", m.speed_limit_reached},
                                {"t_speed_limit_s", m.t_speed_limit}};
  else
    j["stable_under_current_feedback"] = m.stable;
  j["verdict"] = m.verdict;
  return j;
}

void printMetrics(const std::string& title, const SchemeMetrics& m) {
  std::printf("%s\n", title.c_str());
  std::printf("  adjusting time            %8.3f s\n", m.t_adjust);
  std::printf("  i_rms before / after      %8.1f / %.1f A\n", m.i_before, m.i_after);
  std::printf("  i_rms peak (from change)  %8.1f A at %.3f s (%.1f %% of allowable %.0f A)\n",
              m.i_peak, m.t_i_peak, m.I_allow > 0 ? 100 * m.i_peak / m.I_allow : 0.0, m.I_allow);
  std::printf("  drum load M_d before/after %7.1f / %.1f kN m (ratio %.3f, Goktan %.3f)\n",
              m.M_before / 1e3, m.M_after / 1e3, m.M_after / m.M_before, m.load_ratio_predicted);
  std::printf("  mesh force F_sp1 mean     %8.1f / %.1f kN, RMS fluct %.2f / %.2f kN\n",
              m.F_before / 1e3, m.F_after / 1e3, m.F_rms_before / 1e3, m.F_rms_after / 1e3);
  std::printf("  motor / drum speed        %8.1f / %.2f r/min before, %.1f / %.2f r/min after\n",
              m.n_m_before, m.n_d_before, m.n_m_after, m.n_d_after);
  if (m.closed_loop) std::printf("  time above allowable      %8.3f s\n", m.time_above_allow);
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
  writeResolvedModel(run, o);
  run.allowable_A = I_allow;
  run.phase_at = [&sc](double t) {
    for (const Phase& p : sc.phases)
      if (t >= p.t0 && t < p.t1) return p.name;
    return std::string();
  };
  const double t_after0 = std::max(sc.t_change_end + 0.5, o.duration - 1.0);
  std::vector<StatsWindow> windows = {{"before", sc.t_settle, sc.t_change},
                                      {"after", t_after0, o.duration}};
  std::cout << sc.name << ": " << sc.description << " (model " << run.model.name << ", "
            << o.duration << " s)\n";
  RecordedRun rec = runAndRecord(run, o, sc.t_settle, windows);

  SchemeMetrics m;
  m.I_allow = I_allow;
  const bool have_i = run.train->inductionMotor() != nullptr;
  m.i_before = have_i ? rec.at("before", "i_rms_A").mean : 0;
  m.i_after = have_i ? rec.at("after", "i_rms_A").mean : 0;
  m.M_before = rec.at("before", "M_d_Nm").mean;
  m.M_after = rec.at("after", "M_d_Nm").mean;
  m.Tcd_before = rec.at("before", "T_cd_Nm").mean;
  m.Tcd_after = rec.at("after", "T_cd_Nm").mean;
  m.Tcd_rms_before = rec.at("before", "T_cd_Nm").rms_fluct;
  m.Tcd_rms_after = rec.at("after", "T_cd_Nm").rms_fluct;
  m.F_before = rec.at("before", "F_sp1_N").mean;
  m.F_after = rec.at("after", "F_sp1_N").mean;
  m.F_rms_before = rec.at("before", "F_sp1_N").rms_fluct;
  m.F_rms_after = rec.at("after", "F_sp1_N").rms_fluct;
  const double n0 = rec.at("before", "n_m_rpm").mean, n1 = rec.at("after", "n_m_rpm").mean;
  m.n_m_before = n0;
  m.n_m_after = n1;
  m.n_d_before = rec.at("before", "n_d_rpm").mean;
  m.n_d_after = rec.at("after", "n_d_rpm").mean;
  const double v0 = rec.at("before", "v_q_m_min").mean, v1 = rec.at("after", "v_q_m_min").mean;
  m.load_ratio_predicted = std::pow(n0 * v1 / (n1 * v0), 2);
  // Peak, time above allowable and settling from the recorded current (or motor speed).
  const std::vector<double>& sig = have_i ? rec.i_rms : rec.n_m;
  const double final_v = have_i ? m.i_after : n1;
  double t_last_out = sc.t_change;
  for (std::size_t k = 0; k < rec.t.size(); ++k) {
    const double t = rec.t[k];
    if (t < sc.t_change) continue;
    if (have_i && sig[k] > m.i_peak) {
      m.i_peak = sig[k];
      m.t_i_peak = t;
    }
    if (have_i && sig[k] > I_allow && k > 0) m.time_above_allow += t - rec.t[k - 1];
    if (std::abs(sig[k] - final_v) > kSettleBand * std::abs(final_v)) t_last_out = t;
  }
  m.t_adjust = std::max(t_last_out, sc.t_change_end) - sc.t_change;
  if (log && log->t_trigger >= 0)
    m.t_adjust = std::max(t_last_out, sc.t_change_end) - log->t_trigger;
  const double rise = m.i_peak - m.i_before;
  m.stable = have_i && rise <= kRiseBand * m.i_before;
  m.closed_loop = sc.supervisor.kind != Supervisor::None;
  if (m.closed_loop && have_i) {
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
  }
  char buf[400];
  if (!have_i)
    std::snprintf(buf, sizeof buf, "no stator current with the ideal drive: no verdict");
  else if (m.closed_loop) {
    char lim[120];
    if (m.speed_limit_reached)
      std::snprintf(lim, sizeof lim, "RUNAWAY: the speed reference ran to its limit at %.2f s",
                    m.t_speed_limit);
    else
      std::snprintf(lim, sizeof lim, "the speed reference stayed below its limit");
    if (m.objective_reached)
      std::snprintf(buf, sizeof buf,
                    "objective reached: i_rms below the allowable %.1f A (less %.1f %%) from "
                    "%.2f s to the end; %.3f s above it, peak %.1f A, final %.1f A; %s",
                    I_allow, 100 * kObjectiveMarginRel, m.t_below_from, m.time_above_allow,
                    m.i_peak, m.i_after, lim);
    else
      std::snprintf(buf, sizeof buf,
                    "objective not reached: i_rms not below the allowable %.1f A (less %.1f "
                    "%%) over the last %.1f s; %.3f s above it, peak %.1f A, final %.1f A; %s",
                    I_allow, 100 * kObjectiveMarginRel, kObjectiveHoldS, m.time_above_allow,
                    m.i_peak, m.i_after, lim);
  } else if (m.stable)
    std::snprintf(buf, sizeof buf,
                  "stable under current feedback: i_rms never rose above its %.1f A start "
                  "(peak %.1f A); it ends at %.1f A (%s the allowable %.0f A)",
                  m.i_before, m.i_peak, m.i_after, m.i_after <= I_allow ? "below" : "above",
                  I_allow);
  else
    std::snprintf(buf, sizeof buf,
                  "unstable under current feedback: i_rms rose %.1f A above its %.1f A start "
                  "at %.2f s; a loop that reads the current as load would raise the speed "
                  "again",
                  rise, m.i_before, m.t_i_peak);
  m.verdict = buf;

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

  // Time-frequency maps of the drum angular acceleration (the paper's Figs. 21-22).
  if (rec.t.size() > 16) {
    const double fs = 1.0 / (rec.t[2] - rec.t[1]);
    StftOptions s8;
    s8.window_s = f.stft_window;
    s8.f_max = std::min(8000.0, 0.5 * fs);
    s8.remove_mean = true;
    Stft map8 = computeStft(rec.alpha_d, fs, rec.t.front(), s8);
    map8.signal = "alpha_d_rad_s2";
    writeStftBinary(map8, o.out + "/stft_alpha_d_8k.stft");
    StftOptions s6 = s8;
    s6.window_s = 0.2;
    s6.f_max = std::min(600.0, 0.5 * fs);
    Stft map6 = computeStft(rec.alpha_d, fs, rec.t.front(), s6);
    map6.signal = "alpha_d_rad_s2";
    writeStftBinary(map6, o.out + "/stft_alpha_d_600.stft");
    // Each ridge against the natural frequencies of every meshing condition (modal
    // analysis of the same model) and the mesh order that excites it at its time.
    const ModalResult modes = analyzeModes(run.model);
    const double ratio = totalRatio(run.model);
    const double z_r = run.model.planetary.z_r;
    for (const Ridge& r : strongestRidges(map8, 8, 100.0)) {
      std::size_t k = 0;
      while (k + 1 < rec.t.size() && rec.t[k] < r.t) ++k;
      const double f_mesh = z_r * std::abs(rec.n_m[k]) / 60.0 / ratio;
      const RidgeMatch mt = matchRidges(modes, {r.f}, f_mesh, kModeMatchRel).front();
      j["stft_ridges"].push_back({{"t_s", r.t},
                                  {"f_Hz", r.f},
                                  {"amplitude_rad_s2", r.amp},
                                  {"f_mesh_Hz", f_mesh},
                                  {"mesh_order", mt.mesh_order},
                                  {"nearest_mode_Hz", mt.f_mode},
                                  {"mode_condition", mt.condition},
                                  {"mode_index", mt.mode_index},
                                  {"mode_relative_error", mt.relative_error}});
    }
  }
  writeSummary(j, o);
  if (o.figures) runFigureScript("figures.py", o.out + " --stft-scale db");
  if (metrics_out) *metrics_out = m;
  return j;
}

}  // namespace shearer
