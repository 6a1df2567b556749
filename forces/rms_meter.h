// The drive's measured current signal (docs/theory.md section 6): RMS of the a-phase current
// over a sliding window of one period of the estimated stator frequency, then a second-order
// Butterworth low-pass.
#pragma once

#include <vector>

namespace shearer {

/// Settings of the RMS meter. SI units.
struct RmsMeterParams {
  double T_sample = 0;           ///< sample period, s, > 0
  double f_min = 5;              ///< lowest frequency with a one-period window, Hz, > 0
  double T_window_fixed = 0.02;  ///< window used when the frequency estimate is unusable, s
  double f_filter = 20;          ///< -3 dB point of the Butterworth low-pass, Hz, > 0

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
};

/// Second-order Butterworth low-pass with unit DC gain, discretized exactly for a
/// sample-held input (zero-order hold).
///
/// Continuous filter, input r, output y, w_n = 2 pi f_c (rad/s), zeta = 1 / sqrt(2):
///   y'' + 2 zeta w_n y' + w_n^2 y = w_n^2 r,   |H(j w)| = 1 / sqrt(1 + (w / w_n)^4),
/// so the gain is 1 at DC and 1 / sqrt(2) (-3 dB) at f_c. Step response, with
/// w_d = w_n sqrt(1 - zeta^2):
///   y(t) = 1 - e^{-zeta w_n t} (cos(w_d t) + zeta / sqrt(1 - zeta^2) sin(w_d t)),
/// overshoot e^{-pi zeta / sqrt(1 - zeta^2)} = e^{-pi} = 4.3 %, peak at t = pi / w_d
/// (35.4 ms at 20 Hz).
/// Discrete form: state x = (y, y'), x_{k+1} = Phi x_k + Gamma r_k with r_k held over one
/// period T, Phi = e^{A T} for A = [0 1; -w_n^2 -2 zeta w_n] in closed form (s = sin(w_d T),
/// c = cos(w_d T), sigma = zeta w_n):
///   Phi = e^{-sigma T} [c + sigma s / w_d,  s / w_d;  -w_n^2 s / w_d,  c - sigma s / w_d],
///   Gamma = (Phi - I) A^{-1} (0, w_n^2)^T = (1 - Phi_11, -Phi_21)^T.
/// At the sample instants the output equals the continuous filter's response to the
/// sample-held input exactly (to round-off).
class ButterworthLowPass {
 public:
  ButterworthLowPass() = default;
  /// f_c: -3 dB point, Hz, > 0; T: sample period, s, > 0 (checked by the caller).
  ButterworthLowPass(double f_c, double T);

  /// Advances one period with input r held over it; returns the output y at the period's end.
  double step(double r);
  /// Sets the settled state of a constant input r: y = r, y' = 0.
  void settle(double r) {
    y_ = r;
    yd_ = 0;
  }
  /// Output y.
  double getOutput() const { return y_; }

 private:
  double phi11_ = 1, phi12_ = 0, phi21_ = 0, phi22_ = 1;
  double gamma1_ = 0, gamma2_ = 0;
  double y_ = 0, yd_ = 0;
};

/// Sliding-window RMS followed by the second-order Butterworth low-pass.
///
/// Window: with samples x_k every T_sample and frequency estimate f (Hz), the window holds the
/// last N = round(1 / (f T_sample)) samples, N <= N_max = ceil(1 / (f_min T_sample)); when f is
/// below f_min or not finite, N = round(T_window_fixed / T_sample). Before N samples have been
/// taken the window holds all samples so far.
///   r_k = sqrt( (1/N) sum_{n = k-N+1..k} x_n^2 )
/// Filter: ButterworthLowPass with f_c = f_filter at T_sample, r_k held over the period after
/// sample k; the output after sample k is the filter's output at the end of that period.
/// At 20 Hz: -3 dB at 20 Hz, step overshoot 4.3 % at 35.4 ms, envelope time constant
/// 1 / (zeta w_n) = 11.3 ms.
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
  /// Filtered RMS y, A: the measured signal.
  double getFilteredRms() const { return filter_.getOutput(); }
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
  ButterworthLowPass filter_;
  double window_rms_ = 0;
  int window_length_ = 0;
};

}  // namespace shearer
