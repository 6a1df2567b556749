// Running a speed-change scheme (scheme1, scheme2, coordinated, closed_loop) and reporting
// it: the run, summary.json with the metrics and verdict of src/analysis/scheme_metrics.h,
// the time-frequency maps and the figures.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/scheme_metrics.h"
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
  /// --orders (over the run from the end of the start-up), --current-signature (over the
  /// "after" window, where the supply frequency is steady), and their settings.
  RunDiagnosticsOptions diagnostics;
};

/// Registers the scheme flags.
void addSchemeFlags(CLI::App& app, SchemeFlags& f);

/// Builds the scenario from the loaded model.
using ScenarioFactory = std::function<Scenario(const DriveTrain&, double I_allow)>;

/// Runs one scheme: prepares the model, attaches the scenario, runs with progress, writes
/// timeseries.csv, the STFT maps, summary.json and (unless --no-figures) the figures.
/// Returns the summary (also written) and fills *metrics. Throws InputError before
/// simulating when --duration does not reach the scheme's start. A run that stopped early
/// gets no verdict (summary.json "metrics" holds only what its windows allow).
nlohmann::json runScheme(const CommonOptions& o, const SchemeFlags& f,
                         const ScenarioFactory& factory, SchemeMetrics* metrics = nullptr);

/// scheme1: makeScheme1 from the flags, run by runScheme.
nlohmann::json runScheme1(const CommonOptions& o, const SchemeFlags& f,
                          SchemeMetrics* metrics = nullptr);
/// scheme2: makeScheme2 from the flags (--haul-low 0: 2/3 of the operating haul speed), run
/// by runScheme.
nlohmann::json runScheme2(const CommonOptions& o, const SchemeFlags& f,
                          SchemeMetrics* metrics = nullptr);

/// Flags of the coordinated executable besides the scheme flags.
struct CoordinatedFlags {
  double rate_rpm_s = 0;  ///< --rate: speed-reference rate, r/min/s (0: scheme 1's)
};
/// Registers the coordinated flags.
void addCoordinatedFlags(CLI::App& app, CoordinatedFlags& c);
/// coordinated: makeCoordinated from the flags, run by runScheme.
nlohmann::json runCoordinated(const CommonOptions& o, const SchemeFlags& f,
                              const CoordinatedFlags& c, SchemeMetrics* metrics = nullptr);

/// Flags of the closed_loop executable besides the scheme flags, and a law given in code.
struct ClosedLoopFlags {
  std::string scheme = "1";   ///< --scheme: 1 (naive scheme 1), 2 (scheme 2), c (coordinated)
  double rate_rpm_s = 200;    ///< --rate: scheme 1's speed-reference rate, r/min/s
  double t_harden = 1.0;      ///< --t-harden: time the seam hardens, s
  double sigma_soft_MPa = 0;  ///< --sigma-soft: soft seam tensile strength, MPa (0: model's)
  double sigma_hard_MPa = 0;  ///< --sigma-hard: hard seam tensile strength, MPa (0: model's)
  /// A supervisory law that replaces --scheme (Supervisor::Custom; summary.json
  /// "closed_loop" "scheme" is "custom"); null: --scheme decides.
  SupervisorLawFunction custom_law;
  double custom_period = 1e-3;  ///< period of custom_law, s
};
/// Registers the closed_loop flags.
void addClosedLoopFlags(CLI::App& app, ClosedLoopFlags& c);
/// closed_loop: the seam hardens at --t-harden and the supervisor reacts; a completed run's
/// summary gets the "closed_loop" block (speed the load requires, highest speed reached,
/// objective, runaway) and is written again.
nlohmann::json runClosedLoop(const CommonOptions& o, const SchemeFlags& f, const ClosedLoopFlags& c,
                             SchemeMetrics* metrics = nullptr);

/// Prints a metrics block for one scheme.
void printMetrics(const std::string& title, const SchemeMetrics& m);

/// What became of the figures of a run (summary.json "figures").
struct FigureOutcome {
  bool asked = false;  ///< figures were asked for (no --no-figures)
  bool made = false;   ///< the figure script ran and exited with status 0
  std::string script;  ///< viz/<script>
  std::string reason;  ///< why they were not made, "" when made or not asked for
};
/// {"asked", "made", "script", "reason"} (script and reason null when there are none).
nlohmann::json toJson(const FigureOutcome& f);

/// Runs /usr/bin/python3 viz/<script> with the argument vector `args`, without a shell (a
/// path in `args` may hold any character and is passed as it is; put "--" before the paths,
/// so that the script's argparse reads none as an option), its output passed through,
/// and waits for it. When the figures are not made (/usr/bin/python3 cannot start or lacks
/// matplotlib, the script fails or is killed) the failure is noted by noteOutputFailure():
/// the executable then exits kExitInternal after a completed run (README.md, "Exit codes").
FigureOutcome runFigureScript(const std::string& script, const std::vector<std::string>& args);

}  // namespace shearer
