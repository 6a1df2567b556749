// Computed order tracking (docs/diagnostics.md): a signal sampled in time is resampled at
// constant steps of shaft angle, so that a component locked to the shaft (a mesh order, a
// planet's rotation) is a fixed number of cycles per revolution however the speed changes;
// its spectrum against order and its order map (an STFT in angle). No Simbody here.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace shearer {

/// A signal resampled at constant shaft angle steps, by resampleAtAngle().
struct AngleResampled {
  /// Samples at the angle grid, in the signal's units.
  std::vector<double> x;
  /// Angle of each sample from the first, rev: rev[j] = j / samples_per_rev (always
  /// ascending, also for a shaft turning backwards).
  std::vector<double> rev;
  /// Time of each sample, s: when the shaft reached that angle.
  std::vector<double> t;
  /// Samples per revolution, 1/rev (the angle-domain "sample rate").
  int samples_per_rev = 0;
};

/// Resamples x(t_i) at constant angle steps of 2 pi / samples_per_rev rad of the shaft
/// angle theta(t_i) (rad). The angle counts from the first sample, phi = |theta - theta_0|,
/// so a shaft turning either way is tracked; theta must be strictly monotonic. Between two
/// input samples the time of a grid angle (theta^-1) and the signal are interpolated
/// linearly in angle. The grid runs from phi = 0 to the last whole step inside the run.
/// Content above samples_per_rev / 2 orders aliases: the input must be band-limited below
/// it (or samples_per_rev chosen high enough). Throws std::invalid_argument when t, x and
/// theta differ in size, samples_per_rev < 2, a value is not finite, t is not strictly
/// increasing, theta is not strictly monotonic, or the run covers less than one revolution.
AngleResampled resampleAtAngle(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& theta, int samples_per_rev);

/// Settings of orderSpectrum().
struct OrderSpectrumOptions {
  /// Window function: "hann" (periodic), "hamming", "blackman" or "rect".
  std::string window = "hann";
  /// Lowest order kept, orders (cycles/rev): bins with min_order <= order <= max_order.
  double min_order = 0;
  /// Highest order kept, orders (cycles/rev); above samples_per_rev / 2 it is clipped to it.
  double max_order = std::numeric_limits<double>::infinity();
  /// Subtract the mean before windowing (the order-0 bin then shows no mean value).
  bool remove_mean = false;
};

/// An amplitude spectrum against order.
struct OrderSpectrum {
  /// Bin orders, cycles/rev, ascending, spacing d_order.
  std::vector<double> order;
  /// Amplitude in the signal's units, scaled as computeStft() (src/analysis/stft.h): a
  /// component A sin(k phi) with k on a bin centre reads A (one-sided, 2 |X_k| / sum(w)).
  std::vector<double> amp;
  /// Whole revolutions analysed, rev.
  int revolutions = 0;
  /// Order resolution, orders: 1 / revolutions.
  double d_order = 0;
};

/// Amplitude spectrum against order of angle-domain samples x (samples_per_rev per rev, as
/// returned by resampleAtAngle()). The largest whole number of revolutions R from the first
/// sample is analysed in one window (a tail of less than one revolution is left out), so
/// that the bins lie at orders k / R and every integer order is on a bin centre. Throws
/// std::invalid_argument when samples_per_rev < 2, x holds less than one revolution, a
/// sample is not finite, or the options are out of range.
OrderSpectrum orderSpectrum(const std::vector<double>& x, int samples_per_rev,
                            const OrderSpectrumOptions& options = {});

/// Settings of orderMap().
struct OrderMapOptions {
  /// Frame length, rev. Rounded to N = round(frame_revs * samples_per_rev) >= 2 samples; the
  /// order resolution is samples_per_rev / N (1 / frame_revs): a whole number of revolutions
  /// puts every integer order on a bin centre.
  double frame_revs = 8;
  /// Fraction of a frame shared by consecutive frames, in [0, 1).
  double overlap = 0.5;
  /// Window function: "hann" (periodic), "hamming", "blackman" or "rect".
  std::string window = "hann";
  /// Lowest order kept, orders (cycles/rev).
  double min_order = 0;
  /// Highest order kept, orders (cycles/rev); above samples_per_rev / 2 it is clipped to it.
  double max_order = std::numeric_limits<double>::infinity();
  /// Subtract each frame's mean before windowing.
  bool remove_mean = false;
};

/// An order map: order spectra of consecutive frames of constant angle length.
struct OrderMap {
  std::vector<double> t;            ///< frame centre times, s (size n_frames)
  std::vector<double> rev;          ///< frame centre angles from the first sample, rev
  std::vector<double> speed_rev_s;  ///< mean shaft speed over each frame, rev/s
  std::vector<double> order;        ///< bin orders, cycles/rev (size n_orders), ascending
  /// amp[i_frame][i_order]: amplitude in the signal's units, scaled as OrderSpectrum::amp.
  std::vector<std::vector<double>> amp;
  double d_order = 0;  ///< order resolution, orders: samples_per_rev / N
};

/// The order map of a resampled signal: computeStft() (src/analysis/stft.h) on the angle-domain
/// samples with samples_per_rev as the sample rate, so that its frequencies are orders and its
/// frame times are angles (rev). Each frame's centre time (s) is interpolated from the
/// resampled times, and its mean speed is the angle it spans over the time it took (rev/s).
/// A component locked to the shaft stays at its order in every frame while the speed changes.
/// Throws std::invalid_argument when the frame, overlap or order range are out of range or the
/// signal is shorter than one frame.
OrderMap orderMap(const AngleResampled& r, const OrderMapOptions& options = {});

}  // namespace shearer
