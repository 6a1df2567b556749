#include "system/force_params.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

#include "model/gear_geometry.h"

namespace shearer {

GoktanParams goktanParams(const DrumParams& d) {
  GoktanParams g;
  g.D = d.D;
  g.N_l = d.N_l;
  g.m_l = d.m_l;
  g.alpha_a = d.alpha_a;
  g.psi = d.psi;
  g.rear = d.position == DrumPosition::Rear;
  g.H = d.H;
  return g;
}

GoktanParams goktanParams(const DrumParams& d, const CoalParams& coal) {
  GoktanParams g = goktanParams(d);
  g.law = d.cutting_law == DrumCuttingLaw::Evans   ? CuttingLaw::Evans
          : d.cutting_law == DrumCuttingLaw::Power ? CuttingLaw::Power
                                                   : CuttingLaw::Goktan;
  g.theta_tip = d.tip_angle;
  g.sigma_c = {coal.sigma_t_hard, coal.sigma_c_hard, coal.sigma_t_soft, coal.sigma_c_soft};
  g.a = d.power_exponent;
  g.h_r = d.power_ref_depth;
  return g;
}

PickLayout pickLayout(const DrumParams& d) {
  PickLayout p;
  p.lacing = d.lacing;
  p.strength_variation = d.pick_strength_variation;
  return p;
}

double steadyDrumTorque(const Model& model, double w_d, double v_q, double sigma_t) {
  const GoktanParams g = goktanParams(model.drum, model.coal);
  const double advance = quasiStaticAdvance(v_q, w_d, g.m_l);
  if (model.drum.load == DrumLoadForm::Picks) return pickRevolutionMeanTorque(g, sigma_t, advance);
  return meanDrumTorque(g, sigma_t, meanChipDepth(engagementAngle(g), advance));
}

GearMeshLaw gearMeshLaw(const MeshParams& m, double eps, double c, bool switching) {
  GearMeshLaw law;
  static_cast<GearMeshParams&>(law) = m;
  if (!switching) law.k_single = law.k_double = meanMeshStiffness(m, eps);
  law.eps = eps;
  law.c = c;
  return law;
}

GearMeshLaw gearMeshLaw(const MeshParams& m, double eps, const tvms::GearPair& pair,
                        bool switching) {
  if (m.shape != StiffnessShape::Geometry) return gearMeshLaw(m, eps, 0.0, switching);
  // The profile error and the backlash are the model's; the stiffness is the pair's.
  GearMeshLaw law;
  static_cast<GearMeshParams&>(law) = m;
  const tvms::PathOfContact path = tvms::pathOfContact(pair);
  law.eps = path.contactRatio();
  for (int i = 0; i < kPairTableSize; ++i) {
    const double s = law.eps * i / (kPairTableSize - 1);
    law.k_pair.push_back(tvms::pairStiffness(pair, path.g_start + s * path.p_b).k);
  }
  // k_single and k_double: the least and the largest stiffness over a cycle, as the
  // rectangular law's (the modal analysis's single- and double-contact conditions).
  law.k_single = law.minStiffness();
  law.k_double = law.maxStiffness();
  if (!switching) {
    law.k_single = law.k_double = law.meanStiffness();
    law.k_pair.clear();
  }
  return law;
}

GearMeshLaw withPlanetFaults(GearMeshLaw law, const PlanetaryParams& p,
                             const PlanetaryGeometry& geometry, int n, PlanetMesh mesh) {
  if (law.k_pair.empty()) return law;
  const bool ring = mesh == PlanetMesh::Ring;
  const FaultGear other_gear = ring ? FaultGear::Ring : FaultGear::Sun;
  std::vector<const ToothFaultParams*> faults;
  long long period = 1;
  for (const ToothFaultParams& f : p.faults)
    if (f.gear == other_gear || (f.gear == FaultGear::Planet && f.planet == n + 1)) {
      faults.push_back(&f);
      period = std::lcm(period, static_cast<long long>(faultGearTeeth(p, f.gear)));
    }
  if (faults.empty()) return law;
  const PlanetMeshTeeth teeth = planetMeshTeeth(p, geometry, n);
  const tvms::GearPair pair = ring ? ringPlanetPair(p) : sunPlanetPair(p);
  const tvms::PathOfContact path = tvms::pathOfContact(pair);
  const int points = static_cast<int>(law.k_pair.size());
  std::map<std::pair<int, int>, int> table_of;  // (planet tooth, sun or ring tooth) -> table
  law.pair_tables.assign(static_cast<std::size_t>(period), GearMeshLaw::kHealthyPair);
  for (long long m = 0; m < period; ++m) {
    const int planet_tooth = toothIndex(ring ? teeth.planet + m : m, p.z_p);
    const int other_tooth =
        ring ? toothIndex(teeth.ring + m, p.z_r) : toothIndex(teeth.sun - m, p.z_s);
    tvms::ToothFault on_planet, on_other;
    bool faulted = false;
    for (const ToothFaultParams* f : faults) {
      if (f->gear == FaultGear::Planet && f->tooth == planet_tooth) {
        on_planet = toothFault(p, *f);
        faulted = true;
      } else if (f->gear == other_gear && f->tooth == other_tooth) {
        on_other = toothFault(p, *f);
        faulted = true;
      }
    }
    if (!faulted) continue;
    const std::pair<int, int> key{planet_tooth, other_tooth};
    auto it = table_of.find(key);
    if (it == table_of.end()) {
      // Gear 1 of the sun pair is the sun; of the ring pair, the planet.
      const tvms::ToothFault& f1 = ring ? on_planet : on_other;
      const tvms::ToothFault& f2 = ring ? on_other : on_planet;
      std::vector<double> table;
      for (int i = 0; i < points; ++i) {
        const double s = law.eps * i / (points - 1);
        table.push_back(tvms::pairStiffness(pair, path.g_start + s * path.p_b, f1, f2).k);
      }
      law.fault_tables.push_back(std::move(table));
      it = table_of.emplace(key, static_cast<int>(law.fault_tables.size()) - 1).first;
    }
    law.pair_tables[static_cast<std::size_t>(m)] = it->second;
  }
  return law;
}

ShaftCouplingLaw shaftCouplingLaw(const ShaftParams& sh, bool damping) {
  ShaftCouplingLaw law = sh;
  if (!damping) law.c = 0.0;
  return law;
}

}  // namespace shearer
