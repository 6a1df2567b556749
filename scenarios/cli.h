// The command line of every scenario executable: the common flags and their validators,
// the nearest-flag suggestion for a mistyped flag, and the exit-code contract (README.md,
// "Exit codes").
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/run_diagnostics.h"
#include "sim/run.h"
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

/// Flags every scenario takes: the run's options (src/sim/run.h; --model FILE, --out DIR,
/// --duration s, --seed, --output-rate Hz, --step s, --integrator rk3|rk4|rkm|rk2, --start
/// steady|rest, --mesh-form generalized|spatial, --drive model|ideal, --rhs operator|realize,
/// --no-progress, --overspeed r/min, --drum-speed r/min, --haul-speed m/min) and what only
/// an executable does with them.
struct CommonOptions : RunOptions {
  bool figures = true;  ///< --no-figures turns them off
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

/// Registers the diagnostics flags of a time-domain run (--orders, --order-signal,
/// --order-samples, --order-frame, --current-signature; src/analysis/run_diagnostics.h).
void addDiagnosticsFlags(CLI::App& app, RunDiagnosticsOptions& d);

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

/// The exit code of a recorded run: kExitCompleted, or kExitStopped when it ended early.
int exitCodeOf(const RecordedRun& rec);

}  // namespace shearer
