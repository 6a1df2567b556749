#include "analysis/modal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "forces/constants.h"
#include "model/gear_geometry.h"

namespace shearer {
namespace {

/// Interval boundaries closer than this (cycles) are one boundary.
constexpr double kBoundaryMerge = 1e-12;

/// One linear spring of the torsional model: stored energy 0.5 k (g . q)^2.
struct Spring {
  double k = 0;       ///< N/m or N m/rad
  double c = 0;       ///< damping in parallel, N s/m or N m s/rad
  Eigen::VectorXd g;  ///< deflection gradient over the mobilities, m/rad or rad/rad
};

enum class Contact { Single, Double, Mean };

int qIndex(const SimTK::MobilizedBody& b, const SimTK::State& s) {
  return static_cast<int>(b.getFirstQIndex(s));
}

const SimTK::MobilizedBody& bodyOf(const DriveTrain& t, const std::string& link) {
  const Model& m = t.getModel();
  if (link == m.motor.body.link) return t.getMotorBody();
  if (link == m.planetary.sun.link) return t.getSunBody();
  if (link == m.planetary.carrier.link) return t.getCarrierBody();
  if (link == m.planetary.ring.link) return t.getRingBody();
  if (link == m.drum.body.link) return t.getDrumBody();
  for (std::size_t i = 0; i < m.shafts.size(); ++i)
    if (m.shafts[i].link == link) return t.getStageBodies().at(i);
  throw std::invalid_argument("modal analysis: no body for link '" + link + "'");
}

// The stiffness of a mesh in a contact condition: single and double contact are the
// rectangular law's k_single and k_double, and the least and the largest stiffness over a
// cycle of the tooth-geometry law; the mean is the mean over a cycle.
double contactStiffness(const GearMeshLaw& law, Contact c) {
  if (c == Contact::Single) return law.k_single;
  if (c == Contact::Double) return law.k_double;
  return law.meanStiffness();
}

bool isMean(const MeshCondition& c) {
  return c.sp_double.empty() && c.rp_double.empty();
}

bool allEqual(const MeshCondition& c, bool v) {
  if (isMean(c)) return false;
  for (bool b : c.sp_double)
    if (b != v) return false;
  for (bool b : c.rp_double)
    if (b != v) return false;
  return true;
}

/// Contact of the explicit stage meshes in a condition: they follow a uniform condition and
/// sit at the mean otherwise (their mesh cycle is not the planetary one).
Contact stageContact(const MeshCondition& c) {
  if (c.at_position) return Contact::Mean;
  if (allEqual(c, false)) return Contact::Single;
  if (allEqual(c, true)) return Contact::Double;
  return Contact::Mean;
}

Contact planetaryContact(const MeshCondition& c, const std::vector<bool>& states, int n) {
  if (isMean(c)) return Contact::Mean;
  if (static_cast<int>(states.size()) <= n)
    throw std::invalid_argument("meshing condition '" + c.name + "': no state for planet " +
                                std::to_string(n + 1));
  return states[n] ? Contact::Double : Contact::Single;
}

void addMeshGradient(Eigen::VectorXd& g, const GearMeshGeometry& ge, int q1, int q2, int q_frame) {
  const double s2 = ge.internal ? -1.0 : 1.0;
  g[q1] += ge.r_b1;
  if (q_frame >= 0 && ge.gear1_absolute) g[q_frame] -= ge.r_b1;
  g[q2] += s2 * ge.r_b2;
  if (q_frame >= 0 && ge.gear2_absolute) g[q_frame] -= s2 * ge.r_b2;
}

/// The ring support's damping as built, N m s/rad: minus its torque at unit ring speed.
double ringSupportDamping(const DriveTrain& t, const SimTK::State& s) {
  SimTK::State st = s;
  st.updQ() = 0;
  st.updU() = 0;
  t.getRingBody().setOneU(st, 0, 1.0);
  t.getSystem().realize(st, SimTK::Stage::Velocity);
  return -t.getRingSupport().calcTorque(st);
}

std::vector<Spring> springs(const DriveTrain& t, const SimTK::State& s, const MeshCondition& c) {
  const Model& m = t.getModel();
  const int n_q = s.getNQ();
  std::vector<Spring> out;
  auto shaft = [&](const ShaftCoupling& sc, const ShaftParams& p) {
    Spring sp;
    sp.k = sc.getLaw().k;
    sp.c = sc.getLaw().c;
    sp.g = Eigen::VectorXd::Zero(n_q);
    sp.g[qIndex(bodyOf(t, p.from), s)] += 1.0;
    sp.g[qIndex(bodyOf(t, p.to), s)] -= sc.getLaw().ratio;
    out.push_back(sp);
  };
  shaft(t.getInputShaft(), m.input_shaft);
  shaft(t.getOutputShaft(), m.output_shaft);
  Spring ring;
  ring.k = m.planetary.k_r;
  ring.c = ringSupportDamping(t, s);
  ring.g = Eigen::VectorXd::Zero(n_q);
  ring.g[qIndex(t.getRingBody(), s)] = 1.0;
  out.push_back(ring);
  const int qc = qIndex(t.getCarrierBody(), s);
  for (int n = 0; n < t.getNumPlanets(); ++n) {
    const int qp = qIndex(t.getPlanetBody(n), s);
    for (const bool internal : {false, true}) {
      const GearMesh& mesh = internal ? t.getRingPlanetMesh(n) : t.getSunPlanetMesh(n);
      const SimTK::MobilizedBody& gear1 = internal ? t.getRingBody() : t.getSunBody();
      Spring sp;
      sp.k = c.at_position
                 ? (internal ? c.rp_k : c.sp_k).at(n)
                 : contactStiffness(mesh.getLaw(),
                                    planetaryContact(c, internal ? c.rp_double : c.sp_double, n));
      sp.c = mesh.getLaw().c;
      sp.g = Eigen::VectorXd::Zero(n_q);
      addMeshGradient(sp.g, mesh.getGeometry(), qIndex(gear1, s), qp, qc);
      out.push_back(sp);
    }
  }
  for (std::size_t j = 0; j < t.getStageMeshes().size(); ++j) {
    const GearMesh& mesh = *t.getStageMeshes()[j];
    const SpurStageParams& st = m.stages.at(j);
    Spring sp;
    sp.k = contactStiffness(mesh.getLaw(), stageContact(c));
    sp.c = mesh.getLaw().c;
    sp.g = Eigen::VectorXd::Zero(n_q);
    addMeshGradient(sp.g, mesh.getGeometry(), qIndex(bodyOf(t, st.driver), s),
                    qIndex(bodyOf(t, st.driven), s), -1);
    out.push_back(sp);
  }
  return out;
}

Eigen::MatrixXd stiffnessOf(const std::vector<Spring>& sp, int n) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (const Spring& s : sp) K += s.k * s.g * s.g.transpose();
  return K;
}

Eigen::MatrixXd dampingOf(const std::vector<Spring>& sp, int n) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (const Spring& s : sp) C += s.c * s.g * s.g.transpose();
  return C;
}

/// Index of the first spring of planet n in springs(): input shaft, output shaft and ring
/// support come first, then sun-planet and ring-planet mesh of each planet.
constexpr int kFirstMeshSpring = 3;

/// Names of the coordinates, which of them are planets and which sit on the motor-sun shaft,
/// in mobility order.
void coordinateNames(const DriveTrain& t, const SimTK::State& s, std::vector<std::string>& names,
                     std::vector<bool>& planet, std::vector<bool>& drive_shaft) {
  const int n_q = s.getNQ();
  names.assign(n_q, "");
  planet.assign(n_q, false);
  drive_shaft.assign(n_q, false);
  names[qIndex(t.getMotorBody(), s)] = "theta_m";
  drive_shaft[qIndex(t.getMotorBody(), s)] = true;
  for (std::size_t i = 0; i < t.getStageBodies().size(); ++i) {
    names[qIndex(t.getStageBodies()[i], s)] = "theta_" + t.getModel().shafts.at(i).link;
    drive_shaft[qIndex(t.getStageBodies()[i], s)] = true;
  }
  names[qIndex(t.getSunBody(), s)] = "theta_s";
  drive_shaft[qIndex(t.getSunBody(), s)] = true;
  names[qIndex(t.getCarrierBody(), s)] = "theta_c";
  for (int n = 0; n < t.getNumPlanets(); ++n) {
    names[qIndex(t.getPlanetBody(n), s)] = "theta_p" + std::to_string(n + 1);
    planet[qIndex(t.getPlanetBody(n), s)] = true;
  }
  names[qIndex(t.getRingBody(), s)] = "theta_r";
  names[qIndex(t.getDrumBody(), s)] = "theta_d";
  for (const std::string& nm : names)
    if (nm.empty()) throw std::logic_error("modal analysis: a mobility has no name");
}

std::vector<ModeInfo> describeModes(const EigenModes& e, const Eigen::MatrixXd& M,
                                    const std::vector<std::string>& names,
                                    const std::vector<bool>& planet,
                                    const std::vector<bool>& drive_shaft, double rigid_hz) {
  std::vector<ModeInfo> out;
  const int n = static_cast<int>(names.size());
  for (int j = 0; j < e.f_hz.size(); ++j) {
    ModeInfo mi;
    mi.f_hz = e.f_hz[j];
    Eigen::VectorXd phi = e.shapes.col(j);
    Eigen::Index i_max = 0;
    phi.cwiseAbs().maxCoeff(&i_max);
    phi /= phi[i_max];
    mi.shape.assign(phi.data(), phi.data() + n);
    Eigen::VectorXd share = M.diagonal().cwiseProduct(phi.cwiseAbs2());
    share /= share.sum();
    mi.kinetic_share.assign(share.data(), share.data() + n);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return share[a] > share[b]; });
    for (int i : order)
      if (share[i] >= kDominantShare) mi.dominant.push_back(names[i]);
    double s_planet = 0, s_drive = 0;
    for (int i = 0; i < n; ++i) {
      if (planet[i]) s_planet += share[i];
      if (drive_shaft[i]) s_drive += share[i];
    }
    if (mi.f_hz < rigid_hz)
      mi.kind = "rigid";
    else if (s_planet >= kPlanetModeShare)
      mi.kind = "planet";
    else if (s_drive > kDriveShaftShare)
      mi.kind = "drive-shaft";
    else
      mi.kind = "rotational";
    out.push_back(mi);
  }
  return out;
}

/// K by finite differences on a system built for the condition.
Eigen::MatrixXd fdStiffness(const Model& model, const ModalOptions& o, const MeshCondition& c) {
  if (isMean(c)) {
    DriveTrain t(model, modalBuildOptions(o.mesh_form, false));
    SimTK::State s = t.makeState();
    return calcStiffnessFD(t.getSystem(), s, o.fd_step);
  }
  Model m = model;
  auto freeze = [](MeshParams& mp, double eps, const tvms::GearPair& pair, Contact contact) {
    mp.k_single = mp.k_double = contactStiffness(gearMeshLaw(mp, eps, pair, true), contact);
    mp.shape = StiffnessShape::Rectangular;
  };
  const Contact stage = stageContact(c);
  for (SpurStageParams& st : m.stages)
    freeze(st.mesh, contactRatioExternal(st.module, st.z_1, st.z_2, st.alpha, st.addendum),
           stagePair(st), stage);
  if (stage != Contact::Mean) {
    // Uniform condition: every planetary mesh frozen at that contact, position irrelevant.
    const PlanetaryGeometry g = planetaryGeometry(m.planetary);
    freeze(m.planetary.sun_planet, g.eps_sp, sunPlanetPair(m.planetary), stage);
    freeze(m.planetary.ring_planet, g.eps_rp, ringPlanetPair(m.planetary), stage);
    DriveTrain t(m, modalBuildOptions(o.mesh_form, true));
    SimTK::State s = t.makeState();
    return calcStiffnessFD(t.getSystem(), s, o.fd_step);
  }
  if (c.tau < 0)
    throw std::invalid_argument("meshing condition '" + c.name +
                                "': the finite-difference stiffness needs a mesh-cycle position");
  DriveTrain t(m, modalBuildOptions(o.mesh_form, true));
  SimTK::State s = t.makeState();
  setMeshCyclePosition(t, s, c.tau);
  t.getSystem().realize(s, SimTK::Stage::Position);
  // A position condition is whatever the meshes give at tau.
  if (c.at_position) return calcStiffnessFD(t.getSystem(), s, o.fd_step);
  for (int n = 0; n < t.getNumPlanets(); ++n) {
    const GearMeshLaw& ls = t.getSunPlanetMesh(n).getLaw();
    const GearMeshLaw& lr = t.getRingPlanetMesh(n).getLaw();
    // A rectangular mesh must be in the condition's contact state at tau; a tooth-geometry
    // mesh takes its stiffness at that position.
    const bool sp_off = ls.k_pair.empty() && t.getSunPlanetMesh(n).calcStiffness(s) !=
                                                 (c.sp_double.at(n) ? ls.k_double : ls.k_single);
    const bool rp_off = lr.k_pair.empty() && t.getRingPlanetMesh(n).calcStiffness(s) !=
                                                 (c.rp_double.at(n) ? lr.k_double : lr.k_single);
    if (sp_off || rp_off)
      throw std::logic_error("meshing condition '" + c.name + "': the meshes at tau = " +
                             std::to_string(c.tau) + " are not in this contact state");
  }
  return calcStiffnessFD(t.getSystem(), s, o.fd_step);
}

std::string contactString(const std::vector<bool>& v) {
  std::string s;
  for (bool b : v) s += b ? 'D' : 'S';
  return s;
}

}  // namespace

BuildOptions modalBuildOptions(MeshForceForm form, bool switching) {
  BuildOptions b;
  b.mesh_form = form;
  b.load = LoadKind::None;
  b.damping = false;
  b.profile_error = false;
  b.switching = switching;
  b.drive = false;
  return b;
}

std::vector<MeshCondition> meshConditions(const Model& model, bool combinations) {
  const PlanetaryParams& p = model.planetary;
  const PlanetaryGeometry g = planetaryGeometry(p);
  const int N = p.N;
  // Mesh n is double-tooth on [frac(-gamma), frac(-gamma) + eps - 1) (mod 1) of tau.
  auto isDouble = [](double tau, double gamma, double eps) {
    return frac(tau + gamma) < eps - 1.0;
  };
  std::vector<double> cuts{0.0};
  auto addCuts = [&](double gamma, double eps) {
    cuts.push_back(frac(-gamma));
    if (eps > 1.0 && eps < 2.0) cuts.push_back(frac(eps - 1.0 - gamma));
  };
  for (int n = 0; n < N; ++n) {
    addCuts(g.gamma_s[n], g.eps_sp);
    addCuts(g.gamma_r[n], g.eps_rp);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(1.0);

  MeshCondition single, dbl, mean;
  single.name = "single";
  single.sp_double.assign(N, false);
  single.rp_double.assign(N, false);
  dbl.name = "double";
  dbl.sp_double.assign(N, true);
  dbl.rp_double.assign(N, true);
  mean.name = "mean";
  std::vector<MeshCondition> mixes;
  std::vector<double> longest_single{0}, longest_double{0};
  std::vector<double> longest_mix;
  auto record = [](MeshCondition& c, double& longest, double a, double b) {
    c.cycle_fraction += b - a;
    if (b - a > longest) {
      longest = b - a;
      c.tau = 0.5 * (a + b);
    }
  };
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (b - a < kBoundaryMerge) continue;
    const double mid = 0.5 * (a + b);
    std::vector<bool> sp(N), rp(N);
    for (int n = 0; n < N; ++n) {
      sp[n] = isDouble(mid, g.gamma_s[n], g.eps_sp);
      rp[n] = isDouble(mid, g.gamma_r[n], g.eps_rp);
    }
    if (sp == single.sp_double && rp == single.rp_double) {
      record(single, longest_single[0], a, b);
      continue;
    }
    if (sp == dbl.sp_double && rp == dbl.rp_double) {
      record(dbl, longest_double[0], a, b);
      continue;
    }
    std::size_t k = 0;
    while (k < mixes.size() && !(mixes[k].sp_double == sp && mixes[k].rp_double == rp)) ++k;
    if (k == mixes.size()) {
      MeshCondition c;
      c.name = "mix" + std::to_string(k + 1);
      c.sp_double = sp;
      c.rp_double = rp;
      mixes.push_back(c);
      longest_mix.push_back(0);
    }
    record(mixes[k], longest_mix[k], a, b);
  }
  std::vector<MeshCondition> out{single, dbl, mean};
  if (combinations) out.insert(out.end(), mixes.begin(), mixes.end());
  return out;
}

std::string shortestDecimal(double x) {
  // The fewest significant digits that read back as x: distinct values get distinct text.
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

MeshCondition phaseCondition(const Model& model, double tau) {
  if (!(tau >= 0.0 && tau < 1.0))
    throw std::invalid_argument("mesh-cycle position tau must be in [0, 1) cycles, got " +
                                std::to_string(tau));
  const PlanetaryParams& p = model.planetary;
  const PlanetaryGeometry g = planetaryGeometry(p);
  const GearMeshLaw ls = gearMeshLaw(p.sun_planet, g.eps_sp, sunPlanetPair(p), true);
  const GearMeshLaw lr = gearMeshLaw(p.ring_planet, g.eps_rp, ringPlanetPair(p), true);
  MeshCondition c;
  c.name = "tau" + shortestDecimal(tau);
  c.at_position = true;
  c.tau = tau;
  for (int n = 0; n < p.N; ++n) {
    const double xs = tau + g.gamma_s[n], xr = tau + g.gamma_r[n];
    c.sp_k.push_back(ls.stiffness(xs));
    c.rp_k.push_back(lr.stiffness(xr));
    c.sp_double.push_back(frac(xs) < g.eps_sp - 1.0);
    c.rp_double.push_back(frac(xr) < g.eps_rp - 1.0);
  }
  return c;
}

void setMeshCyclePosition(const DriveTrain& train, SimTK::State& s, double tau) {
  const Model& m = train.getModel();
  const PlanetaryParams& p = m.planetary;
  s.updQ() = 0;
  s.updU() = 0;
  const double th_c = kTwoPi * tau / p.z_r;
  const double th_s = th_c + kTwoPi * tau / p.z_s;
  train.getCarrierBody().setOneQ(s, 0, th_c);
  train.getSunBody().setOneQ(s, 0, th_s);
  for (int n = 0; n < train.getNumPlanets(); ++n)
    train.getPlanetBody(n).setOneQ(s, 0, -kTwoPi * tau / p.z_p);
  if (m.input_shaft.from == m.motor.body.link && m.input_shaft.to == p.sun.link)
    train.getMotorBody().setOneQ(s, 0, m.input_shaft.ratio * th_s);
  if (m.output_shaft.from == p.carrier.link && m.output_shaft.to == m.drum.body.link)
    train.getDrumBody().setOneQ(s, 0, th_c / m.output_shaft.ratio);
}

Eigen::MatrixXd calcMassMatrix(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) {
  SimTK::Matrix Ms;
  matter.calcM(s, Ms);
  Eigen::MatrixXd M(Ms.nrow(), Ms.ncol());
  for (int i = 0; i < Ms.nrow(); ++i)
    for (int j = 0; j < Ms.ncol(); ++j) M(i, j) = Ms(i, j);
  return M;
}

Eigen::VectorXd calcGeneralizedForces(const SimTK::MultibodySystem& system, const SimTK::State& s) {
  SimTK::State st = s;
  system.realize(st, SimTK::Stage::Dynamics);
  SimTK::Vector f;
  system.getMatterSubsystem().multiplyBySystemJacobianTranspose(
      st, system.getRigidBodyForces(st, SimTK::Stage::Dynamics), f);
  f += system.getMobilityForces(st, SimTK::Stage::Dynamics);
  Eigen::VectorXd out(f.size());
  for (int i = 0; i < f.size(); ++i) out[i] = f[i];
  return out;
}

Eigen::MatrixXd calcStiffnessFD(const SimTK::MultibodySystem& system, const SimTK::State& s,
                                double h) {
  if (!(h > 0)) throw std::invalid_argument("finite-difference step h must be > 0 rad");
  const int n = s.getNQ();
  if (s.getNU() != n)
    throw std::invalid_argument("finite-difference stiffness needs one q per mobility");
  Eigen::MatrixXd K(n, n);
  for (int j = 0; j < n; ++j) {
    SimTK::State sp = s, sm = s;
    sp.updQ()[j] += h;
    sm.updQ()[j] -= h;
    K.col(j) = -(calcGeneralizedForces(system, sp) - calcGeneralizedForces(system, sm)) / (2 * h);
  }
  return 0.5 * (K + K.transpose());
}

Eigen::MatrixXd calcAnalyticStiffness(const DriveTrain& train, const SimTK::State& s,
                                      const MeshCondition& condition) {
  return stiffnessOf(springs(train, s, condition), s.getNQ());
}

Eigen::MatrixXd calcAnalyticDamping(const DriveTrain& train, const SimTK::State& s,
                                    const MeshCondition& condition) {
  return dampingOf(springs(train, s, condition), s.getNQ());
}

std::vector<LinearOutput> linearOutputs(const DriveTrain& t, const SimTK::State& s,
                                        const MeshCondition& condition) {
  const int n_q = s.getNQ();
  const std::vector<Spring> sp = springs(t, s, condition);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n_q);
  std::vector<LinearOutput> out;
  auto acceleration = [&](const std::string& name, const SimTK::MobilizedBody& b) {
    LinearOutput o{name, zero, zero, zero};
    o.c_a[qIndex(b, s)] = 1.0;
    out.push_back(o);
  };
  auto force = [&](const std::string& name, const Spring& spring, double scale) {
    out.push_back({name, scale * spring.k * spring.g, scale * spring.c * spring.g, zero});
  };
  acceleration("alpha_d_rad_s2", t.getDrumBody());
  acceleration("alpha_s_rad_s2", t.getSunBody());
  force("T_sun_Nm", sp[0], t.getInputShaft().getLaw().ratio);
  force("T_cd_Nm", sp[1], 1.0);
  force("T_ring_Nm", sp[2], -1.0);
  for (int n = 0; n < t.getNumPlanets(); ++n)
    force("F_sp" + std::to_string(n + 1) + "_N", sp[kFirstMeshSpring + 2 * n], 1.0);
  for (int n = 0; n < t.getNumPlanets(); ++n)
    force("F_rp" + std::to_string(n + 1) + "_N", sp[kFirstMeshSpring + 2 * n + 1], 1.0);
  return out;
}

std::vector<std::vector<double>> modalOutputAmplitudes(const EigenModes& e,
                                                       const std::vector<LinearOutput>& outputs) {
  std::vector<std::vector<double>> y(e.f_hz.size(), std::vector<double>(outputs.size()));
  for (int j = 0; j < e.f_hz.size(); ++j) {
    const double w2 = std::pow(kTwoPi * e.f_hz[j], 2);
    const Eigen::VectorXd phi = e.shapes.col(j);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const double in_phase = outputs[o].c_q.dot(phi) - w2 * outputs[o].c_a.dot(phi);
      const double quadrature = std::sqrt(w2) * outputs[o].c_v.dot(phi);
      y[j][o] =
          quadrature == 0.0 ? in_phase : std::copysign(std::hypot(in_phase, quadrature), in_phase);
    }
  }
  return y;
}

ConditionParticipation modalParticipation(const EigenModes& e, const Eigen::MatrixXd& C,
                                          const std::vector<LinearOutput>& outs,
                                          const MeshCondition& condition, double rigid_hz) {
  const Eigen::MatrixXd Cm = e.shapes.transpose() * C * e.shapes;
  ConditionParticipation p;
  p.condition = condition;
  p.per_unit_coordinate = modalOutputAmplitudes(e, outs);
  const int n = static_cast<int>(e.f_hz.size());
  for (int j = 0; j < n; ++j) {
    const double w = kTwoPi * e.f_hz[j];
    const bool rigid = e.f_hz[j] < rigid_hz;
    p.f_hz.push_back(e.f_hz[j]);
    p.zeta.push_back(rigid ? 0.0 : Cm(j, j) / (2.0 * w));
    double coupling = 0;
    for (int i = 0; i < n; ++i) {
      if (i == j || rigid || e.f_hz[i] < rigid_hz) continue;
      const double wi = kTwoPi * e.f_hz[i];
      coupling = std::max(coupling, std::abs(Cm(i, j)) / (2.0 * std::sqrt(w * wi)));
    }
    p.zeta_coupling.push_back(coupling);
    std::vector<double> per_j(outs.size(), 0.0);
    if (!rigid)
      for (std::size_t o = 0; o < outs.size(); ++o)
        per_j[o] = std::abs(p.per_unit_coordinate[j][o]) * std::sqrt(2.0) / w;
    p.per_root_joule.push_back(per_j);
  }
  return p;
}

ParticipationResult analyzeParticipation(const Model& model, bool combinations) {
  ParticipationResult r;
  // Undamped train for M and K, as analyzeModes(); a damped twin for C.
  DriveTrain base(model, modalBuildOptions(MeshForceForm::Generalized, true));
  BuildOptions damped_options = modalBuildOptions(MeshForceForm::Generalized, true);
  damped_options.damping = true;
  DriveTrain damped(model, damped_options);
  SimTK::State s = base.makeState();
  base.getSystem().realize(s, SimTK::Stage::Position);
  SimTK::State sd = damped.makeState();
  damped.getSystem().realize(sd, SimTK::Stage::Position);
  const Eigen::MatrixXd M = calcMassMatrix(base.getMatterSubsystem(), s);
  std::vector<bool> planet, drive_shaft;
  coordinateNames(base, s, r.coordinates, planet, drive_shaft);
  const double rigid_hz = ModalOptions{}.rigid_threshold_hz;
  for (const MeshCondition& c : meshConditions(model, combinations)) {
    const EigenModes e = solveModes(calcAnalyticStiffness(base, s, c), M);
    const std::vector<LinearOutput> outs = linearOutputs(damped, sd, c);
    if (r.outputs.empty())
      for (const LinearOutput& o : outs) r.outputs.push_back(o.name);
    r.conditions.push_back(
        modalParticipation(e, calcAnalyticDamping(damped, sd, c), outs, c, rigid_hz));
  }
  return r;
}

double participationDb(const ConditionParticipation& c, int mode, int output) {
  double top = 0;
  for (std::size_t j = 0; j < c.per_root_joule.size(); ++j)
    top = std::max(top, c.per_root_joule[j].at(output));
  const double v = c.per_root_joule.at(mode).at(output);
  if (!(top > 0) || !(v > 0)) return -INFINITY;
  return 20.0 * std::log10(v / top);
}

EigenModes solveModes(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Ks, M);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("modal analysis: the generalized eigensolver failed");
  EigenModes e;
  e.f_hz.resize(es.eigenvalues().size());
  for (int j = 0; j < e.f_hz.size(); ++j)
    e.f_hz[j] = std::sqrt(std::max(0.0, es.eigenvalues()[j])) / kTwoPi;
  e.shapes = es.eigenvectors();
  return e;
}

ModalResult analyzeModes(const Model& model, const ModalOptions& o) {
  ModalResult r;
  r.conditions = meshConditions(model, o.combinations);
  for (double tau : o.phases) r.conditions.push_back(phaseCondition(model, tau));
  DriveTrain base(model, modalBuildOptions(o.mesh_form, true));
  SimTK::State s = base.makeState();
  base.getSystem().realize(s, SimTK::Stage::Position);
  const Eigen::MatrixXd M = calcMassMatrix(base.getMatterSubsystem(), s);
  std::vector<bool> planet, drive_shaft;
  coordinateNames(base, s, r.coordinates, planet, drive_shaft);
  for (const MeshCondition& c : r.conditions) {
    const Eigen::MatrixXd K = o.stiffness == StiffnessMethod::Analytic
                                  ? calcAnalyticStiffness(base, s, c)
                                  : fdStiffness(model, o, c);
    r.modes.push_back(describeModes(solveModes(K, M), M, r.coordinates, planet, drive_shaft,
                                    o.rigid_threshold_hz));
  }
  return r;
}

std::string formatFrequencyTable(const ModalResult& r) {
  std::ostringstream os;
  std::vector<int> width;
  for (const MeshCondition& c : r.conditions)
    width.push_back(std::max<int>(9, static_cast<int>(c.name.size()) + 2));
  // Kind column: the distinct kinds of the mode number over the conditions.
  const std::size_t n_modes = r.modes.empty() ? 0 : r.modes[0].size();
  std::vector<std::string> kinds(n_modes);
  std::size_t kind_width = 4;
  for (std::size_t j = 0; j < n_modes; ++j) {
    std::vector<std::string> seen;
    for (const auto& modes : r.modes)
      if (std::find(seen.begin(), seen.end(), modes.at(j).kind) == seen.end())
        seen.push_back(modes[j].kind);
    for (const std::string& k : seen) kinds[j] += (kinds[j].empty() ? "" : "/") + k;
    kind_width = std::max(kind_width, kinds[j].size());
  }
  os << "Natural frequencies, Hz, per meshing condition\n";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-5s %-*s", "mode", static_cast<int>(kind_width), "kind");
  os << buf;
  for (std::size_t c = 0; c < r.conditions.size(); ++c) {
    std::snprintf(buf, sizeof buf, "%*s", width[c], r.conditions[c].name.c_str());
    os << buf;
  }
  os << "\n";
  for (std::size_t j = 0; j < n_modes; ++j) {
    std::snprintf(buf, sizeof buf, "%-5zu %-*s", j, static_cast<int>(kind_width), kinds[j].c_str());
    os << buf;
    for (std::size_t c = 0; c < r.conditions.size(); ++c) {
      std::snprintf(buf, sizeof buf, "%*.1f", width[c], r.modes[c].at(j).f_hz);
      os << buf;
    }
    os << "\n";
  }
  os << "Conditions (S single-, D double-tooth contact, planets 1..N; share of one mesh "
        "cycle):\n";
  for (const MeshCondition& c : r.conditions) {
    if (isMean(c)) {
      os << "  " << c.name << ": every mesh at its duty-cycle mean stiffness\n";
      continue;
    }
    if (c.at_position) {
      os << "  " << c.name << ": every mesh at its stiffness at mesh-cycle position " << c.tau
         << ", sun-planet";
      for (double k : c.sp_k) {
        std::snprintf(buf, sizeof buf, " %.4g", k);
        os << buf;
      }
      os << " N/m, ring-planet";
      for (double k : c.rp_k) {
        std::snprintf(buf, sizeof buf, " %.4g", k);
        os << buf;
      }
      os << " N/m\n";
      continue;
    }
    std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * c.cycle_fraction);
    os << "  " << c.name << ": sun-planet " << contactString(c.sp_double) << ", ring-planet "
       << contactString(c.rp_double) << ", " << buf << "\n";
  }
  return os.str();
}

double meshFrequencyHz(const Model& model, double w_d) {
  return model.planetary.z_r * std::abs(model.output_shaft.ratio * w_d) / kTwoPi;
}

std::vector<CampbellCrossing> campbellCrossings(const ModalResult& r, const Model& model,
                                                const std::vector<std::string>& conditions,
                                                double w_lo, double w_hi, int k1, int k2) {
  if (k1 < 1 || k2 < k1) throw std::invalid_argument("Campbell orders k1..k2 need 1 <= k1 <= k2");
  const double per_w = meshFrequencyHz(model, 1.0);
  std::vector<CampbellCrossing> out;
  for (const std::string& name : conditions) {
    std::size_t c = 0;
    while (c < r.conditions.size() && r.conditions[c].name != name) ++c;
    if (c == r.conditions.size())
      throw std::invalid_argument("Campbell diagram: no meshing condition '" + name + "'");
    for (std::size_t j = 0; j < r.modes[c].size(); ++j) {
      const ModeInfo& mi = r.modes[c][j];
      if (mi.kind == "rigid") continue;
      for (int k = k1; k <= k2; ++k) {
        const double w = mi.f_hz / (k * per_w);
        if (w >= w_lo && w <= w_hi) out.push_back({static_cast<int>(j), name, k, mi.f_hz, w});
      }
    }
  }
  return out;
}

std::vector<RidgeMatch> matchRidges(const ModalResult& r, const std::vector<double>& ridge_freqs_hz,
                                    double f_mesh_hz, double tolerance_rel) {
  std::vector<RidgeMatch> out;
  for (double fr : ridge_freqs_hz) {
    RidgeMatch m;
    m.f_ridge = fr;
    m.mesh_order = f_mesh_hz > 0 ? static_cast<int>(std::lround(fr / f_mesh_hz)) : 0;
    double best = INFINITY;
    std::string best_c;
    int best_j = -1;
    for (std::size_t c = 0; c < r.conditions.size(); ++c)
      for (std::size_t j = 0; j < r.modes[c].size(); ++j) {
        const ModeInfo& mi = r.modes[c][j];
        if (mi.kind == "rigid" || !(mi.f_hz > 0)) continue;
        const double err = std::abs(fr - mi.f_hz) / mi.f_hz;
        if (err < best) {
          best = err;
          best_c = r.conditions[c].name;
          best_j = static_cast<int>(j);
          m.f_mode = mi.f_hz;
        }
      }
    m.relative_error = best_j >= 0 ? best : 0.0;
    if (best_j >= 0 && best <= tolerance_rel) {
      m.condition = best_c;
      m.mode_index = best_j;
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace shearer
