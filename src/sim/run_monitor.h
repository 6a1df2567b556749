// A scheduled hook in the assembled system through which a run loop observes the state
// (output rows, the monitors and guards at every controller sample, progress) and can stop
// the run. It is added when the system is built, so the states made afterwards know it; its
// two periods and callback are set per run.
#pragma once

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace shearer {

/// A reporter, not a handler: it cannot change the state, so the integrator does not
/// restart at its events (docs/pitfalls.md #4). A stop request is a flag the run loop polls.
/// Two schedules share it: the output rows every output period, and the samples (the
/// monitors and guards, which must not depend on how often rows are written) every sample
/// period. Each schedule's times are k * period, computed as Simbody's periodic handlers
/// compute theirs, so a sample period equal to the DTC period T_s falls on the controller's
/// own sample instants and adds no step end.
class RunMonitor : public SimTK::ScheduledEventReporter {
 public:
  /// Called with the state and which schedules are due at its time; return true to ask the
  /// run loop to stop.
  using Callback = std::function<bool(const SimTK::State&, bool output_due, bool sample_due)>;

  RunMonitor() = default;
  /// Periods of the output rows and of the samples, s; 0 turns that schedule off.
  void setPeriods(double output_period, double sample_period) {
    output_ = output_period;
    sample_ = sample_period;
  }
  /// The callback; empty: nothing happens at the events.
  void setCallback(Callback cb) {
    callback_ = std::move(cb);
    stop_ = false;
  }

  /// True once the callback asked to stop; cleared by setCallback.
  bool stopRequested() const { return stop_; }

  SimTK::Real getNextEventTime(const SimTK::State& s, bool includeCurrentTime) const override {
    return std::min(next(output_, s.getTime(), includeCurrentTime),
                    next(sample_, s.getTime(), includeCurrentTime));
  }

  void handleEvent(const SimTK::State& s) const override {
    if (!callback_) return;
    const double t = s.getTime();
    if (callback_(s, due(output_, t), due(sample_, t))) stop_ = true;
  }

 private:
  /// The first k * period at or after t (strictly after unless include), s; Infinity when
  /// the schedule is off. The formula of SimTK::PeriodicEventReporter.
  static double next(double period, double t, bool include) {
    if (!(period > 0)) return SimTK::Infinity;
    long long count = static_cast<long long>(std::floor(t / period));
    double at = static_cast<double>(count) * period;
    while (at < t || (at == t && !include)) at = static_cast<double>(++count) * period;
    return at;
  }
  /// Whether t is one of the schedule's times.
  static bool due(double period, double t) { return period > 0 && next(period, t, true) == t; }

  double output_ = 0, sample_ = 0;
  Callback callback_;
  mutable bool stop_ = false;
};

}  // namespace shearer
