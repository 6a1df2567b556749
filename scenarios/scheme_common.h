// Running a speed-change scheme (scheme1, scheme2, coordinated, closed_loop) and reporting
// it: the metrics of the paper's comparison, the verdict, time-frequency maps and figures.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "scenario/scenario.h"
#include "scenario_common.h"

namespace shearer {

/// Flags shared by the scheme executables.
struct SchemeFlags {
  double rise_pct = 10;   ///< --rise: motor speed rise, % of the operating speed
  double t_change = 1.0;  ///< --t-change: start of the scheme, s
  double ramp_s = 1.0;    ///< --ramp-time: duration of each ramp, s
  double haul_low = 0;    ///< --haul-low: scheme 2 haul speed, m/min (0: 2/3 of the operating one)
  double I_allow = 0;     ///< --allowable-current: A (0: the motor's rated current)
  double stft_window = 0.02;  ///< --stft-window: s, 0-8000 Hz map
};

/// Registers the scheme flags.
void addSchemeFlags(CLI::App& app, SchemeFlags& f);

/// The figures of the paper's comparison, from one scheme run.
struct SchemeMetrics {
  double t_adjust = 0;               ///< adjusting time from the scheme's start, s
  double i_before = 0;               ///< steady filtered RMS current before the change, A
  double i_after = 0;                ///< steady filtered RMS current after the change, A
  double i_peak = 0;                 ///< highest filtered RMS current from the change on, A
  double t_i_peak = 0;               ///< its time, s
  double I_allow = 0;                ///< allowable current, A
  double time_above_allow = 0;       ///< time with i_rms above I_allow after the scheme's start, s
  double M_before = 0, M_after = 0;  ///< cutting torque M_d, N m
  double Tcd_before = 0, Tcd_after = 0;          ///< drum shaft torque mean, N m
  double Tcd_rms_before = 0, Tcd_rms_after = 0;  ///< its fluctuation (RMS about the mean), N m
  double F_before = 0, F_after = 0;              ///< sun-planet 1 mesh force mean, N
  double F_rms_before = 0, F_rms_after = 0;      ///< its fluctuation, N
  double load_ratio_predicted = 0;               ///< Goktan: (w0 v1 / (w1 v0))^2
  double n_m_before = 0, n_m_after = 0;          ///< motor speed mean, r/min
  double n_d_before = 0, n_d_after = 0;          ///< drum speed mean, r/min
  /// Open loop (scheduled scheme): the current never rose above its start value.
  bool stable = false;
  /// A supervisor reacted to the current (closed loop): the verdict below is the control
  /// objective's, not `stable`.
  bool closed_loop = false;
  /// Closed loop: i_rms stays below (1 - kObjectiveMarginRel) I_allow from t_below_from to the
  /// end, and that final stretch lasts at least kObjectiveHoldS.
  bool objective_reached = false;
  double t_below_from = -1;          ///< closed loop: start of that final stretch, s (-1: none)
  bool speed_limit_reached = false;  ///< closed loop: the speed reference ran to its limit
  double t_speed_limit = -1;         ///< its time, s (-1: never)
  std::string verdict;               ///< one sentence
};

/// Closed-loop objective: i_rms counts as below the allowable value when it is below it by
/// this fraction. The filtered current's steady DTC ripple is about 0.1 % RMS (0.3 A peak
/// at 190 A, 0.16 %): below the margin means below with the ripple's peaks included.
constexpr double kObjectiveMarginRel = 0.003;
/// Closed-loop objective: the current must stay below for at least this final stretch of the
/// run, s. It is longer than one pick interval (0.67 s at 30 r/min), over which the chip depth
/// and so the load follow any change of speed or haul: a current still drifting up shows.
constexpr double kObjectiveHoldS = 1.0;

/// Builds the scenario from the loaded model.
using ScenarioFactory = std::function<Scenario(const DriveTrain&, double I_allow)>;

/// Runs one scheme: prepares the model, attaches the scenario, runs with progress, writes
/// timeseries.csv, the STFT maps, summary.json and (unless --no-figures) the figures.
/// Returns the summary (also written) and fills *metrics.
nlohmann::json runScheme(const CommonOptions& o, const SchemeFlags& f,
                         const ScenarioFactory& factory, SchemeMetrics* metrics = nullptr);

/// Prints a metrics block for one scheme.
void printMetrics(const std::string& title, const SchemeMetrics& m);

/// The metrics as JSON with units in the keys.
nlohmann::json toJson(const SchemeMetrics& m);

/// Runs /usr/bin/python3 viz/<script> with `args`; returns its exit code (prints a note
/// when matplotlib is missing).
int runFigureScript(const std::string& script, const std::string& args);

}  // namespace shearer
