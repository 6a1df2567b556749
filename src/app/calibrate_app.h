// calibrate: fits named model parameters to measured steady drum torques (docs/rig.md,
// "Calibration"): DIR/calibrated.urdf, DIR/fit.csv, DIR/parameters.csv, DIR/curve.csv,
// DIR/summary.json and DIR/fit.png. Its options and its program.
#pragma once

#include <string>
#include <vector>

#include "app/option.h"
#include "runtime/data_path.h"

namespace shearer {

/// The options of calibrate.
struct CalibrateOptions {
  static constexpr const char* kName = "calibrate";  ///< the executable
  /// The first line of --help.
  static constexpr const char* kTitle =
      "calibrate: fits model parameters to measured steady drum torques";
  std::string model_path = dataFile("models/shearer.urdf");  ///< --model
  std::string data_path;                                     ///< --data: the measured torques (CSV)
  std::vector<std::string> names;                            ///< --fit: the parameters fitted
  std::string law;                        ///< --law goktan|evans|power ("": the model's)
  double confidence = 0.95;               ///< --confidence level of the intervals, -
  std::string out = "results/calibrate";  ///< --out
  bool figures = true;                    ///< --no-figures: no fit.png
};

/// Declares calibrate's options.
void declare(OptionVisitor& v, CalibrateOptions& o);
/// Checks calibrate's options once all are known (nothing to check).
void checkOptions(const CalibrateOptions& o);

/// The calibrate executable once its options are parsed: the fit, its files and report.
/// Returns the exit code (kExitStopped when the fit did not converge).
int calibrateProgram(const CalibrateOptions& o);

}  // namespace shearer
