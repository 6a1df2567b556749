// Two flywheels joined by the plugin's ShaftCoupling: a static twist gives the torque k e.
#include <forces/shaft_coupling.h>

#include <cmath>
#include <cstdio>

int main() {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
  SimTK::MobilizedBody::Pin a(matter.updGround(), body), b(matter.updGround(), body);
  shearer::ShaftCouplingLaw law;
  law.k = 100;
  law.ratio = 2;
  const shearer::ShaftCoupling& c = shearer::ShaftCoupling::add(forces, a, b, law);
  SimTK::State s = system.realizeTopology();
  a.setOneQ(s, 0, 0.3);
  system.realize(s, SimTK::Stage::Velocity);
  const double T = c.calcTorque(s);
  std::printf("coupling torque %.6f N m (expected 30)\n", T);
  return std::abs(T - 30.0) < 1e-12 ? 0 : 1;
}
