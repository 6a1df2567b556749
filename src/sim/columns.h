// The signals a run records: the standard columns of timeseries.csv and the optional
// signals a caller may keep in memory without writing them (README.md, "Output columns").
#pragma once

#include <vector>

#include "sim/recorder.h"
#include "system/drive_train.h"

namespace shearer {

/// The accelerations of the row being written, when the run has them from its operator-form
/// right-hand side: the acceleration columns then need the state realized to Velocity only,
/// not to Acceleration (which costs a second force evaluation and Simbody's articulated-body
/// pass at every row).
class RowAccelerations {
 public:
  /// Holds udot (rad/s^2, `nu` entries in the order of the State's u) for the row in hand.
  void hold(const double* udot, int nu) {
    udot_.assign(udot, udot + nu);
    held_ = true;
  }
  /// Ends the row: the next reads go to the State.
  void release() { held_ = false; }
  /// The angular acceleration of the Pin `body` at `s`, rad/s^2: the held value, or the
  /// State's own (realized to Acceleration; std::logic_error when it is not).
  double of(const SimTK::MobilizedBody& body, const SimTK::State& s) const;

 private:
  std::vector<double> udot_;
  bool held_ = false;
};

/// The standard columns of timeseries.csv (names symbol_unit, documented in README.md):
/// speeds in r/min, torques in N m, mesh forces in N, currents in A, flux in Wb, haul speed
/// in m/min, chip depth in mm, drum acceleration in rad/s^2. The train (and `acc`, which
/// may be null: accelerations from the State) must outlive them.
std::vector<Column> standardColumns(const DriveTrain& train, const RowAccelerations* acc = nullptr);

/// Signals that are not CSV columns but may be kept as in-memory traces by name:
/// "alpha_s_rad_s2", the sun's angular acceleration, rad/s^2 (the signal the highest modes
/// show in most, docs/vibration.md). Each needs the state realized to Acceleration, or the
/// row's accelerations held in `acc`.
std::vector<Column> optionalColumns(const DriveTrain& train, const RowAccelerations* acc = nullptr);

}  // namespace shearer
