// The direct-on-line grid supply of an induction motor (docs/theory.md section 5). No Simbody
// here: the motor element on the grid is forces/grid_induction_motor.h.
#pragma once

namespace shearer {

/// How the three windings are connected to the supply lines.
enum class WindingConnection { Star, Delta };

/// Direct-on-line grid supply (docs/theory.md section 5): line voltages v_a = sqrt(2) V_ph
/// cos(theta), v_b, v_c lagging by 120 and 240 degrees, theta = 2 pi f (t - t_on) + phase_on,
/// applied from t_on; before t_on the stator terminals are shorted (v_s = 0), which with the
/// usual zero initial flux is the same as open.
/// Star: each winding sees its phase voltage V_ph = V_line / sqrt(3), space vector
///   v_s = sqrt(2) V_ph e^{j theta}.
/// Delta: winding k sits between lines k and k+1 and sees v_k - v_(k+1), sqrt(3) times the
///   phase voltage, leading it by 30 degrees: v_s = sqrt(2) V_line e^{j (theta + pi/6)}.
///   The machine parameters are then per winding and the currents the model computes are
///   winding currents; line current A = winding a - winding c (calcLineCurrents).
struct GridSupply {
  double V_line_rms = 0;  ///< line-to-line voltage, V RMS, > 0
  double f = 50;          ///< frequency, Hz, > 0
  WindingConnection connection = WindingConnection::Star;
  double t_on = 0;        ///< switch-on time, s, >= 0
  double phase_on = 0;    ///< angle of the line-a voltage at t_on, rad
  double T_meter = 1e-4;  ///< sample period of the RMS meter, s (0: no meter, i_rms is NaN)

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
  /// Peak of the winding voltage, |v_s|, V.
  double calcWindingVoltagePeak() const;
  /// Angle of v_s at t_on, rad (phase_on, plus pi/6 in delta).
  double calcWindingVoltageAngleAtSwitchOn() const;
};

}  // namespace shearer
