// The parameter mapping: the force elements' parameters that a model does not hold as they
// are (src/model/model.h holds the machine, the DTC drive, the grid, the ideal drive and the
// shafts' and meshes' own parameter structs): the drum's load law from the drum and the coal,
// and the mesh laws with what the train's geometry derives.
#pragma once

#include "forces/dtc_controller.h"
#include "forces/dtc_induction_motor.h"
#include "forces/gear_mesh.h"
#include "forces/goktan_drum_load.h"
#include "forces/grid_induction_motor.h"
#include "forces/ideal_speed_drive.h"
#include "forces/induction_machine.h"
#include "forces/pick_drum_load.h"
#include "forces/shaft_coupling.h"
#include "model/gear_geometry.h"
#include "model/model.h"
#include "model/tvms.h"

namespace shearer {

/// GoktanParams of a model's drum (dimensions in m, angles in rad).
GoktanParams goktanParams(const DrumParams& drum);
/// GoktanParams of a model's drum and cutting law, with the Evans law's compressive strength
/// through the model's two seams (CompressiveStrength).
GoktanParams goktanParams(const DrumParams& drum, const CoalParams& coal);
/// The pick layout of a model's drum: lacing (rad) and pick strength variation (-).
PickLayout pickLayout(const DrumParams& drum);
/// Mean drum torque of the model's load element and cutting law at constant drum speed
/// w_d (rad/s) and haul speed v_q (m/s) in coal of tensile strength sigma_t (Pa), N m.
double steadyDrumTorque(const Model& model, double w_d, double v_q, double sigma_t);
/// The mesh law of a model mesh with contact ratio eps and damping c (N s/m); switching
/// false puts both stiffnesses at the duty-cycle mean (N/m).
GearMeshLaw gearMeshLaw(const MeshParams& mesh, double eps, double c, bool switching);
/// Points of the single-pair stiffness table of a geometry mesh along its path of contact.
/// 401 points keep the linear interpolation within 4e-6 of the mesh stiffness of the default
/// meshes (tests/system/test_geometry_mesh.cpp; the largest curvature is near the tip).
inline constexpr int kPairTableSize = 401;
/// The mesh law of `mesh` with its tooth pair `pair`: for shape="geometry" the single-pair
/// stiffness of the pair at kPairTableSize points of its path of contact (N/m) and the
/// pair's contact ratio, otherwise gearMeshLaw(mesh, eps, 0, switching). The damping is left
/// 0: set it from meanStiffness() (meshDamping). With `switching` off the stiffness is the
/// constant mean stiffness.
GearMeshLaw gearMeshLaw(const MeshParams& mesh, double eps, const tvms::GearPair& pair,
                        bool switching);
/// Which mesh of a planet.
enum class PlanetMesh { Sun, Ring };
/// `law`, the geometry law of planet n's (0-based) sun or ring mesh, with the model's tooth
/// faults that take part in its pairs (docs/tvms.md section 9): a table per faulted pair,
/// the pair stiffness of tvms::pairStiffness with the faults of both teeth at the points of
/// k_pair, and the pairs' tables over a period of the least common multiple of the faulted
/// gears' teeth. The healthy table, the mean, the extremes and the damping stay those of
/// `law`. Returns `law` unchanged when no fault meets the mesh or the law has no table (a
/// rectangular mesh, or the constant stiffness without switching).
GearMeshLaw withPlanetFaults(GearMeshLaw law, const PlanetaryParams& planetary,
                             const PlanetaryGeometry& geometry, int n, PlanetMesh mesh);
/// The coupling law of a model shaft (k in N m/rad, ratio); damping false sets c = 0.
ShaftCouplingLaw shaftCouplingLaw(const ShaftParams& shaft, bool damping);

}  // namespace shearer
