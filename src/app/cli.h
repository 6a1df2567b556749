// The command line of every executable: the number validators, the nearest-flag suggestion
// for a mistyped flag, parsing, and the exit-code contract (README.md, "Exit codes"). The
// options themselves are declared in app/option.h.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/run.h"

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

/// A flag an executable does not offer, and why (refuseNotOffered()).
struct NotOffered {
  std::string flag;  ///< "--drive"
  std::string why;   ///< the reason, printed after "<name>: --drive is not offered: "
};
/// Whether argv holds a flag of `refused` ("--drive" or "--drive=..."): then prints
/// "<name>: <flag> is not offered: <why>" and returns true (the caller exits
/// kExitBadInput), instead of the nearest flag CLI11 would suggest.
bool refuseNotOffered(const std::string& name, int argc, char** argv,
                      const std::vector<NotOffered>& refused);

/// The hidden flag every parseOrExplain() executable takes: check the flags, run nothing.
constexpr const char* kCheckFlagsFlag = "--check-flags";

/// The exit code of a recorded run: kExitCompleted, or kExitStopped when it ended early.
int exitCodeOf(const RecordedRun& rec);

}  // namespace shearer
