// What every scenario executable shares: the common flags, model loading, the standard
// output columns, the run with its CSV, and summary.json.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/drive_follow.h"
#include "model/model.h"
#include "sim/recorder.h"
#include "sim/simulation.h"
#include "system/drive_train.h"
#ifdef SHEARER_HAVE_VIZ
#include "viz/video.h"
#endif

namespace shearer {

/// The exit codes of every executable (README.md, "Exit codes"). One contract, applied by
/// parseOrExplain(), guardedMain() and exitCodeOf().
enum ExitCode : int {
  kExitCompleted = 0,  ///< the run completed (or --help)
  kExitBadInput = 2,   ///< bad flag or model: nothing was simulated
  kExitStopped = 3,    ///< the run stopped early (guard, signal, failed integration)
  kExitInternal = 4,   ///< an internal error (a bug, or a file that cannot be written)
};

/// Bad input found after the flags were parsed (a combination of values, a duration too
/// short for what the scenario computes). guardedMain() maps it to kExitBadInput.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs a scenario's body and maps what escapes it to the exit-code contract: ModelError,
/// InputError, std::invalid_argument and CLI errors are bad input (kExitBadInput); any other
/// exception is an internal error (kExitInternal, "<name>: internal error: ..."). The
/// body's own return value passes through.
int guardedMain(const std::string& name, const std::function<int()>& body);

/// Flags every scenario takes.
struct CommonOptions {
  std::string scenario;                     ///< the executable's name (summary.json)
  std::string model_path;                   ///< --model FILE
  std::string out;                          ///< --out DIR
  double duration = 1.0;                    ///< --duration, s
  unsigned long long seed = 1;              ///< --seed
  double output_rate = 20000;               ///< --output-rate, Hz
  double step = IntegratorSettings{}.step;  ///< --step, s (fixed integrator step, 20 us)
  std::string integrator = IntegratorSettings{}.method;  ///< --integrator rk3|rk4|rkm|rk2
  std::string start = "steady";                          ///< --start steady|rest
  std::string mesh_form = "generalized";                 ///< --mesh-form generalized|spatial
  std::string drive = "model";                           ///< --drive model|ideal
  bool progress = true;                                  ///< --no-progress turns it off
  bool figures = true;                                   ///< --no-figures turns them off
  /// --overspeed, r/min: motor speed that stops the run (0: 1.3 x the larger of the
  /// operating speed and the speed reference, see src/sim/guards.h).
  double overspeed_rpm = 0;
  /// --drum-speed, r/min: replaces the model's operating drum speed (the motor speed is this
  /// times the total ratio); 0 keeps the model's.
  double drum_speed_rpm = 0;
  /// --haul-speed, m/min: replaces the model's operating haul speed; 0 keeps the model's.
  double haul_speed_m_min = 0;
#ifdef SHEARER_HAVE_VIZ
  /// --video FILE, --video-fps, --video-size, --video-slowdown, --video-start/-end, the
  /// view and parts, --snapshot FILE.png and --snapshot-time (viz/video_flags.h).
  viz::VideoOptions video;
#endif
};

/// Registers the common flags on `app`, with defaults for scenario `name`. Every value is
/// range-checked as it is parsed, and the combination once parsing is complete (an output
/// period not shorter than the step, --out not an existing file): the check is the app's
/// parse-complete callback, so a scenario must not set its own.
void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration);

/// A CLI11 validator that accepts finite numbers only (CLI::Range lets "nan" through and
/// calls "abc" out of range). Put it before a Range check: ->check(finiteNumber()).
CLI::Validator finiteNumber();
/// A CLI11 validator for a whole number >= 0 (an unsigned option would wrap "-1").
CLI::Validator wholeNumber();

/// The option of `app` nearest to `arg` by edit distance ("--duraton" -> "--duration"), with
/// its dashes; "" when no option is close (more than a third of the name would change).
std::string suggestFlag(const CLI::App& app, const std::string& arg);
/// The message for arguments `extras` that `app` did not expect: "unknown flag --duraton;
/// did you mean --duration?" for a flag, "unexpected argument 'x'" for a stray value.
std::string unknownFlagMessage(const CLI::App& app, const std::vector<std::string>& extras);

/// Parses the command line like CLI11_PARSE, and explains an unknown flag with the nearest
/// valid one. Returns -1 when the scenario should run, else the exit code to return from
/// main (kExitCompleted after --help, kExitBadInput for any bad flag). In main:
/// if (int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
int parseOrExplain(CLI::App& app, int argc, char** argv);

/// A loaded model, its built drive train and an initialized state.
struct ScenarioRun {
  Model model;
  std::unique_ptr<DriveTrain> train;
  SimTK::State state;
  /// The scenario phase at a simulated time (s), shown in the video overlay; may be empty.
  std::function<std::string(double)> phase_at;
  /// Allowable RMS current drawn against i_rms in the video, A (NaN: the rated current).
  double allowable_A = std::numeric_limits<double>::quiet_NaN();
};

/// Loads the model (printing its warnings), builds the train, calls `attach` (to add a
/// scenario's event handlers before any state exists), and sets the start state.
ScenarioRun prepareRun(const CommonOptions& o, const std::function<void(DriveTrain&)>& attach = {});

/// The standard columns of timeseries.csv (names symbol_unit, documented in README.md).
std::vector<Column> standardColumns(const DriveTrain& train);

/// A named time window over which every column's statistics are collected.
struct StatsWindow {
  std::string name;
  double t0 = 0, t1 = 0;  ///< s
};

/// What a run recorded besides the CSV: statistics of every column over t >= stats_from
/// and over each window, and in-memory copies of a few signals for the analyses.
struct RecordedRun {
  RunResult result;
  std::vector<std::string> names;
  std::vector<ColumnStats> stats;                      ///< over t >= stats_from
  std::vector<std::vector<ColumnStats>> window_stats;  ///< [window][column]
  std::vector<StatsWindow> windows;
  std::string csv_path;
  std::vector<double> t;        ///< every output row's time, s (with keep_traces)
  std::vector<double> alpha_d;  ///< drum angular acceleration at every row, rad/s^2
  std::vector<double> i_rms;    ///< filtered RMS current at every row, A (NaN: ideal drive)
  std::vector<double> n_ref;    ///< motor speed reference at every row, r/min
  std::vector<double> n_m;      ///< motor speed at every row, r/min
  /// The video's cost and files (summary.json "video"), null when none was made.
  nlohmann::json video;
  /// Whether the drive followed its speed reference (summary.json "drive").
  DriveFollowReport drive;
  /// Statistics of column `name` over window `window` (throws if either is unknown).
  const ColumnStats& at(const std::string& window, const std::string& name) const;
};
/// Runs `run` to o.duration, streaming timeseries.csv, with the statistics over
/// t >= stats_from and over `windows`. With `keep_traces` the run also keeps the time, drum
/// acceleration, i_rms, speed reference and motor speed of every row in memory (the scheme
/// metrics and time-frequency maps need them: 40 bytes per row, 0.8 MB per simulated second
/// at 20 kHz); without, memory stays flat however long the run. summary.json is written
/// first as {"run": {"completed": false, "ended_by": "running"}} (a killed run leaves that);
/// the scenario replaces it at the end (writeSummary). `ramp_ends` (s): times at which the
/// speed should have caught up with a ramped reference, checked by the drive-follow check
/// (src/analysis/drive_follow.h) together with the end of the run; its warning is printed.
RecordedRun runAndRecord(ScenarioRun& run, const CommonOptions& o, double stats_from,
                         const std::vector<StatsWindow>& windows = {}, bool keep_traces = true,
                         const std::vector<double>& ramp_ends = {});

/// The exit code of a recorded run: kExitCompleted, or kExitStopped when it ended early.
int exitCodeOf(const RecordedRun& rec);

/// summary.json skeleton: software version, model, scenario flags, how the run ended.
nlohmann::json summaryBase(const std::string& scenario, const CommonOptions& o,
                           const ScenarioRun& run, const RecordedRun& rec);
/// Writes the resolved model next to the results (model_resolved.urdf).
void writeResolvedModel(const ScenarioRun& run, const CommonOptions& o);
/// Writes `j` to o.out/summary.json atomically (a temporary file, then a rename): a reader
/// sees the old summary or the new one, never half of one.
void writeSummary(const nlohmann::json& j, const CommonOptions& o);

}  // namespace shearer
