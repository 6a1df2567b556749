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
/// body's own return value passes through, except that kExitCompleted becomes kExitInternal
/// when an output asked for could not be made (noteOutputFailure()).
int guardedMain(const std::string& name, const std::function<int()>& body);

/// The common flags, one bit each: an executable registers only the flags it honours
/// (addCommonFlags()), so that every flag its --help lists changes its results or is
/// documented as leaving them alone (tests/contract/).
enum CommonFlag : unsigned {
  kFlagModel = 1u << 0,       ///< --model FILE
  kFlagOut = 1u << 1,         ///< --out DIR
  kFlagDuration = 1u << 2,    ///< --duration s
  kFlagSeed = 1u << 3,        ///< --seed N
  kFlagOutputRate = 1u << 4,  ///< --output-rate Hz
  kFlagStep = 1u << 5,        ///< --step s
  kFlagIntegrator = 1u << 6,  ///< --integrator rk3|rk4|rkm|rk2
  kFlagStart = 1u << 7,       ///< --start steady|rest
  kFlagMeshForm = 1u << 8,    ///< --mesh-form generalized|spatial
  kFlagDrive = 1u << 9,       ///< --drive model|ideal
  kFlagRhs = 1u << 10,        ///< --rhs operator|realize
  kFlagProgress = 1u << 11,   ///< --no-progress
  kFlagOverspeed = 1u << 12,  ///< --overspeed r/min
  kFlagDrumSpeed = 1u << 13,  ///< --drum-speed r/min
  kFlagHaulSpeed = 1u << 14,  ///< --haul-speed m/min
  kFlagFigures = 1u << 15,    ///< --no-figures
  kFlagVideo = 1u << 16,      ///< --video, --snapshot and their settings (viz/video_flags.h)
};
/// The flags of a time-domain run of the drive train that draws no figures (steady_cut).
constexpr unsigned kRunFlags = kFlagModel | kFlagOut | kFlagDuration | kFlagSeed | kFlagOutputRate |
                               kFlagStep | kFlagIntegrator | kFlagStart | kFlagMeshForm |
                               kFlagDrive | kFlagRhs | kFlagProgress | kFlagOverspeed |
                               kFlagDrumSpeed | kFlagHaulSpeed | kFlagVideo;
/// The flags of a time-domain run that draws figures (the scheme executables, compare).
constexpr unsigned kRunFlagsWithFigures = kRunFlags | kFlagFigures;
/// The flags of modal, which solves eigenproblems and has no run in time: the model, the
/// output folder, the mesh-force form (of the finite-difference stiffness), the operating drum
/// speed of the Campbell diagram and the figure.
constexpr unsigned kModalFlags =
    kFlagModel | kFlagOut | kFlagMeshForm | kFlagDrumSpeed | kFlagFigures;
/// The common flags executable `name` honours: kRunFlags for steady_cut, kModalFlags for
/// modal, kRunFlagsWithFigures for any other name (the scheme executables, compare,
/// fault_study).
unsigned commonFlagsOf(const std::string& name);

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

/// Registers the common flags of `flags` (CommonFlag bits) on `app`, with defaults for
/// scenario `name`. Every value is range-checked as it is parsed, and the combination once
/// parsing is complete (an output period not shorter than the step, --out not an existing
/// file, the folder of a --video or --snapshot file existing): the check is the app's
/// parse-complete callback, so a scenario must not set its own.
void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration, unsigned flags);
/// addCommonFlags() with the flags executable `name` honours (commonFlagsOf(name)).
void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration);

/// Removes the named flags ("--haul-low") from `app` where registered: for an executable that
/// takes a shared flag group (addSchemeFlags) but not every flag of it.
void removeFlags(CLI::App& app, const std::vector<std::string>& flags);

/// Registers the diagnostics flags of a time-domain run (--orders, --order-signal,
/// --order-samples, --order-frame, --current-signature; src/analysis/run_diagnostics.h).
void addDiagnosticsFlags(CLI::App& app, RunDiagnosticsOptions& d);

/// A CLI11 validator that accepts finite decimal numbers only: an optional sign, digits with
/// an optional point, an optional exponent ("-1.5", "2e-5"). CLI::Range lets "nan" through,
/// calls "abc" out of range, and CLI11 reads "0x10" as 16. Put it before a Range check:
/// ->check(finiteNumber()).
CLI::Validator finiteNumber();
/// A CLI11 validator for a whole number >= 0 (an unsigned option would wrap "-1"), in
/// decimal digits; leading zeros are dropped (CLI11 would read "010" as octal 8).
CLI::Validator wholeNumber();
/// Whether `text` is a decimal number as finiteNumber() accepts it (finite or not).
bool isDecimalNumber(const std::string& text);
/// Adds the decimal-number check to every numeric option of `app` and its subcommands
/// (floating point: finiteNumber()'s form; integers: decimal digits with an optional sign,
/// leading zeros dropped). parseOrExplain() applies it before parsing.
void requireDecimalNumbers(CLI::App& app);

/// Records that an output the command line asked for (a video, a snapshot) could not be
/// made; `what` names it and says why. guardedMain() then turns a completed run's exit
/// code into kExitInternal (README.md, "Exit codes"), and prints each note.
void noteOutputFailure(const std::string& what);
/// The notes of noteOutputFailure() so far, in order.
const std::vector<std::string>& outputFailures();

/// The option of `app` nearest to `arg` by edit distance ("--duraton" -> "--duration"), with
/// its dashes; "" when no option is close (more than a third of the name would change).
std::string suggestFlag(const CLI::App& app, const std::string& arg);
/// The message for arguments `extras` that `app` did not expect: "unknown flag --duraton;
/// did you mean --duration?" for a flag, "unexpected argument 'x'" for a stray value.
std::string unknownFlagMessage(const CLI::App& app, const std::vector<std::string>& extras);

/// Parses the command line like CLI11_PARSE (numbers in decimal only, requireDecimalNumbers()),
/// and explains an unknown flag with the nearest valid one. Returns -1 when the scenario
/// should run, else the exit code to return from main (kExitCompleted after --help,
/// kExitBadInput for any bad flag). The hidden flag kCheckFlagsFlag parses and checks the
/// command line and exits kExitCompleted without running anything (sweep checks its whole
/// grid so). In main:
/// if (int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
int parseOrExplain(CLI::App& app, int argc, char** argv);

/// The hidden flag every parseOrExplain() executable takes: check the flags, run nothing.
constexpr const char* kCheckFlagsFlag = "--check-flags";

/// The exit code of a recorded run: kExitCompleted, or kExitStopped when it ended early.
int exitCodeOf(const RecordedRun& rec);

}  // namespace shearer
