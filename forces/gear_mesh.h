// Gear mesh as a spring-damper along its line of action with a position-dependent
// stiffness (docs/theory.md sections 3.1-3.2).
#pragma once

#include <Simbody.h>

#include <vector>

#include "forces/gear_mesh_law.h"
#include "forces/pin_coordinate.h"

namespace shearer {

/// How the mesh force enters Simbody: forces at the contact points of the two bodies, or
/// the equivalent generalized forces -dV/dq. Both give the same motion (a test checks it).
enum class MeshForceForm { Generalized, Spatial };

/// Geometry of one mesh between gear 1 and gear 2, in the frame that carries both axes
/// (the carrier for planetary meshes, the housing for parallel stages).
///
/// With rel_i = q_i - q_frame for a gear whose coordinate is absolute, and rel_i = q_i for
/// a gear whose coordinate is already relative to the frame (a planet on the carrier):
///   external: delta = r_b1 rel_1 + r_b2 rel_2 - e(xi),  xi =  z_1 rel_1 / (2 pi) + gamma
///   internal: delta = r_b1 rel_1 - r_b2 rel_2 - e(xi),  xi = -z_1 rel_1 / (2 pi) + gamma
/// Internal: gear 1 is the ring (internal teeth), gear 2 the pinion inside it.
struct GearMeshGeometry {
  bool internal = false;       ///< gear 1 has internal teeth
  double r_b1 = 0;             ///< base radius of gear 1, m
  double r_b2 = 0;             ///< base radius of gear 2, m
  int z_1 = 0;                 ///< teeth of gear 1 (counts the mesh cycles)
  double gamma = 0;            ///< mesh phase, cycles
  double alpha = 0;            ///< pressure angle, rad
  SimTK::Vec2 c_1{0, 0};       ///< centre of gear 1 in the frame, m
  SimTK::Vec2 c_2{0, 0};       ///< centre of gear 2 in the frame, m
  bool gear1_absolute = true;  ///< q of gear 1 is measured from the housing
  bool gear2_absolute = true;  ///< q of gear 2 is measured from the housing
};

/// Simbody adapter of one mesh. Stored energy 0.5 k(xi) d^2 (J); dissipated power
/// c (d delta/dt)^2 while in contact (W).
class GearMesh : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds the mesh; `frame` is Ground for fixed axes or the carrier. Returns the
  /// implementation (owned by the force).
  static const GearMesh& add(SimTK::GeneralForceSubsystem& forces,
                             const SimTK::MobilizedBody& gear1, const SimTK::MobilizedBody& gear2,
                             const SimTK::MobilizedBody& frame, const GearMeshLaw& law,
                             const GearMeshGeometry& geometry, MeshForceForm form);

  /// The mesh between `gear1` and `gear2` in `frame`; throws std::invalid_argument naming a
  /// parameter out of range.
  GearMesh(const SimTK::MobilizedBody& gear1, const SimTK::MobilizedBody& gear2,
           const SimTK::MobilizedBody& frame, const GearMeshLaw& law,
           const GearMeshGeometry& geometry, MeshForceForm form);

  /// Mesh cycle coordinate xi (teeth passed), - (Position stage).
  double calcMeshCycle(const SimTK::State& s) const;
  /// Deflection along the line of action, m (Position stage).
  double calcDeflection(const SimTK::State& s) const;
  /// Deflection rate, m/s (Velocity stage).
  double calcDeflectionRate(const SimTK::State& s) const;
  /// Current stiffness, N/m.
  double calcStiffness(const SimTK::State& s) const;
  /// Mesh force, N (positive = teeth pressed).
  double calcMeshForce(const SimTK::State& s) const;
  /// Power dissipated by the mesh damping, W, >= 0.
  double calcDissipatedPower(const SimTK::State& s) const;
  /// The mesh law.
  const GearMeshLaw& getLaw() const { return law_; }
  /// The mesh geometry.
  const GearMeshGeometry& getGeometry() const { return geom_; }

  /// Applies the mesh force F (N) in the chosen form.
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  /// Stored energy 0.5 k(xi) d^2, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;
  /// Finds the places of its bodies' q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;

 private:
  double rel1(const SimTK::State& s) const;
  double rel2(const SimTK::State& s) const;
  double rel1Dot(const SimTK::State& s) const;
  double rel2Dot(const SimTK::State& s) const;
  double sign2() const { return geom_.internal ? -1.0 : 1.0; }
  bool hasFrame() const { return !frame_.isGround(); }

  SimTK::MobilizedBody gear1_, gear2_, frame_;
  mutable PinCoordinate c1_, c2_, cf_;  ///< q and u of gear1_, gear2_, frame_
  bool frame_is_ground_;                ///< fixed axes: frame_ is Ground
  GearMeshLaw law_;
  GearMeshGeometry geom_;
  MeshForceForm form_;
};

}  // namespace shearer
