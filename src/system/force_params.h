// The parameter mapping: a loaded model's data (src/model/model.h) as the parameter structs
// of the force elements (forces/). The only place the model's motor, drive and drum data
// reach the force elements' parameters.
#pragma once

#include "forces/dtc_controller.h"
#include "forces/dtc_induction_motor.h"
#include "forces/gear_mesh.h"
#include "forces/goktan_drum_load.h"
#include "forces/grid_induction_motor.h"
#include "forces/ideal_speed_drive.h"
#include "forces/induction_machine.h"
#include "forces/shaft_coupling.h"
#include "model/model.h"

namespace shearer {

/// The induction machine data of a model's motor element (resistances in ohm, inductances
/// in H, pole pairs).
InductionMachineParams machineParams(const MotorParams& motor);
/// The DTC inverter data of a model's drive element (type dtc), SI units as in DtcParams.
DtcParams dtcParams(const DtcDriveParams& drive);
/// The grid supply of a model's drive element (type dol): line voltage (V RMS), frequency
/// (Hz), connection and switch-on time (s); the meter period keeps its default.
GridSupply gridSupply(const DolDriveParams& drive);
/// The ideal speed drive's law: the drive element's ideal gains (N m s/rad, N m/rad) and its
/// torque limit T_max (N m).
IdealDriveLaw idealDriveLaw(const IdealDriveParams& ideal);
/// GoktanParams of a model's drum (dimensions in m, angles in rad).
GoktanParams goktanParams(const DrumParams& drum);
/// The mesh law of a model mesh with contact ratio eps and damping c (N s/m); switching
/// false puts both stiffnesses at the duty-cycle mean (N/m).
GearMeshLaw gearMeshLaw(const MeshParams& mesh, double eps, double c, bool switching);
/// The coupling law of a model shaft (k in N m/rad, ratio); damping false sets c = 0.
ShaftCouplingLaw shaftCouplingLaw(const ShaftParams& shaft, bool damping);

}  // namespace shearer
