// Diagnostics of a time-domain run (docs/diagnostics.md): the order spectrum and order map
// of a signal resampled at the angle of a chosen shaft, and the stator-current signature
// around the supply frequency with its sidebands at the planetary stage's characteristic
// frequencies. They work on the traces a run kept in memory (src/sim/run.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/model.h"
#include "sim/run.h"

namespace shearer {

/// What the diagnostics of a run compute.
struct RunDiagnosticsOptions {
  /// Shaft whose angle the order tracking follows: "" (none), "drum" (the carrier and the
  /// drum, from n_d_rpm) or "motor" (from n_m_rpm).
  std::string order_shaft;
  /// Signal resampled at that angle: a column of timeseries.csv.
  std::string order_signal = "alpha_d_rad_s2";
  /// Samples per revolution of the resampled signal: orders up to half of it are analysed.
  int samples_per_rev = 512;
  /// Revolutions per frame of the order map (its order resolution is 1 / frame_revs).
  double frame_revs = 1;
  /// The stator-current signature of i_a_A.
  bool current = false;
  /// Half width of the analysed current band around the supply line, Hz.
  double current_half_band_hz = 60;
};

/// The columns the diagnostics need in memory (for runAndRecord's traces); empty when none
/// is asked for.
std::vector<std::string> runDiagnosticsTraces(const RunDiagnosticsOptions& options);

/// Throws std::invalid_argument naming the option when `options` cannot be computed: an
/// unknown shaft, too few samples per revolution, a frame or band that is not positive. (A
/// signal that is not a column is refused by runAndRecord before the run starts.)
void validateRunDiagnostics(const RunDiagnosticsOptions& options);

/// Computes the diagnostics over the rows with t >= t_from (s) and writes them next to the
/// run's results: DIR/order_spectrum.csv (order, amplitude in the signal's unit),
/// DIR/order_map.csv (frame time s, shaft speed rev/s, order, amplitude) and
/// DIR/current_spectrum.csv (f_Hz, amp_A, dB). Returns their summary for summary.json: the
/// strongest orders and the reference orders of the stage, the supply line and the sidebands
/// (with no number for a sideband outside the band). A part that cannot be computed from
/// what the run recorded (under one revolution, under one current window) is reported with
/// its reason and no numbers.
nlohmann::json writeRunDiagnostics(const RecordedRun& rec, const Model& model,
                                   const RunDiagnosticsOptions& options, const std::string& out_dir,
                                   double t_from);

}  // namespace shearer
