// A linear ramp in time: the shape of every scheduled change of a reference.
#pragma once

#include <algorithm>

namespace shearer {

/// v0 before t0, linear to v1 at t1, v1 after (t in s; v in the signal's unit).
struct LinearRamp {
  double t0 = 0, t1 = 0, v0 = 0, v1 = 0;  ///< start and end times (s) and values

  /// The value at time t (s), in the signal's unit.
  double value(double t) const {
    if (t <= t0) return v0;
    if (t >= t1) return v1;
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
  }
  /// Integral of value() from t0 to t (negative for t < t0), unit * s.
  double integralFromStart(double t) const {
    if (t <= t0) return v0 * (t - t0);
    const double tr = std::min(t, t1);
    return 0.5 * (v0 + value(tr)) * (tr - t0) + (t > t1 ? v1 * (t - t1) : 0.0);
  }
  /// A ramp from this one's value at t_start to v_end over [t_start, t_end].
  LinearRamp rampedTo(double t_start, double t_end, double v_end) const {
    return LinearRamp{t_start, std::max(t_end, t_start), value(t_start), v_end};
  }
};

}  // namespace shearer
