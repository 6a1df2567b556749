// What every scenario executable shares: the common flags, model loading, the standard
// output columns, the run with its CSV, and summary.json.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/model.h"
#include "sim/recorder.h"
#include "sim/simulation.h"
#include "system/drive_train.h"

namespace shearer {

/// Flags every scenario takes.
struct CommonOptions {
  std::string model_path;                 ///< --model FILE
  std::string out;                        ///< --out DIR
  double duration = 1.0;                  ///< --duration, s
  unsigned long long seed = 1;            ///< --seed
  double output_rate = 20000;             ///< --output-rate, Hz
  double step = 1e-5;                     ///< --step, s (fixed integrator step)
  std::string integrator = "rk3";         ///< --integrator rk3|rkm|rk2
  std::string start = "steady";           ///< --start steady|rest
  std::string mesh_form = "generalized";  ///< --mesh-form generalized|spatial
  std::string drive = "model";            ///< --drive model|ideal
  bool progress = true;                   ///< --no-progress turns it off
  bool figures = true;                    ///< --no-figures turns them off
};

/// Registers the common flags on `app`, with defaults for scenario `name`.
void addCommonFlags(CLI::App& app, CommonOptions& o, const std::string& name,
                    double default_duration);

/// A loaded model, its built drive train and an initialized state.
struct ScenarioRun {
  Model model;
  std::unique_ptr<DriveTrain> train;
  SimTK::State state;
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
  std::vector<double> t;        ///< every output row's time, s
  std::vector<double> alpha_d;  ///< drum angular acceleration at every row, rad/s^2
  std::vector<double> i_rms;    ///< filtered RMS current at every row, A (NaN: ideal drive)
  std::vector<double> n_ref;    ///< motor speed reference at every row, r/min
  std::vector<double> n_m;      ///< motor speed at every row, r/min
  /// Statistics of column `name` over window `window` (throws if either is unknown).
  const ColumnStats& at(const std::string& window, const std::string& name) const;
};
RecordedRun runAndRecord(ScenarioRun& run, const CommonOptions& o, double stats_from,
                         const std::vector<StatsWindow>& windows = {});

/// summary.json skeleton: software version, model, scenario flags, how the run ended.
nlohmann::json summaryBase(const std::string& scenario, const CommonOptions& o,
                           const ScenarioRun& run, const RecordedRun& rec);
/// Writes the resolved model next to the results (model_resolved.urdf).
void writeResolvedModel(const ScenarioRun& run, const CommonOptions& o);
/// Writes `j` to o.out/summary.json.
void writeSummary(const nlohmann::json& j, const CommonOptions& o);

}  // namespace shearer
