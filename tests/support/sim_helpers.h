// Small helpers for tests that run a drive train and look at its signals.
#pragma once

#include <functional>
#include <vector>

#include "sim/simulation.h"
#include "system/drive_train.h"

namespace shearer::test {

/// Samples of named signals at a fixed output period.
struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> x;  ///< one vector per signal
};

/// Runs `train` from `s` to t_end, sampling `signals` every `period`; returns the trace.
Trace runTrace(DriveTrain& train, SimTK::State& s, double t_end, double period,
               const std::vector<std::function<double(const SimTK::State&)>>& signals,
               const IntegratorSettings& settings = {});

/// Mean of v[i] for t[i] >= t0.
double meanAfter(const Trace& tr, int signal, double t0);
/// RMS about the mean of v[i] for t[i] >= t0.
double rmsFluctAfter(const Trace& tr, int signal, double t0);
/// Frequency (Hz) of the largest DFT magnitude of the signal between f_lo and f_hi, with a
/// Hann window and a fine frequency scan of resolution df.
double dominantFrequency(const Trace& tr, int signal, double t0, double f_lo, double f_hi,
                         double df);

}  // namespace shearer::test
