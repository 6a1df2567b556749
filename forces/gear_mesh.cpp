#include "forces/gear_mesh.h"

#include <algorithm>
#include <cmath>

#include "forces/constants.h"
#include "forces/param_checks.h"
#include "forces/turn_trig.h"

namespace shearer {
namespace {

/// Owner named in every parameter message of this element.
const char* const kOwner = "gear mesh";

double fracPart(double x) {
  const double f = x - std::floor(x);
  return f >= 1.0 ? 0.0 : f;
}

SimTK::Vec2 unit(double a) {
  return {std::cos(a), std::sin(a)};
}

bool isGroundBody(const SimTK::MobilizedBody& b) {
  return b.getMobilizedBodyIndex() == SimTK::GroundIndex;
}

double sign2(const GearMeshGeometry& g) {
  return g.internal ? -1.0 : 1.0;
}

// The mesh equations of gear_mesh.h over the relative coordinates (rad, rad/s).
double meshCycle(const GearMeshGeometry& g, double rel1) {
  return sign2(g) * g.z_1 * rel1 / kTwoPi + g.gamma;
}

double deflection(const GearMeshLaw& law, const GearMeshGeometry& g, double rel1, double rel2) {
  return g.r_b1 * rel1 + sign2(g) * g.r_b2 * rel2 - law.error(meshCycle(g, rel1));
}

double deflectionRate(const GearMeshLaw& law, const GearMeshGeometry& g, double rel1,
                      double rel1_dot, double rel2_dot) {
  const double xi_dot = sign2(g) * g.z_1 * rel1_dot / kTwoPi;
  return g.r_b1 * rel1_dot + sign2(g) * g.r_b2 * rel2_dot -
         law.errorSlope(meshCycle(g, rel1)) * xi_dot;
}

/// The deflection (m), its rate (m/s) and the mesh cycle (-) together: the profile error and
/// its slope from one sine-cosine pair, the values of deflection() and deflectionRate().
struct MeshKinematics {
  double delta, delta_dot, xi;
};
MeshKinematics meshKinematics(const GearMeshLaw& law, const GearMeshGeometry& g, double rel1,
                              double rel2, double rel1_dot, double rel2_dot) {
  const double xi = meshCycle(g, rel1);
  const double xi_dot = sign2(g) * g.z_1 * rel1_dot / kTwoPi;
  const SinCos e = sinCosTurns(xi + law.e_phase / kTwoPi);
  return {g.r_b1 * rel1 + sign2(g) * g.r_b2 * rel2 - law.e_a * e.sin,
          g.r_b1 * rel1_dot + sign2(g) * g.r_b2 * rel2_dot - kTwoPi * law.e_a * e.cos * xi_dot, xi};
}

}  // namespace

void GearMeshLaw::validate() const {
  if (!k_pair.empty()) {
    if (k_pair.size() < 2)
      checks::reject(kOwner, "the single-pair stiffness table needs at least 2 points",
                     static_cast<double>(k_pair.size()));
    for (double k : k_pair) checks::requirePositive(kOwner, "single-pair stiffness", "N/m", k);
    if (!(eps >= 1.0) || !std::isfinite(eps))
      checks::reject(kOwner, "contact ratio eps must be >= 1", eps);
    for (const std::vector<double>& table : fault_tables) {
      if (table.size() != k_pair.size())
        checks::reject(kOwner, "a fault table needs the points of the single-pair table",
                       static_cast<double>(table.size()));
      for (double k : table)
        checks::requireNonNegative(kOwner, "faulted single-pair stiffness", "N/m", k);
    }
    for (int i : pair_tables)
      if (i != kHealthyPair && !(i >= 0 && i < static_cast<int>(fault_tables.size())))
        checks::reject(kOwner, "a pair's fault table index is out of range", i);
  } else if (!pair_tables.empty() || !fault_tables.empty()) {
    checks::reject(kOwner, "fault tables need the single-pair stiffness table k_pair", 0.0);
  } else {
    checks::requirePositive(kOwner, "single-pair stiffness k_single", "N/m", k_single);
    checks::requirePositive(kOwner, "double-pair stiffness k_double", "N/m", k_double);
  }
  if (k_pair.empty() && !(eps >= 1.0 && eps < kMaxRectangularContactRatio))
    checks::reject(kOwner,
                   "contact ratio eps must be >= 1 and below 2 (the rectangular law alternates "
                   "one and two tooth pairs)",
                   eps);
  checks::requireNonNegative(kOwner, "damping c", "N s/m", c);
  checks::requireNonNegative(kOwner, "profile error e_a", "m", e_a);
  checks::requireNonNegative(kOwner, "backlash", "m", backlash);
}

namespace {

// k(xi) with every pair healthy: the fault tables left out.
double healthyStiffness(const GearMeshLaw& law, double xi) {
  const double u = fracPart(xi);
  if (law.k_pair.empty()) return u < law.eps - 1.0 ? law.k_double : law.k_single;
  double k = 0;
  for (double s = u; s < law.eps; s += 1.0) k += law.pairStiffness(s);
  return k;
}

}  // namespace

double GearMeshLaw::stiffness(double xi) const {
  if (pair_tables.empty()) return healthyStiffness(*this, xi);
  const double u = fracPart(xi);
  double k = 0;
  // Pair j entered at cycle floor(xi) - j.
  const long long P = static_cast<long long>(pair_tables.size());
  long long m = static_cast<long long>(std::floor(xi)) % P;
  if (u == 0.0 && xi - std::floor(xi) >= 1.0) m = (m + 1) % P;  // fracPart rounded up to 1
  for (double s = u; s < eps; s += 1.0, --m) {
    if (m < 0) m += P;
    const int t = pair_tables[static_cast<std::size_t>(m)];
    k += t == kHealthyPair ? pairStiffness(s) : tableStiffness(fault_tables[t], s);
  }
  return k;
}

double GearMeshLaw::tableStiffness(const std::vector<double>& table, double s) const {
  const double x = s / eps * static_cast<double>(table.size() - 1);
  const std::size_t last = table.size() - 2;
  const std::size_t i = x <= 0 ? 0 : std::min(static_cast<std::size_t>(x), last);
  const double t = x - static_cast<double>(i);
  return table[i] + t * (table[i + 1] - table[i]);
}

double GearMeshLaw::pairStiffness(double s) const {
  return tableStiffness(k_pair, s);
}

namespace {

// The values of the geometry law at the cycle positions where its extremes can lie.
std::vector<double> extremeCandidates(const GearMeshLaw& law) {
  // k(u) is linear between the points frac(s_i) of the table and jumps where a pair enters
  // (u = 0) or leaves (u = frac(eps)): its extremes lie at those points or just beside a jump.
  constexpr double kBeside = 1e-12;  // cycles: the side of a jump, far below a table step
  std::vector<double> k;
  const double n = static_cast<double>(law.k_pair.size() - 1);
  for (std::size_t i = 0; i < law.k_pair.size(); ++i)
    k.push_back(healthyStiffness(law, law.eps * i / n));
  const double exit = fracPart(law.eps);
  for (double u : {0.0, 1.0 - kBeside, exit, exit - kBeside}) k.push_back(healthyStiffness(law, u));
  return k;
}

}  // namespace

double GearMeshLaw::minStiffness() const {
  if (k_pair.empty()) return std::min(k_single, k_double);
  const std::vector<double> k = extremeCandidates(*this);
  return *std::min_element(k.begin(), k.end());
}

double GearMeshLaw::maxStiffness() const {
  if (k_pair.empty()) return std::max(k_single, k_double);
  const std::vector<double> k = extremeCandidates(*this);
  return *std::max_element(k.begin(), k.end());
}

double GearMeshLaw::meanStiffness() const {
  if (k_pair.empty()) return rectangularMeanStiffness(k_single, k_double, eps);
  // Each pair is in contact for eps cycles and a new one enters every cycle: the mean over a
  // cycle is the integral of k_pair over the path (trapezoids: exact for the interpolant).
  double sum = 0;
  for (std::size_t i = 0; i + 1 < k_pair.size(); ++i) sum += 0.5 * (k_pair[i] + k_pair[i + 1]);
  return sum * eps / static_cast<double>(k_pair.size() - 1);
}

// The error's phase is taken in turns, as xi is: sinCosTurns reduces the argument exactly.
double GearMeshLaw::error(double xi) const {
  return e_a * sinCosTurns(xi + e_phase / kTwoPi).sin;
}

double GearMeshLaw::errorSlope(double xi) const {
  return kTwoPi * e_a * sinCosTurns(xi + e_phase / kTwoPi).cos;
}

double GearMeshLaw::effectiveDeflection(double delta) const {
  if (backlash <= 0) return delta;
  const double half = 0.5 * backlash;
  if (delta > half) return delta - half;
  if (delta < -half) return delta + half;
  return 0.0;
}

bool GearMeshLaw::inContact(double delta) const {
  return !(backlash > 0 && std::abs(delta) <= 0.5 * backlash);
}

double GearMeshLaw::force(double delta, double delta_dot, double xi) const {
  if (!inContact(delta)) return 0.0;
  return stiffness(xi) * effectiveDeflection(delta) + c * delta_dot;
}

double GearMeshLaw::energy(double delta, double xi) const {
  const double d = effectiveDeflection(delta);
  return 0.5 * stiffness(xi) * d * d;
}

double GearMeshLaw::dissipatedPower(double delta, double delta_dot) const {
  if (!inContact(delta)) return 0.0;
  return c * delta_dot * delta_dot;
}

const GearMesh& GearMesh::add(SimTK::GeneralForceSubsystem& forces,
                              const SimTK::MobilizedBody& gear1, const SimTK::MobilizedBody& gear2,
                              const SimTK::MobilizedBody& frame, const GearMeshLaw& law,
                              const GearMeshGeometry& geometry, MeshForceForm form) {
  auto* impl = new GearMesh(gear1, gear2, frame, law, geometry, form);
  SimTK::Force::Custom(forces, impl);
  return *impl;
}

GearMesh::GearMesh(const SimTK::MobilizedBody& gear1, const SimTK::MobilizedBody& gear2,
                   const SimTK::MobilizedBody& frame, const GearMeshLaw& law,
                   const GearMeshGeometry& geometry, MeshForceForm form)
    : gear1_(gear1),
      gear2_(gear2),
      frame_(frame),
      c1_(gear1),
      c2_(gear2),
      cf_(frame),
      frame_is_ground_(isGroundBody(frame)),
      law_(law),
      geom_(geometry),
      form_(form) {
  law_.validate();
  checks::requirePositive(kOwner, "base radius r_b1", "m", geom_.r_b1);
  checks::requirePositive(kOwner, "base radius r_b2", "m", geom_.r_b2);
  if (geom_.z_1 < 1) checks::reject(kOwner, "teeth z_1 must be >= 1", geom_.z_1);
}

void GearMesh::realizeModel(SimTK::State& s) const {
  c1_.realizeModel(s);
  c2_.realizeModel(s);
  cf_.realizeModel(s);
}

// A MobilizedBody accessor finds the mobilizer through the matter subsystem and costs more
// than the mesh law itself: the coordinates are read from their places in the State
// (PinCoordinate), each once per call, and whether the frame is Ground is known from the
// construction.
double GearMesh::rel1(const SimTK::State& s) const {
  const double q = c1_.getQ(s);
  return geom_.gear1_absolute && !frame_is_ground_ ? q - cf_.getQ(s) : q;
}
double GearMesh::rel2(const SimTK::State& s) const {
  const double q = c2_.getQ(s);
  return geom_.gear2_absolute && !frame_is_ground_ ? q - cf_.getQ(s) : q;
}
double GearMesh::rel1Dot(const SimTK::State& s) const {
  const double u = c1_.getU(s);
  return geom_.gear1_absolute && !frame_is_ground_ ? u - cf_.getU(s) : u;
}
double GearMesh::rel2Dot(const SimTK::State& s) const {
  const double u = c2_.getU(s);
  return geom_.gear2_absolute && !frame_is_ground_ ? u - cf_.getU(s) : u;
}

double GearMesh::calcMeshCycle(const SimTK::State& s) const {
  return meshCycle(geom_, rel1(s));
}

double GearMesh::calcDeflection(const SimTK::State& s) const {
  return deflection(law_, geom_, rel1(s), rel2(s));
}

double GearMesh::calcDeflectionRate(const SimTK::State& s) const {
  return deflectionRate(law_, geom_, rel1(s), rel1Dot(s), rel2Dot(s));
}

double GearMesh::calcStiffness(const SimTK::State& s) const {
  return law_.stiffness(calcMeshCycle(s));
}

double GearMesh::calcMeshForce(const SimTK::State& s) const {
  const MeshKinematics m = meshKinematics(law_, geom_, rel1(s), rel2(s), rel1Dot(s), rel2Dot(s));
  return law_.force(m.delta, m.delta_dot, m.xi);
}

double GearMesh::calcDissipatedPower(const SimTK::State& s) const {
  const double r1 = rel1(s);
  const double delta = deflection(law_, geom_, r1, rel2(s));
  if (!law_.inContact(delta)) return 0.0;
  return law_.dissipatedPower(delta, deflectionRate(law_, geom_, r1, rel1Dot(s), rel2Dot(s)));
}

void GearMesh::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                         SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  const double F = calcMeshForce(s);
  if (form_ == MeshForceForm::Generalized) {
    // -dV/dq of the deflection's linear form.
    c1_.applyMobilityForce(s, -F * geom_.r_b1, mobilityForces);
    c2_.applyMobilityForce(s, -F * sign2() * geom_.r_b2, mobilityForces);
    if (!frame_is_ground_) {
      double on_frame = 0;
      if (geom_.gear1_absolute) on_frame += F * geom_.r_b1;
      if (geom_.gear2_absolute) on_frame += F * sign2() * geom_.r_b2;
      cf_.applyMobilityForce(s, on_frame, mobilityForces);
    }
    return;
  }
  // Spatial form: equal and opposite forces at the tangent points of the line of action.
  const SimTK::Vec2 d12 = geom_.c_2 - geom_.c_1;
  const double phi = std::atan2(d12[1], d12[0]);
  const double a = geom_.internal ? phi + geom_.alpha : phi - geom_.alpha;
  const SimTK::Vec2 n = unit(a);
  const SimTK::Vec2 t1 = geom_.c_1 + geom_.r_b1 * n;
  const SimTK::Vec2 t2 = geom_.internal ? geom_.c_2 + geom_.r_b2 * n : geom_.c_2 - geom_.r_b2 * n;
  const SimTK::Vec2 dir = unit(a - 0.5 * kPi);
  const double qf = frame_is_ground_ ? 0.0 : cf_.getQ(s);
  const SimTK::Rotation R_GF(qf, SimTK::ZAxis);
  const SimTK::Vec3 p1_G = R_GF * SimTK::Vec3(t1[0], t1[1], 0);
  const SimTK::Vec3 p2_G = R_GF * SimTK::Vec3(t2[0], t2[1], 0);
  const SimTK::Vec3 f_G = R_GF * SimTK::Vec3(F * dir[0], F * dir[1], 0);
  const SimTK::Transform& X1 = gear1_.getBodyTransform(s);
  const SimTK::Transform& X2 = gear2_.getBodyTransform(s);
  gear1_.applyForceToBodyPoint(s, ~X1 * p1_G, f_G, bodyForces);
  gear2_.applyForceToBodyPoint(s, ~X2 * p2_G, -f_G, bodyForces);
}

SimTK::Real GearMesh::calcPotentialEnergy(const SimTK::State& s) const {
  return law_.energy(calcDeflection(s), calcMeshCycle(s));
}

}  // namespace shearer
