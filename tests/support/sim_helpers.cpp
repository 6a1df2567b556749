#include "support/sim_helpers.h"

#include <cmath>

#include "forces/constants.h"

namespace shearer::test {

Trace runTrace(DriveTrain& train, SimTK::State& s, double t_end, double period,
               const std::vector<std::function<double(const SimTK::State&)>>& signals,
               const IntegratorSettings& settings) {
  Trace tr;
  tr.x.resize(signals.size());
  RunHooks hooks;
  hooks.output_period = period;
  hooks.progress = false;
  hooks.output = [&](const SimTK::State& st) {
    if (!tr.t.empty() && st.getTime() <= tr.t.back()) return;
    train.getSystem().realize(st, SimTK::Stage::Acceleration);
    tr.t.push_back(st.getTime());
    for (std::size_t i = 0; i < signals.size(); ++i) tr.x[i].push_back(signals[i](st));
  };
  simulate(train.updSystem(), train.updMonitor(), s, t_end, settings, hooks);
  return tr;
}

double meanAfter(const Trace& tr, int signal, double t0) {
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= t0) {
      sum += tr.x[signal][i];
      ++n;
    }
  return n ? sum / n : 0.0;
}

double rmsFluctAfter(const Trace& tr, int signal, double t0) {
  const double m = meanAfter(tr, signal, t0);
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= t0) {
      const double d = tr.x[signal][i] - m;
      sum += d * d;
      ++n;
    }
  return n ? std::sqrt(sum / n) : 0.0;
}

double dominantFrequency(const Trace& tr, int signal, double t0, double f_lo, double f_hi,
                         double df) {
  std::vector<double> t, x;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= t0) {
      t.push_back(tr.t[i]);
      x.push_back(tr.x[signal][i]);
    }
  const double m = meanAfter(tr, signal, t0);
  const std::size_t n = x.size();
  double best_f = f_lo, best = -1;
  for (double f = f_lo; f <= f_hi; f += df) {
    double re = 0, im = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double w = 0.5 - 0.5 * std::cos(kTwoPi * i / (n - 1));
      re += w * (x[i] - m) * std::cos(kTwoPi * f * t[i]);
      im += w * (x[i] - m) * std::sin(kTwoPi * f * t[i]);
    }
    const double mag = re * re + im * im;
    if (mag > best) {
      best = mag;
      best_f = f;
    }
  }
  return best_f;
}

}  // namespace shearer::test
