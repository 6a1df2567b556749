// The steady state of the drive train: the rolling speeds of every body for a motor speed
// and the static solve that deflects every spring to its equilibrium under the present load
// (DriveTrain::setSteadyRolling).
#pragma once

#include <Simbody.h>

namespace shearer {

class DriveTrain;

/// Adds the element that holds the motor torque during the static solve: a mobility
/// constant force on `motor` (N m), disabled by default, enabled only inside
/// solveStaticEquilibrium.
SimTK::Force::MobilityConstantForce addStaticTorque(SimTK::GeneralForceSubsystem& forces,
                                                    const SimTK::MobilizedBody& motor);

/// Rolling speeds of every mobility of `train` for motor speed w_m (rad/s), rad/s: the
/// kinematic gear ratios, ring at rest.
SimTK::Vector rollingSpeeds(const DriveTrain& train, const SimTK::State& s, double w_m);

/// From `s` at rolling speeds (time, q, u, references and load history already set): a
/// Newton solve on the accelerations for every q but the drum's and the motor torque held by
/// `static_torque` (the drive gives none during the solve), then the drive set to deliver
/// that torque (ideal: its integral; DTC: the operating point; grid: the sinusoidal steady
/// state). `s` ends realized to Acceleration.
void solveStaticEquilibrium(const DriveTrain& train,
                            const SimTK::Force::MobilityConstantForce& static_torque,
                            SimTK::State& s, double w_m);

}  // namespace shearer
