#include "system/mesh_switch_stops.h"

#include <algorithm>
#include <cmath>

#include "forces/constants.h"

namespace shearer {

void MeshSwitchStops::add(const SimTK::MobilizedBody& gear, const SimTK::MobilizedBody& frame,
                          bool gear_absolute, const GearMesh& mesh) {
  const GearMeshLaw& law = mesh.getLaw();
  const GearMeshGeometry& g = mesh.getGeometry();
  const double duty = law.eps - 1.0;
  if (law.k_single == law.k_double || !(duty > 0 && duty < 1)) return;
  const bool relative = gear_absolute && !frame.isGround();
  Group* group = nullptr;
  for (Group& gr : groups_)
    if (gr.gear.getMobilizedBodyIndex() == gear.getMobilizedBodyIndex() &&
        gr.relative == relative &&
        (!relative || gr.frame.getMobilizedBodyIndex() == frame.getMobilizedBodyIndex()))
      group = &gr;
  if (!group) {
    groups_.push_back({gear, frame, relative, {}, PinCoordinate(gear), PinCoordinate(frame)});
    group = &groups_.back();
  }
  group->meshes.push_back({(g.internal ? -1.0 : 1.0) * g.z_1, g.gamma, duty});
}

void MeshSwitchStops::findCoordinates(const SimTK::State& s) const {
  for (Group& g : groups_) {
    g.gear_pin.realizeModel(s);
    g.frame_pin.realizeModel(s);
  }
  found_ = true;
}

SimTK::Real MeshSwitchStops::getNextEventTime(const SimTK::State& s, bool) const {
  if (!found_) findCoordinates(s);
  const double t = s.getTime();
  double next = SimTK::Infinity;
  for (const Group& g : groups_) {
    double rel = g.gear_pin.getQ(s), rate = g.gear_pin.getU(s);
    if (g.relative) {
      rel -= g.frame_pin.getQ(s);
      rate -= g.frame_pin.getU(s);
    }
    for (const Mesh& m : g.meshes)
      next = std::min(next, t + timeToStop(m.sign_z * rel / kTwoPi + m.gamma,
                                           m.sign_z * rate / kTwoPi, m.duty));
  }
  return next;
}

double MeshSwitchStops::timeToStop(double xi, double xi_dot, double duty) {
  if (!(std::abs(xi_dot) > 0)) return SimTK::Infinity;
  const double f = xi - std::floor(xi);
  double cycles;  // to the next switch in the direction of motion
  if (xi_dot > 0)
    cycles = f < duty ? duty - f : 1.0 - f;
  else
    cycles = f > duty ? f - duty : f;
  const double dt = cycles / std::abs(xi_dot);
  if (dt > kSwitchNear) return (1.0 - kSwitchApproach) * dt;
  if (dt > 2 * kSwitchBracket) return dt - kSwitchBracket;
  return dt + kSwitchBracket;
}

}  // namespace shearer
