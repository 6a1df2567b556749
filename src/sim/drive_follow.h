// Whether the drive did what it was asked: the motor speed against its reference after each
// speed ramp and at the end of the run, and the torque the inverter could not deliver.
// Streaming: one add() per controller sample (every T_s of a DTC drive, every step
// otherwise), read from the simulation and not from the output rows, so the check does not
// depend on the output rate; its memory is one window of samples however long the run.
#pragma once

#include <deque>
#include <limits>
#include <string>
#include <vector>

namespace shearer {

/// Thresholds of the drive-follow check.
struct DriveFollowParams {
  /// A speed lag |n_ref - n_m| above this fraction of n_ref at a check is "did not follow".
  /// The speed loop settles a 1 s ramp to well under 0.1 % within 0.3 s (about 10 Hz
  /// bandwidth), so 1 % is a failure, not ripple.
  double lag_margin_rel = 0.01;
  /// A check averages n_ref and n_m over this window ending at the check time, s (it spans
  /// several mesh and torque-ripple periods).
  double window_s = 0.05;
  /// The estimated torque below its reference by more than this many torque half-bands
  /// means the hysteresis controller has lost the torque: the inverter has no voltage left.
  double torque_deficit_bands = 2.0;
  /// ... and only when it lasts at least this long, s (a reference step or the start-up
  /// draws a deficit for a few ms without any voltage shortage).
  double deficit_min_s = 0.02;
  /// The torque checks start at this time, s: a start from rest magnetizes the machine and
  /// runs at the torque limit first.
  double t_from = 0;
};

/// One comparison of the motor speed with its reference.
struct SpeedCheck {
  double t_s = 0;        ///< end of the averaging window, s
  std::string what;      ///< "end of the speed ramp at 2 s", "end of the run"
  double n_ref_rpm = 0;  ///< mean speed reference over the window, r/min
  double n_m_rpm = 0;    ///< mean motor speed over the window, r/min
  double lag_rel = 0;    ///< (n_ref - n_m) / n_ref, -
  bool ok = true;        ///< |lag_rel| <= lag_margin_rel
};

/// What the check found over the run.
struct DriveFollowReport {
  std::vector<SpeedCheck> checks;  ///< the checks whose window lay inside the run
  /// Time the torque stayed below its reference by more than the deficit threshold, in
  /// episodes of at least deficit_min_s, s.
  double torque_deficit_s = 0;
  double t_first_deficit = -1;       ///< start of the first such episode, s (-1: none)
  double torque_deficit_max_Nm = 0;  ///< largest deficit T_ref - T_est seen, N m
  double torque_limit_s = 0;         ///< time the speed loop's torque reference sat at T_max, s
  /// The run had a speed reference. A grid (direct-on-line) supply has none: its speed
  /// follows the load, so no speed check applies and `checks` stays empty.
  bool has_reference = false;
  bool followed = true;  ///< every check ok and no deficit episode
  /// One line per problem, with the figures ("" when the drive followed).
  std::string warning;
};

/// Accumulates the drive-follow check over the controller samples of a run.
class DriveFollowMonitor {
 public:
  /// `ramp_ends`: times (s) at which the speed reference has finished a ramp and the speed
  /// should have caught up (the scenario's ramp ends plus its settling time).
  /// `d_T`: the DTC torque half-band, N m, and `T_max` its torque-reference limit, N m
  /// (both NaN when the drive is not a DTC inverter: the torque checks are off).
  DriveFollowMonitor(std::vector<double> ramp_ends, double d_T, double T_max,
                     DriveFollowParams params = {});

  /// One controller sample: time (s), speed reference (r/min, NaN without one: a grid supply)
  /// and motor speed (r/min), the torque reference and the torque estimate of the DTC
  /// (N m, NaN without one).
  void add(double t, double n_ref_rpm, double n_m_rpm, double T_ref, double T_est);

  /// The report for a run that ended at t_end (s); `completed` adds the end-of-run check.
  DriveFollowReport finish(double t_end, bool completed) const;

 private:
  struct Window {
    double t0 = 0, t1 = 0;
    std::string what;
    double sum_ref = 0, sum_m = 0;
    long n = 0;
  };
  DriveFollowParams p_;
  double d_T_, T_max_;
  std::vector<Window> windows_;
  struct Row {
    double t, n_ref, n_m;
  };
  // The end-of-run window: the rows of the last window_s.
  std::deque<Row> tail_;
  double last_t_ = std::numeric_limits<double>::quiet_NaN();
  double deficit_start_ = -1, deficit_total_ = 0, first_deficit_ = -1, deficit_max_ = 0;
  double limit_total_ = 0;
  bool has_reference_ = false;
};

}  // namespace shearer
