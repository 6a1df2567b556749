// sweep: one scenario over a grid of flag values, one simulation per core, one row per run in
// a results table; resumable, and sliceable into shards for a cluster scheduler. Its options
// and its program.
//
//   sweep --scenario steady_cut --grid drum-speed=27,30,33 --grid haul-speed=3,4 --out S
//   sweep --scenario scheme1 --grid seed=1,2,3 --out S -- --duration 3
//   sweep --scenario steady_cut --grid ... --shard 2/4 --out S2     (the 2nd of 4 slices)
//   sweep merge --out S S1 S2 S3 S4                                 (joins the shard tables)
//
// Each run is the scenario executable (next to this one) as a child process, with
// --out S/runs/run_NNNN, --no-progress and --no-figures where its --help offers them, the
// arguments after "--", and one --NAME VALUE per grid axis. Before any run starts, every
// run's command line is checked by the scenario's own parser (--check-flags), so a grid value
// the scenario refuses stops the sweep at once with exit 2, naming the flag and the value; a
// run refused later (a combination only the run can see) is recorded and the sweep goes on.
// A run's record (its summary.json's metrics, or the mean and RMS fluctuation of every
// column when the scenario has no metrics) is appended to S/runs.jsonl as soon as it ends,
// and S/results.csv is rewritten from all records in run order. A sweep started again on
// the same folder skips the runs recorded there.
#pragma once

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "app/option.h"

namespace shearer {

/// The options of `sweep merge`.
struct SweepMergeOptions {
  std::string out;                  ///< --out: folder of the joined table
  std::vector<std::string> shards;  ///< the shard folders
};

/// The options of sweep.
struct SweepOptions {
  static constexpr const char* kName = "sweep";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "sweep: a scenario over a grid of flag values, one run per core";
  std::string scenario;           ///< --scenario: the executable run
  std::vector<std::string> grid;  ///< --grid NAME=V1,V2,...: the axes
  std::string out;                ///< --out: the sweep folder
  /// --jobs: runs at a time (default: the number of cores).
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string shard = "1/1";      ///< --shard K/N
  std::vector<std::string> args;  ///< the arguments after "--", for every run
  SweepMergeOptions merge;        ///< the subcommand merge
};

/// Declares sweep's options.
void declare(OptionVisitor& v, SweepOptions& o);
/// Declares the options of `sweep merge`.
void declare(OptionVisitor& v, SweepMergeOptions& o);
/// Checks sweep's options once all are known (nothing to check at parse time).
void checkOptions(const SweepOptions& o);
/// Checks the options of `sweep merge` once all are known (nothing to check at parse time).
void checkOptions(const SweepMergeOptions& o);

/// The sweep executable once its options are parsed: the grid checked, then run. Returns
/// the exit code (kExitStopped when a run did not complete or the sweep was interrupted).
int sweepProgram(const SweepOptions& o);
/// `sweep merge` once its options are parsed: the shard tables joined. Returns the exit code
/// (kExitStopped with runs missing).
int sweepMergeProgram(const SweepMergeOptions& o);

}  // namespace shearer
