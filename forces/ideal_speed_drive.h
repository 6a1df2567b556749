// Ideal speed-controlled motor: a stiff PI on the motor speed, for mechanical-only studies
// and for running the drive train before an electrical motor model is chosen.
#pragma once

#include <Simbody.h>

#include "forces/ideal_drive_law.h"
#include "forces/linear_ramp.h"
#include "forces/pin_coordinate.h"
#include "forces/z_derivatives.h"

namespace shearer {

/// Simbody adapter of the ideal drive.
class IdealSpeedDrive : public SimTK::Force::Custom::Implementation, public ZDerivatives {
 public:
  /// Adds the drive on `motor`'s Pin coordinate with initial reference w_ref (rad/s);
  /// returns the implementation (owned by the force).
  static IdealSpeedDrive& add(SimTK::GeneralForceSubsystem& forces,
                              const SimTK::MobilizedBody& motor, const IdealDriveLaw& law,
                              double w_ref);
  /// Throws std::invalid_argument naming a law parameter out of range.
  IdealSpeedDrive(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& motor,
                  const IdealDriveLaw& law, double w_ref);

  /// Speed reference at the state's time, rad/s.
  double getSpeedReference(const SimTK::State& s) const;
  /// A constant reference from now on, rad/s.
  void setSpeedReference(SimTK::State& s, double w_ref) const;
  /// Ramps the reference from its value at t0 to w1 (rad/s) at t1 (s).
  void setSpeedRamp(SimTK::State& s, double t0, double t1, double w1) const;
  /// Integral state I, rad; set it to start in equilibrium with a load torque Ki I.
  double getIntegral(const SimTK::State& s) const;
  /// Sets the integral state I, rad.
  void setIntegral(SimTK::State& s, double I) const;
  /// Drive torque on the motor, N m (Velocity stage).
  double calcTorque(const SimTK::State& s) const;
  /// Mechanical power delivered to the motor body, W.
  double calcPower(const SimTK::State& s) const;
  /// The drive law.
  const IdealDriveLaw& getLaw() const { return law_; }

  /// Applies the drive torque to the motor's mobility, N m.
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  /// The drive stores no energy, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates the integral z and the reference ramp.
  void realizeTopology(SimTK::State& s) const override;
  /// Finds the places of the body's q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;
  /// Writes d(integral)/dt, rad/s.
  void realizeDynamics(const SimTK::State& s) const override;
  /// d(integral)/dt (ZDerivatives).
  void calcZDot(const SimTK::State& s, double* zdot) const override;

 private:
  const SimTK::GeneralForceSubsystem* forces_;
  SimTK::MobilizedBody motor_;
  mutable PinCoordinate motor_pin_;  ///< q and u of motor_
  IdealDriveLaw law_;
  double w_ref0_;
  mutable SimTK::ZIndex z_index_;
  mutable SimTK::DiscreteVariableIndex ref_index_;
};

}  // namespace shearer
