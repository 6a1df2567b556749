// Diagnostics of a time-domain run (docs/diagnostics.md): the order spectrum and order map
// of a signal resampled at the angle of a chosen shaft, and the stator-current signature
// around the supply frequency with its sidebands at the planetary stage's characteristic
// frequencies. They work on the traces a run kept in memory (src/sim/run.h).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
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
  /// Tooth faults whose orders and sidebands are reported (docs/diagnostics.md, "Tooth
  /// faults"); empty: the model's own (PlanetaryParams::faults). A healthy run compared with
  /// a faulted one lists the faulted model's here.
  std::vector<ToothFaultParams> faults;
};

/// The order of a tooth fault's signature and where it is looked for.
struct FaultSignature {
  std::string name;  ///< "planet_tooth", "sun_tooth" or "ring_tooth"
  FaultGear gear = FaultGear::Planet;
  double order = 0;  ///< cycles per carrier (drum) revolution, faultOrder (model/gear_geometry.h)
};

/// One signature per faulted gear of `faults` (two faults on planet teeth share one), in the
/// order sun, planet, ring.
std::vector<FaultSignature> faultSignatures(const PlanetaryParams& planetary,
                                            const std::vector<ToothFaultParams>& faults);

/// Harmonics of a fault order looked for, k = 1 .. floor(2 z_r / order) (at least 1): up to
/// twice the mesh order z_r. A fault on one tooth changes the mesh stiffness once per fault
/// cycle, so its lines are the harmonics of its order (the mesh order is one of them for a
/// planet tooth, 25 x 67/25), the strongest where the train amplifies them, not necessarily
/// the first (docs/diagnostics.md, "Tooth faults").
int faultHarmonics(const PlanetaryParams& planetary, double order);

/// The largest amplitude of `amp` (at bin orders `order`, ascending, spacing d_order) within
/// one bin of `target` (cycles/rev), and its order: a line between two bins is read from the
/// nearer of them, with the window's scalloping loss. Empty optional when `target` lies
/// outside the spectrum.
struct OrderPeak {
  double order = 0;      ///< bin order, cycles/rev
  double amplitude = 0;  ///< in the signal's unit
};
std::optional<OrderPeak> peakNearOrder(const std::vector<double>& order,
                                       const std::vector<double>& amp, double d_order,
                                       double target);

/// The columns the diagnostics need in memory (for runAndRecord's traces); empty when none
/// is asked for.
std::vector<std::string> runDiagnosticsTraces(const RunDiagnosticsOptions& options);

/// Throws std::invalid_argument naming the option when `options` cannot be computed: an
/// unknown shaft, too few samples per revolution, a frame or band that is not positive. (A
/// signal that is not a column is refused by runAndRecord before the run starts.)
void validateRunDiagnostics(const RunDiagnosticsOptions& options);

/// Why the diagnostics `options` cannot be computed from a run of `model` written at
/// `output_rate_hz` rows per second, in which the motor runs at most `max_speed_factor` times
/// its operating speed (1 for a steady cut; 1 + the rise for a scheme); "" when they can. An
/// order spectrum up to order samples_per_rev / 2 of a shaft turning at f_rev rev/s needs rows
/// at no less than samples_per_rev * f_rev Hz (below that its top orders are aliased), and the
/// current signature's band up to f_s + half band needs rows at more than twice that, with the
/// stator frequency f_s = p n_m / 60 (slip neglected: it lowers f_s). Checked before the run,
/// so that a diagnostic the rows cannot carry is refused instead of computed wrong.
std::string runDiagnosticsProblem(const RunDiagnosticsOptions& options, const Model& model,
                                  double output_rate_hz, double max_speed_factor);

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
