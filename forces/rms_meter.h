// The drive's measured current signal (docs/theory.md section 6): RMS of the a-phase current over a
// sliding window of one period of the estimated stator frequency, then a second-order low-pass.
#pragma once

#include <vector>

namespace shearer {

/// Settings of the RMS meter. SI units.
struct RmsMeterParams {
  double T_sample = 0;           ///< sample period, s, > 0
  double f_min = 5;              ///< lowest frequency with a one-period window, Hz, > 0
  double T_window_fixed = 0.02;  ///< window used when the frequency estimate is unusable, s
  double f_filter = 20;          ///< corner of the low-pass (both poles), Hz, > 0

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
};

/// Sliding-window RMS followed by a critically damped second-order low-pass.
///
/// Window: with samples x_k every T_sample and frequency estimate f (Hz), the window holds the
/// last N = round(1 / (f T_sample)) samples, N <= N_max = ceil(1 / (f_min T_sample)); when f is
/// below f_min or not finite, N = round(T_window_fixed / T_sample). Before N samples have been
/// taken the window holds all samples so far.
///   r_k = sqrt( (1/N) sum_{n = k-N+1..k} x_n^2 )
/// Filter: two equal real poles at w_f = 2 pi f_filter (critically damped, unit DC gain, no
/// overshoot; -6 dB at f_filter, -3 dB at 0.64 f_filter), as two cascaded first-order
/// sections each exact for a sample-held input:
///   y1 += a (r - y1),  y2 += a (y1 - y2),  a = 1 - exp(-w_f T_sample);   output y2.
/// Continuous equivalent: step response 1 - (1 + w_f t) e^{-w_f t}, time constant
/// 1 / w_f = 7.96 ms per pole at 20 Hz.
/// For a sinusoid of amplitude A the output settles to A / sqrt(2).
///
/// The meter is a value type (it lives in a Simbody discrete state variable): copying it
/// copies the whole history.
class RmsMeter {
 public:
  RmsMeter() = default;
  /// Validates `params` and sizes the ring buffer for f_min.
  explicit RmsMeter(const RmsMeterParams& params);

  /// Adds sample x (A) taken with the frequency estimate f_est (Hz; sign ignored).
  void addSample(double x, double f_est);
  /// Fills the history with x(t) = amplitude cos(w t_n + phase_now), t_n = -n T_sample for
  /// the samples before "now" (the last one at t = 0), and sets the filter to the settled
  /// output amplitude / sqrt(2): a meter that has run on that sinusoid forever.
  void preload(double amplitude, double f, double phase_now);
  /// Clears the history and the filter.
  void reset();

  /// Windowed RMS r of the last sample, A.
  double getWindowRms() const { return window_rms_; }
  /// Filtered RMS y2, A: the measured signal.
  double getFilteredRms() const { return y2_; }
  /// Window length N used for the last sample.
  int getWindowLength() const { return window_length_; }
  /// Capacity N_max of the window.
  int getMaxWindowLength() const { return max_window_; }
  const RmsMeterParams& getParams() const { return params_; }

 private:
  int windowFor(double f_est) const;

  RmsMeterParams params_;
  int max_window_ = 0;
  // Ring of running sums of squares S_k = sum_{n <= k} x_n^2, N_max + 1 entries, so a window
  // sum is S_k - S_(k-N) for any N <= N_max.
  std::vector<double> cumulative_;
  long count_ = 0;    // samples taken
  double total_ = 0;  // S of the last sample
  double a_ = 0;      // filter coefficient
  double y1_ = 0, y2_ = 0;
  double window_rms_ = 0;
  int window_length_ = 0;
};

}  // namespace shearer
