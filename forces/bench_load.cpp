#include "forces/bench_load.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "forces/param_checks.h"

namespace shearer {

std::string toString(BenchLoadKind kind) {
  switch (kind) {
    case BenchLoadKind::None:
      return "none";
    case BenchLoadKind::Constant:
      return "constant";
    case BenchLoadKind::Linear:
      return "linear";
    case BenchLoadKind::Quadratic:
      return "quadratic";
  }
  return "none";
}

BenchLoadKind parseBenchLoadKind(const std::string& name) {
  for (BenchLoadKind k : {BenchLoadKind::None, BenchLoadKind::Constant, BenchLoadKind::Linear,
                          BenchLoadKind::Quadratic})
    if (toString(k) == name) return k;
  throw std::invalid_argument("bench load: unknown kind '" + name +
                              "' (none, constant, linear, quadratic)");
}

void BenchLoadParams::validate() const {
  checks::requireNonNegative("bench load", "load torque T_L", "N m", T_L);
  checks::requirePositive("bench load", "load speed w_L", "rad/s", w_L);
  checks::requirePositive("bench load", "standstill band w_smooth", "rad/s", w_smooth);
}

int BenchLoadParams::exponent() const {
  switch (kind) {
    case BenchLoadKind::Linear:
      return 1;
    case BenchLoadKind::Quadratic:
      return 2;
    default:
      return 0;
  }
}

double calcBenchLoadTorque(const BenchLoadParams& p, double w) {
  switch (p.kind) {
    case BenchLoadKind::None:
      return 0.0;
    case BenchLoadKind::Constant:
      return -p.T_L * std::clamp(w / p.w_smooth, -1.0, 1.0);
    case BenchLoadKind::Linear:
      return -p.T_L * (w / p.w_L);
    case BenchLoadKind::Quadratic: {
      const double x = w / p.w_L;
      return -p.T_L * x * std::abs(x);
    }
  }
  return 0.0;
}

BenchLoad::BenchLoad(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& rotor,
                     const BenchLoadParams& params)
    : forces_index_(forces.getMySubsystemIndex()), rotor_(rotor), params_(params) {
  params_.validate();
}

BenchLoad& BenchLoad::add(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& rotor,
                          const BenchLoadParams& params) {
  auto* impl = new BenchLoad(forces, rotor, params);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

void BenchLoad::realizeTopology(SimTK::State& s) const {
  z_index_ = s.allocateZ(forces_index_, SimTK::Vector(1, 0.0));
}

double BenchLoad::calcTorque(const SimTK::State& s) const {
  return calcBenchLoadTorque(params_, rotor_.getOneU(s, SimTK::MobilizerUIndex(0)));
}

double BenchLoad::calcPower(const SimTK::State& s) const {
  return -calcTorque(s) * rotor_.getOneU(s, SimTK::MobilizerUIndex(0));
}

double BenchLoad::getAbsorbedEnergy(const SimTK::State& s) const {
  return s.getZ(forces_index_)[z_index_];
}

void BenchLoad::setAbsorbedEnergy(SimTK::State& s, double W) const {
  s.updZ(forces_index_)[z_index_] = W;
}

void BenchLoad::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                          SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  rotor_.applyOneMobilityForce(s, 0, calcTorque(s), mobilityForces);
}

void BenchLoad::realizeAcceleration(const SimTK::State& s) const {
  s.updZDot(forces_index_)[z_index_] = calcPower(s);
}

void BenchLoad::calcZDot(const SimTK::State& s, double* zdot) const {
  zdot[s.getZStart(forces_index_) + z_index_] = calcPower(s);
}

}  // namespace shearer
