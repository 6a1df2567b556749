// Short-time Fourier transform of a recorded signal and its ridges (docs/theory.md section 7,
// the paper's Figs. 21-22): amplitude maps of the drum angular acceleration over 0-8000 Hz
// and 0-600 Hz, and the strongest time-frequency ridges in them.
#pragma once

#include <string>
#include <vector>

namespace shearer {

/// Settings of computeStft().
struct StftOptions {
  /// Window length, s. Rounded to a whole number of samples N = round(window_s * fs) >= 2;
  /// the bin spacing is fs / N (for 0.05 s: 20 Hz).
  double window_s = 0.05;
  /// Fraction of a window shared by consecutive frames, in [0, 1). Hop = round(N (1 - overlap)).
  double overlap = 0.75;
  /// Frequency range kept, Hz: bins with f_min <= f <= f_max. f_max above the Nyquist
  /// frequency fs/2 is clipped to it.
  double f_min = 0, f_max = 8000;
  /// Window function: "hann" (periodic), "hamming", "blackman" or "rect".
  std::string window = "hann";
  /// Subtract each frame's mean before windowing, so a large mean value does not leak into
  /// the lowest bins. Off by default (the DC bin then shows the mean).
  bool remove_mean = false;
};

/// An amplitude map. Frame times are window centres; frequencies are bin centres.
struct Stft {
  std::vector<double> t;  ///< frame centre times, s (size n_t)
  std::vector<double> f;  ///< bin frequencies, Hz (size n_f), ascending, spacing fs / N
  /// amp[i_t][i_f]: amplitude in the signal's units. A sinusoid A sin(2 pi f t) with f on a
  /// bin centre shows as A at that bin (one-sided spectrum, 2 |X_k| / sum(w); the DC and
  /// Nyquist bins |X_k| / sum(w)). Between bins the window's scalloping loss applies
  /// (Hann: at most 15 %, 1.42 dB).
  std::vector<std::vector<float>> amp;
  double fs = 0;        ///< sample rate of the analysed signal, Hz
  StftOptions options;  ///< settings used
  std::string signal;   ///< name of the analysed signal (symbol_unit, e.g. alpha_d_rad_s2)
};

/// A periodic (DFT-even) window of n samples: "hann", "hamming", "blackman" or "rect".
/// Throws std::invalid_argument naming `owner` for another name.
std::vector<double> spectralWindow(const std::string& name, std::size_t n,
                                   const std::string& owner);

/// Short-time Fourier transform of samples x taken at rate fs (Hz) from time t0 (s).
/// Frames start every hop samples; a frame is kept only when it lies wholly inside x.
/// Throws std::invalid_argument when fs <= 0, the options are out of range, x is shorter
/// than one window, or the frequency range holds no bin.
Stft computeStft(const std::vector<double>& x, double fs, double t0, const StftOptions& opt);

/// A point of a ridge: where a time-frequency track is strongest.
struct Ridge {
  double t;    ///< time of the strongest frame, s
  double f;    ///< frequency there, Hz (refined between bins by a parabola through the
               ///< logarithms of the three amplitudes around the peak)
  double amp;  ///< amplitude there, signal units (the peak bin's value, no refinement)
};

/// The `count` strongest distinct ridges of a map, strongest first.
/// In each time slice the spectral peaks are the local maxima that are also the largest
/// within +-min_separation_hz. Peaks are linked from slice to slice into tracks: a track
/// takes the nearest unclaimed peak of the next slice within min_separation_hz of its
/// last frequency, or ends. Each track is reported once, at its strongest point, so a
/// constant tone and a sweeping chirp each give one ridge. Throws std::invalid_argument
/// when count < 0 or min_separation_hz <= 0.
std::vector<Ridge> strongestRidges(const Stft& s, int count, double min_separation_hz);

/// Writes a map to `path` (by convention with extension .stft): one line of JSON, ended by
/// '\n', with the keys format ("shearer-stft"), version (1), signal, fs_Hz, window,
/// window_s, overlap, f_min_Hz, f_max_Hz, remove_mean, n_t, n_f, dtype ("<f4"), layout
/// ("amp[i_t][i_f] row-major"), t_s and f_Hz (arrays); then n_t * n_f little-endian
/// float32 amplitudes, time-major.
/// Described for readers in viz/README.md. Throws std::runtime_error when the file cannot
/// be written, std::invalid_argument when amp is not n_t x n_f.
void writeStftBinary(const Stft& s, const std::string& path);

/// Reads a file written by writeStftBinary(). Throws std::runtime_error naming the file
/// when it is missing, not in that format, or truncated.
Stft readStftFile(const std::string& path);

}  // namespace shearer
