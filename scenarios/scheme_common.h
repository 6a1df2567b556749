// Running a speed-change scheme (scheme1, scheme2, coordinated, closed_loop) and reporting
// it: the metrics of the paper's comparison, the verdict, time-frequency maps and figures.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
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

/// A figure of a scheme run that is only defined when its time window lies inside the run:
/// `value` when it does, otherwise `why` says what is missing ("the run ends at 2.0 s; this
/// window needs 2.7 s").
struct WindowedValue {
  std::optional<double> value;
  std::string why;
  bool has() const { return value.has_value(); }
  double operator*() const { return *value; }
  /// The value; throws std::bad_optional_access when the window was not inside the run, so
  /// no computation can take a missing figure for a number.
  operator double() const { return value.value(); }
};

/// The figures of the paper's comparison, from one scheme run. Windows: "before" is
/// [t_settle, t_change], "change" is [t_change, end of the run] and needs the run to reach
/// the end of the change plus its settling time, "after" is the last second (or what is
/// left after the settling time) and needs at least kMinAfterWindowS of it.
struct SchemeMetrics {
  WindowedValue t_adjust;               ///< adjusting time from the scheme's start, s
  WindowedValue i_before;               ///< steady filtered RMS current before the change, A
  WindowedValue i_after;                ///< steady filtered RMS current after the change, A
  WindowedValue i_peak;                 ///< highest filtered RMS current from the change on, A
  WindowedValue t_i_peak;               ///< its time, s
  double I_allow = 0;                   ///< allowable current, A
  WindowedValue time_above_allow;       ///< time with i_rms above I_allow from the change on, s
  WindowedValue M_before, M_after;      ///< cutting torque M_d, N m
  WindowedValue Tcd_before, Tcd_after;  ///< drum shaft torque mean, N m
  WindowedValue Tcd_rms_before, Tcd_rms_after;  ///< its fluctuation (RMS about the mean), N m
  WindowedValue F_before, F_after;              ///< sun-planet 1 mesh force mean, N
  WindowedValue F_rms_before, F_rms_after;      ///< its fluctuation, N
  WindowedValue load_ratio;                     ///< M_after / M_before, -
  WindowedValue load_ratio_predicted;           ///< Goktan: (w0 v1 / (w1 v0))^2, -
  WindowedValue n_m_before, n_m_after;          ///< motor speed mean, r/min
  WindowedValue n_d_before, n_d_after;          ///< drum speed mean, r/min
  /// Open loop (scheduled scheme): the current never rose above its start value; absent when
  /// there is no verdict, and for a closed-loop run.
  std::optional<bool> stable;
  /// A supervisor reacted to the current (closed loop): the verdict is the control
  /// objective's, not `stable`.
  bool closed_loop = false;
  /// Closed loop: i_rms stays below (1 - kObjectiveMarginRel) I_allow from t_below_from to the
  /// end, and that final stretch lasts at least kObjectiveHoldS; absent when there is no
  /// verdict.
  std::optional<bool> objective_reached;
  double t_below_from = -1;          ///< closed loop: start of that final stretch, s (-1: none)
  bool speed_limit_reached = false;  ///< closed loop: the speed reference ran to its limit
  double t_speed_limit = -1;         ///< its time, s (-1: never)
  std::string verdict;               ///< one sentence (also when there is no verdict: it says why)
};

/// Closed-loop objective: i_rms counts as below the allowable value when it is below it by
/// this fraction. The filtered current's steady DTC ripple is about 0.1 % RMS (0.3 A peak
/// at 190 A, 0.16 %): below the margin means below with the ripple's peaks included.
constexpr double kObjectiveMarginRel = 0.003;
/// Closed-loop objective: the current must stay below for at least this final stretch of the
/// run, s. It is longer than one pick interval (0.67 s at 30 r/min), over which the chip depth
/// and so the load follow any change of speed or haul: a current still drifting up shows.
constexpr double kObjectiveHoldS = 1.0;

/// The settling time after the end of a scheme's change before its "after" window, s.
constexpr double kAfterSettleS = 0.5;
/// The shortest "after" window a steady figure is taken over, s (ten 50 Hz periods, four
/// time constants of the 20 Hz current filter).
constexpr double kMinAfterWindowS = 0.2;

/// The shortest --duration (s) at which every metric of scenario `sc` is defined.
double minimumSchemeDuration(const Scenario& sc);

/// Builds the scenario from the loaded model.
using ScenarioFactory = std::function<Scenario(const DriveTrain&, double I_allow)>;

/// Runs one scheme: prepares the model, attaches the scenario, runs with progress, writes
/// timeseries.csv, the STFT maps, summary.json and (unless --no-figures) the figures.
/// Returns the summary (also written) and fills *metrics. Throws InputError before
/// simulating when --duration does not reach the scheme's start. A run that stopped early
/// gets no verdict (summary.json "metrics" holds only what its windows allow).
nlohmann::json runScheme(const CommonOptions& o, const SchemeFlags& f,
                         const ScenarioFactory& factory, SchemeMetrics* metrics = nullptr);

/// A metric as text with `digits` decimals after multiplying by `scale`; "n/a (why)", or
/// just "n/a" without `with_reason`, when its window is not inside the run.
std::string formatMetric(const WindowedValue& w, int digits, double scale = 1.0,
                         bool with_reason = true);

/// Prints a metrics block for one scheme.
void printMetrics(const std::string& title, const SchemeMetrics& m);

/// The metrics as JSON with units in the keys; a value whose window is not inside the run
/// is null, and "missing" maps its key to the reason.
nlohmann::json toJson(const SchemeMetrics& m);

/// Runs /usr/bin/python3 viz/<script> with `args`; returns its exit code (prints a note
/// when matplotlib is missing).
int runFigureScript(const std::string& script, const std::string& args);

}  // namespace shearer
