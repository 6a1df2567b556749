// A periodic hook in the assembled system through which a run loop observes the state
// (output rows, guards, progress) and can stop the run. It is added when the system is
// built, so the states made afterwards know it; its period and callback are set per run.
#pragma once

#include <Simbody.h>

#include <functional>

namespace shearer {

/// A reporter, not a handler: it cannot change the state, so the integrator does not
/// restart at its events (docs/pitfalls.md #4). A stop request is a flag the run loop polls.
class RunMonitor : public SimTK::PeriodicEventReporter {
 public:
  /// Return true from the callback to ask the run loop to stop.
  using Callback = std::function<bool(const SimTK::State&)>;

  RunMonitor() : SimTK::PeriodicEventReporter(1e-3) {}
  /// Period of the callback, s (> 0).
  void setPeriod(double period) { setEventInterval(period); }
  /// The callback; empty: nothing happens at the events.
  void setCallback(Callback cb) {
    callback_ = std::move(cb);
    stop_ = false;
  }

  /// True once the callback asked to stop; cleared by setCallback.
  bool stopRequested() const { return stop_; }

  void handleEvent(const SimTK::State& s) const override {
    if (callback_ && callback_(s)) stop_ = true;
  }

 private:
  Callback callback_;
  mutable bool stop_ = false;
};

}  // namespace shearer
