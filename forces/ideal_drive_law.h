// The law of the ideal speed drive, a PI on the motor speed. No Simbody here: the adapter is
// forces/ideal_speed_drive.h.
#pragma once

namespace shearer {

/// PI speed drive law on the motor's Pin coordinate:
///   e = w_ref - w_m (rad/s),  dI/dt = e (rad, unless saturated in the direction of e)
///   T_m = clamp(Kp e + Ki I, -T_max, T_max)   (N m, torque on the motor body)
/// The integral I is a continuous state z; w_ref(t) a linear ramp held as a discrete state
/// and set by events.
struct IdealDriveLaw {
  double Kp = 0;     ///< proportional gain, N m s/rad, > 0
  double Ki = 0;     ///< integral gain, N m/rad, >= 0
  double T_max = 0;  ///< torque limit, N m (0: unlimited)

  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
  /// Drive torque Kp e + Ki I for speed error e (rad/s) and integral I (rad), clamped to
  /// [-T_max, T_max] when T_max > 0, N m.
  double torque(double e, double I) const;
  /// Integral rate dI/dt for speed error e (rad/s) and integral I (rad): e, or 0 when the
  /// output is saturated and e would deepen it, rad/s.
  double integralRate(double e, double I) const;
};

}  // namespace shearer
