// Motor current signature analysis (docs/diagnostics.md): the amplitude spectrum of a stator
// phase current in a band around the supply frequency, and the sidebands f_supply +- k f_fault
// that a fault of characteristic frequency f_fault (a planet's rotation, a mesh frequency as
// seen at the motor shaft) modulates onto the supply line. No Simbody here.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace shearer {

/// Settings of currentSpectrum().
struct CurrentSpectrumOptions {
  /// Half width of the analysed band around the supply frequency, Hz: the band is
  /// [f_supply - half_band_hz, f_supply + half_band_hz] clipped to (0, fs / 2) (no 0 Hz and
  /// no Nyquist bin), so 60 Hz around a 50 Hz supply analyses (0, 110] Hz. It must hold the
  /// bins within +-2 bins of the supply line.
  double half_band_hz = 60;
  /// Start of the analysed window from the first sample, s (skip a start-up transient).
  double t_start_s = 0;
  /// Window length, s: N = round(window_s * fs) >= 2 samples from t_start_s. The natural
  /// resolution is fs / N (1 Hz for 1 s).
  double window_s = 1.0;
  /// Requested bin spacing, Hz: the window is zero-padded to M = max(N, ceil(fs /
  /// resolution_hz)) samples, giving bins every fs / M <= resolution_hz. Zero-padding
  /// interpolates the spectrum; it does not separate lines closer than about 2 fs / N (Hann).
  /// 0 means no padding (M = N).
  double resolution_hz = 0;
  /// Window function: "hann" (periodic), "hamming", "blackman" or "rect".
  std::string window = "hann";
};

/// An amplitude spectrum of a current in a band around the supply line.
struct CurrentSpectrum {
  std::vector<double> f;           ///< bin frequencies, Hz, ascending, spacing df, inside the band
  std::vector<double> amp_A;       ///< amplitude, A: a line I sin(2 pi f t) on a bin reads I
                                   ///< (one-sided, 2 |X_k| / sum(w), as computeStft() scales)
  std::vector<double> db;          ///< 20 log10(amp_A / supply_amp_A), dB (0 at the supply line;
                                   ///< -inf where the amplitude is exactly 0)
  double df = 0;                   ///< bin spacing, Hz: fs / M
  double fs = 0;                   ///< sample rate of the current, Hz
  double f_supply = 0;             ///< supply frequency asked for, Hz
  double supply_f = 0;             ///< frequency of the supply line's bin, Hz
  double supply_amp_A = 0;         ///< supply line amplitude, A: the largest bin within +-2 bins
                                   ///< of f_supply
  CurrentSpectrumOptions options;  ///< settings used
};

/// Amplitude spectrum of the stator phase current i (A), sampled at fs (Hz), in the band
/// f_supply +- half_band_hz (Hz) clipped to (0, fs / 2). The window of N samples starting at
/// t_start_s is multiplied by the window function and its DFT zero-padded to M samples is
/// evaluated at the bins inside the band (directly, bin by bin: the band is narrow). Throws
/// std::invalid_argument when fs <= 0, f_supply <= 0, the options are out of range, the band
/// lies outside (0, fs / 2) (f_supply >= fs / 2) or does not hold +-2 bins around the supply
/// line, the signal is shorter than t_start_s plus one window, a sample is not finite, or the
/// supply line has zero amplitude (no dB reference).
CurrentSpectrum currentSpectrum(const std::vector<double>& i, double fs, double f_supply,
                                const CurrentSpectrumOptions& options = {});

/// One sideband f_supply + k f_fault of a fault frequency.
struct Sideband {
  int k = 0;                    ///< signed index: -count..-1 below the supply line, 1..count above
  double f_expected = 0;        ///< f_supply + k f_fault, Hz
  bool in_band = false;         ///< whether the search window (+-2 bins) lies inside the band
  std::optional<double> f;      ///< frequency of the local maximum, Hz (only when in_band)
  std::optional<double> amp_A;  ///< its amplitude, A (only when in_band)
  std::optional<double> db;     ///< 20 log10(amp_A / supply_amp_A), dB (only when in_band)
};

/// The sidebands f_supply - k f_fault and f_supply + k f_fault (Hz), k = 1..count, ordered
/// k = -1, +1, -2, +2, ...: each is the largest bin within +-2 bins of the bin nearest the
/// expected frequency, with its amplitude (A) and level relative to the spectrum's supply
/// line (dB). f_supply (Hz) is the centre of the pattern (the nominal supply frequency or a
/// measured one). A sideband whose search window is not wholly inside the analysed band is
/// reported with in_band false and no frequency, amplitude or level. Throws
/// std::invalid_argument when f_fault <= 0, f_supply <= 0, count < 0 or the spectrum is empty.
std::vector<Sideband> sidebands(const CurrentSpectrum& spectrum, double f_supply, double f_fault,
                                int count);

}  // namespace shearer
