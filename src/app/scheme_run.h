// The runs in time and what their executables and Python functions report: steady_cut, the
// speed-change schemes (scheme1, scheme2, coordinated, closed_loop) with summary.json, the
// metrics and verdict of src/analysis/scheme_metrics.h, the time-frequency maps and the
// figures; and what each executable does once its options are parsed (*Program()).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/scheme_metrics.h"
#include "app/run_options.h"
#include "scenario/scenario.h"

namespace shearer {

/// The observers of the run with options `o`: its RunExtension's (the video and snapshot),
/// none without one. `tag` tells one of several runs of an executable apart (RunExtension).
/// Pass to runAndRecord().
std::vector<RunObserverFactory> scenarioObservers(const CommonOptions& o,
                                                  const std::string& tag = "");

/// steady_cut: the model at its operating point for --duration, with its statistics after
/// min(--settle, duration / 2), the diagnostics asked for and the operating point; writes
/// and returns summary.json.
nlohmann::json runSteadyCut(const CommonOptions& o, const SteadyCutFlags& f);

/// Builds the scenario from the loaded model.
using ScenarioFactory = std::function<Scenario(const DriveTrain&, double I_allow)>;

/// Runs one scheme: prepares the model, attaches the scenario, runs with progress, writes
/// timeseries.csv, the STFT maps, summary.json and (unless --no-figures) the figures.
/// Returns the summary (also written) and fills *metrics. Throws InputError before
/// simulating when --duration does not reach the scheme's start. A run that stopped early
/// gets no verdict (summary.json "metrics" holds only what its windows allow). `tag` names
/// the run among several of one executable (scenarioObservers()).
nlohmann::json runScheme(const CommonOptions& o, const SchemeFlags& f,
                         const ScenarioFactory& factory, SchemeMetrics* metrics = nullptr,
                         const std::string& tag = "");

/// scheme1: makeScheme1 from the options, run by runScheme.
nlohmann::json runScheme1(const CommonOptions& o, const SchemeFlags& f,
                          SchemeMetrics* metrics = nullptr, const std::string& tag = "");
/// scheme2: makeScheme2 from the options (--haul-low 0: 2/3 of the operating haul speed), run
/// by runScheme.
nlohmann::json runScheme2(const CommonOptions& o, const SchemeFlags& f,
                          SchemeMetrics* metrics = nullptr, const std::string& tag = "");
/// coordinated: makeCoordinated from the options, run by runScheme.
nlohmann::json runCoordinated(const CommonOptions& o, const SchemeFlags& f,
                              const CoordinatedFlags& c, SchemeMetrics* metrics = nullptr,
                              const std::string& tag = "");
/// closed_loop: the seam hardens at --t-harden and the supervisor reacts; a completed run's
/// summary gets the "closed_loop" block (speed the load requires, highest speed reached,
/// objective, runaway) and is written again.
nlohmann::json runClosedLoop(const CommonOptions& o, const SchemeFlags& f, const ClosedLoopFlags& c,
                             SchemeMetrics* metrics = nullptr);

/// The steady_cut executable once its options are parsed: the run into its locked output
/// folder and the printed statistics. Returns the exit code (README.md, "Exit codes").
int steadyCutProgram(const SteadyCutOptions& o);
/// The scheme1 executable once its options are parsed: the run and its printed metrics.
int scheme1Program(const Scheme1Options& o);
/// The scheme2 executable once its options are parsed: the run and its printed metrics.
int scheme2Program(const Scheme2Options& o);
/// The coordinated executable once its options are parsed: the run and its printed metrics.
int coordinatedProgram(const CoordinatedOptions& o);
/// The closed_loop executable once its options are parsed: the run, its metrics and the
/// speeds the load required and the supervisor reached.
int closedLoopProgram(const ClosedLoopOptions& o);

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
