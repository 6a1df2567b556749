// A speed-dependent load torque for a motor bench (README.md, motor_bench): constant,
// linear or quadratic in speed, always resisting the rotation. The law is a plain function;
// the Simbody adapter applies it to one Pin mobility.
#pragma once

#include <Simbody.h>

#include <string>

namespace shearer {

/// How the load torque grows with speed: T_L (|n| / n_L)^k with k = 0, 1, 2.
enum class BenchLoadKind { None, Constant, Linear, Quadratic };

/// Name of a kind as the motor_bench flag spells it: none, constant, linear, quadratic.
std::string toString(BenchLoadKind kind);
/// The kind for a flag value; throws std::invalid_argument naming an unknown value.
BenchLoadKind parseBenchLoadKind(const std::string& name);

/// Parameters of the bench load law. SI units.
///
/// Torque on the rotor (N m; positive accelerates it counter-clockwise about +z) at speed
/// w (rad/s):
///   none:       T = 0
///   constant:   T = -T_L sat(w / w_smooth),  sat(x) = clamp(x, -1, 1)
///   linear:     T = -T_L (w / w_L)
///   quadratic:  T = -T_L (w / w_L) |w / w_L|
/// so |T| = T_L (|w| / w_L)^k and T always opposes w. The constant load fades linearly to
/// zero within |w| < w_smooth: a dry-friction-like load needs a defined value at standstill,
/// and a linear band keeps a stalled rotor from chattering about w = 0. The load only
/// takes power out: P_load = -T w >= 0.
struct BenchLoadParams {
  BenchLoadKind kind = BenchLoadKind::None;
  double T_L = 0;          ///< load torque at w_L (any speed for constant), N m, >= 0
  double w_L = 1;          ///< speed at which the load is T_L, rad/s, > 0
  double w_smooth = 0.01;  ///< half-width of the constant load's standstill band, rad/s, > 0

  /// Throws std::invalid_argument naming the parameter and its value when out of range.
  void validate() const;
  /// Exponent k of the law (0 for none and constant).
  int exponent() const;
};

/// Load torque on the rotor at speed w (rad/s), N m (the law above).
double calcBenchLoadTorque(const BenchLoadParams& p, double w);

/// Simbody adapter: applies calcBenchLoadTorque() of the body's speed as a mobility force on
/// one Pin mobilizer, and integrates the energy the load takes out,
///   dW_load/dt = -T w (J, a continuous state z in the force subsystem, starting at 0),
/// so a bench can close its energy balance exactly. Stores no potential energy.
/// The implementation is owned by the Force::Custom (and so by the System).
class BenchLoad : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds the load on `rotor` (one mobility). Validates `params`.
  static BenchLoad& add(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& rotor,
                        const BenchLoadParams& params);

  const BenchLoadParams& getParams() const { return params_; }
  /// Load torque on the rotor now, N m (State realized to Velocity or reading u directly).
  double calcTorque(const SimTK::State& s) const;
  /// Power the load takes out now, -T w, W, >= 0.
  double calcPower(const SimTK::State& s) const;
  /// Energy the load took out since the start, J.
  double getAbsorbedEnergy(const SimTK::State& s) const;
  /// Sets the absorbed energy (normally to 0 at a new start), J.
  void setAbsorbedEnergy(SimTK::State& s, double W) const;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override;
  void realizeAcceleration(const SimTK::State& s) const override;

 private:
  BenchLoad(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& rotor,
            const BenchLoadParams& params);

  SimTK::SubsystemIndex forces_index_;
  SimTK::MobilizedBody rotor_;
  BenchLoadParams params_;
  mutable SimTK::ZIndex z_index_;
};

}  // namespace shearer
