#include "forces/induction_motor_element.h"

#include <limits>

namespace shearer {

namespace {

constexpr int kNumZ = InductionMotorElement::kZCount;  // psi_s, psi_r (alpha, beta), E_in, E_cu
constexpr int kEnergyIn = 4;
constexpr int kEnergyCu = 5;

}  // namespace

InductionMotorElement::InductionMotorElement(const SimTK::GeneralForceSubsystem& forces,
                                             const SimTK::MobilizedBody& motor,
                                             const InductionMachineParams& machine)
    : forces_index_(forces.getMySubsystemIndex()),
      motor_(motor),
      motor_pin_(motor),
      machine_(machine) {
  machine_.validate();
}

void InductionMotorElement::setMeter(const RmsMeterParams& params) {
  params.validate();
  meter_params_ = params;
  has_meter_ = true;
}

void InductionMotorElement::realizeTopology(SimTK::State& s) const {
  z_index_ = s.allocateZ(forces_index_, SimTK::Vector(kNumZ, 0.0));
  allocateSupplyState(s);
  if (has_meter_) {
    // The meter feeds nothing the dynamics uses.
    meter_index_ = s.allocateDiscreteVariable(forces_index_, SimTK::Stage::Report,
                                              new SimTK::Value<RmsMeter>(RmsMeter(meter_params_)));
  }
}

// ---- helpers -----------------------------------------------------------------------------

double InductionMotorElement::getSpeed(const SimTK::State& s) const {
  return motor_pin_.getU(s);
}

RmsMeter& InductionMotorElement::updMeter(SimTK::State& s) const {
  return SimTK::Value<RmsMeter>::updDowncast(s.updDiscreteVariable(forces_index_, meter_index_))
      .upd();
}

const RmsMeter* InductionMotorElement::findMeter(const SimTK::State& s) const {
  if (!has_meter_) return nullptr;
  return &SimTK::Value<RmsMeter>::downcast(s.getDiscreteVariable(forces_index_, meter_index_))
              .get();
}

// ---- setup -------------------------------------------------------------------------------

void InductionMotorElement::setFluxes(SimTK::State& s, const MachineFluxes& psi) const {
  SimTK::Vector& z = s.updZ(forces_index_);
  z[z_index_ + 0] = psi.psi_s.alpha;
  z[z_index_ + 1] = psi.psi_s.beta;
  z[z_index_ + 2] = psi.psi_r.alpha;
  z[z_index_ + 3] = psi.psi_r.beta;
}

void InductionMotorElement::setMachineState(SimTK::State& s, const MachineFluxes& psi,
                                            double w_m) const {
  setFluxes(s, psi);
  s.updZ(forces_index_)[z_index_ + kEnergyIn] = 0;
  s.updZ(forces_index_)[z_index_ + kEnergyCu] = 0;
  motor_.setOneU(s, 0, w_m);
}

// ---- signals -----------------------------------------------------------------------------

MachineFluxes InductionMotorElement::getFluxes(const SimTK::State& s) const {
  const SimTK::Vector& z = s.getZ(forces_index_);
  MachineFluxes psi;
  psi.psi_s = {z[z_index_ + 0], z[z_index_ + 1]};
  psi.psi_r = {z[z_index_ + 2], z[z_index_ + 3]};
  return psi;
}

MachineCurrents InductionMotorElement::calcCurrents(const SimTK::State& s) const {
  return shearer::calcCurrents(machine_, getFluxes(s));
}

PhaseValues InductionMotorElement::calcPhaseCurrents(const SimTK::State& s) const {
  return toPhases(calcCurrents(s).i_s);
}

PhaseValues InductionMotorElement::calcLineCurrents(const SimTK::State& s) const {
  return calcPhaseCurrents(s);
}

double InductionMotorElement::calcStatorCurrentMagnitude(const SimTK::State& s) const {
  return magnitude(calcCurrents(s).i_s);
}

double InductionMotorElement::calcTrueFluxMagnitude(const SimTK::State& s) const {
  return magnitude(getFluxes(s).psi_s);
}

double InductionMotorElement::calcTorque(const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  return shearer::calcTorque(machine_, psi.psi_s, shearer::calcCurrents(machine_, psi).i_s);
}

double InductionMotorElement::calcInputPower(const SimTK::State& s) const {
  return shearer::calcInputPower(calcSupplyVoltage(s), calcCurrents(s).i_s);
}

double InductionMotorElement::calcCopperLoss(const SimTK::State& s) const {
  return shearer::calcCopperLoss(machine_, calcCurrents(s));
}

double InductionMotorElement::calcMechanicalPower(const SimTK::State& s) const {
  return calcTorque(s) * getSpeed(s);
}

double InductionMotorElement::calcMagneticEnergy(const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  return shearer::calcMagneticEnergy(psi, shearer::calcCurrents(machine_, psi));
}

double InductionMotorElement::getInputEnergy(const SimTK::State& s) const {
  return s.getZ(forces_index_)[z_index_ + kEnergyIn];
}

double InductionMotorElement::getCopperLossEnergy(const SimTK::State& s) const {
  return s.getZ(forces_index_)[z_index_ + kEnergyCu];
}

double InductionMotorElement::getFilteredRmsCurrent(const SimTK::State& s) const {
  const RmsMeter* m = findMeter(s);
  return m ? m->getFilteredRms() : std::numeric_limits<double>::quiet_NaN();
}

double InductionMotorElement::getWindowRmsCurrent(const SimTK::State& s) const {
  const RmsMeter* m = findMeter(s);
  return m ? m->getWindowRms() : std::numeric_limits<double>::quiet_NaN();
}

// ---- Force::Custom::Implementation -------------------------------------------------------

void InductionMotorElement::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                                      SimTK::Vector_<SimTK::Vec3>&,
                                      SimTK::Vector& mobilityForces) const {
  // T_e depends on z only; computed here from the state (no Dynamics cache, docs/pitfalls.md #2).
  motor_pin_.applyMobilityForce(s, calcTorque(s), mobilityForces);
}

std::array<double, InductionMotorElement::kZCount> InductionMotorElement::calcZRates(
    const SimTK::State& s) const {
  const MachineFluxes psi = getFluxes(s);
  const MachineCurrents i = shearer::calcCurrents(machine_, psi);
  const AlphaBeta v = calcSupplyVoltage(s);
  const MachineFluxes d = calcFluxDerivatives(machine_, psi, i, v, getSpeed(s));
  std::array<double, kNumZ> r{};
  r[0] = d.psi_s.alpha;
  r[1] = d.psi_s.beta;
  r[2] = d.psi_r.alpha;
  r[3] = d.psi_r.beta;
  r[kEnergyIn] = shearer::calcInputPower(v, i.i_s);
  r[kEnergyCu] = shearer::calcCopperLoss(machine_, i);
  return r;
}

void InductionMotorElement::calcZDot(const SimTK::State& s, double* zdot) const {
  const std::array<double, kNumZ> r = calcZRates(s);
  const int z0 = s.getZStart(forces_index_) + z_index_;
  for (int k = 0; k < kNumZ; ++k) zdot[z0 + k] = r[k];
}

void InductionMotorElement::realizeAcceleration(const SimTK::State& s) const {
  const std::array<double, kNumZ> r = calcZRates(s);
  SimTK::Vector& zdot = s.updZDot(forces_index_);
  for (int k = 0; k < kNumZ; ++k) zdot[z_index_ + k] = r[k];
}

void InductionMotorElement::realizeModel(SimTK::State& s) const {
  motor_pin_.realizeModel(s);
}

}  // namespace shearer
