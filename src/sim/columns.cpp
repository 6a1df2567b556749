#include "sim/columns.h"

#include <stdexcept>
#include <string>

#include "forces/constants.h"

namespace shearer {

double RowAccelerations::of(const SimTK::MobilizedBody& body, const SimTK::State& s) const {
  if (held_) {
    const int u0 = s.getUStart(body.getMatterSubsystem().getMySubsystemIndex());
    return udot_.at(static_cast<std::size_t>(u0 + body.getFirstUIndex(s)));
  }
  // Simbody's Release build reads a stale cache without complaint below Acceleration.
  if (s.getSystemStage() < SimTK::Stage::Acceleration)
    throw std::logic_error(
        "an acceleration column was read from a state not realized to "
        "Acceleration, with no row accelerations held");
  return body.getOneUDot(s, 0);
}

std::vector<Column> standardColumns(const DriveTrain& t, const RowAccelerations* acc) {
  std::vector<Column> c;
  c.push_back({"time_s", [](const SimTK::State& s) { return s.getTime(); }});
  c.push_back(
      {"n_m_rpm", [&t](const SimTK::State& s) { return t.getMotorSpeed(s) * kRpmPerRadPerS; }});
  c.push_back(
      {"n_d_rpm", [&t](const SimTK::State& s) { return t.getDrumSpeed(s) * kRpmPerRadPerS; }});
  c.push_back({"n_ref_rpm",
               [&t](const SimTK::State& s) { return t.getSpeedReference(s) * kRpmPerRadPerS; }});
  c.push_back({"T_e_Nm", [&t](const SimTK::State& s) { return t.calcMotorTorque(s); }});
  c.push_back({"M_d_Nm", [&t](const SimTK::State& s) { return t.calcCuttingTorque(s); }});
  c.push_back({"T_cd_Nm", [&t](const SimTK::State& s) { return t.calcDrumShaftTorque(s); }});
  c.push_back({"T_ms_Nm", [&t](const SimTK::State& s) { return t.calcInputShaftTorque(s); }});
  c.push_back({"T_sun_Nm", [&t](const SimTK::State& s) { return t.calcSunTorque(s); }});
  c.push_back(
      {"T_ring_Nm", [&t](const SimTK::State& s) { return t.getRingSupport().calcTorque(s); }});
  for (int n = 0; n < t.getNumPlanets(); ++n) {
    const std::string k = std::to_string(n + 1);
    c.push_back({"F_sp" + k + "_N", [&t, n](const SimTK::State& s) {
                   return t.getSunPlanetMesh(n).calcMeshForce(s);
                 }});
  }
  for (int n = 0; n < t.getNumPlanets(); ++n) {
    const std::string k = std::to_string(n + 1);
    c.push_back({"F_rp" + k + "_N", [&t, n](const SimTK::State& s) {
                   return t.getRingPlanetMesh(n).calcMeshForce(s);
                 }});
  }
  for (std::size_t j = 0; j < t.getStageMeshes().size(); ++j) {
    const GearMesh* m = t.getStageMeshes()[j];
    c.push_back({"F_stage" + std::to_string(j + 1) + "_N",
                 [m](const SimTK::State& s) { return m->calcMeshForce(s); }});
  }
  if (t.getInductionMotor()) {
    c.push_back({"i_a_A", [&t](const SimTK::State& s) { return t.calcPhaseCurrentA(s); }});
    c.push_back({"i_s_peak_A", [&t](const SimTK::State& s) { return t.calcStatorCurrentPeak(s); }});
    c.push_back({"i_rms_A", [&t](const SimTK::State& s) { return t.getFilteredRmsCurrent(s); }});
    c.push_back({"psi_s_Wb", [&t](const SimTK::State& s) { return t.calcStatorFlux(s); }});
  }
  c.push_back({"v_q_m_min", [&t](const SimTK::State& s) { return t.getHaulSpeed(s) * 60.0; }});
  c.push_back({"h_mm", [&t](const SimTK::State& s) { return t.calcChipDepth(s) * 1e3; }});
  const RowAccelerations from_state;
  c.push_back({"alpha_d_rad_s2", [&t, acc, from_state](const SimTK::State& s) {
                 return (acc ? *acc : from_state).of(t.getDrumBody(), s);
               }});
  return c;
}

std::vector<Column> optionalColumns(const DriveTrain& t, const RowAccelerations* acc) {
  const RowAccelerations from_state;
  return {{"alpha_s_rad_s2", [&t, acc, from_state](const SimTK::State& s) {
             return (acc ? *acc : from_state).of(t.getSunBody(), s);
           }}};
}

}  // namespace shearer
