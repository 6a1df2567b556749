// The signals a run records: the standard columns of timeseries.csv and the optional
// signals a caller may keep in memory without writing them (README.md, "Output columns").
#pragma once

#include <vector>

#include "sim/recorder.h"
#include "system/drive_train.h"

namespace shearer {

/// The standard columns of timeseries.csv (names symbol_unit, documented in README.md):
/// speeds in r/min, torques in N m, mesh forces in N, currents in A, flux in Wb, haul speed
/// in m/min, chip depth in mm, drum acceleration in rad/s^2. The train must outlive them.
std::vector<Column> standardColumns(const DriveTrain& train);

/// Signals that are not CSV columns but may be kept as in-memory traces by name:
/// "alpha_s_rad_s2", the sun's angular acceleration, rad/s^2 (the signal the highest modes
/// show in most, docs/vibration.md). Each needs the state realized to Acceleration.
std::vector<Column> optionalColumns(const DriveTrain& train);

}  // namespace shearer
