#include "reference/reference_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/constants.h"
#include "model/gear_geometry.h"

namespace shearer::reference {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("shearer::reference::ReferenceModel: " + what);
}

/// Mesh force with the backlash dead band of docs/theory.md section 3.1, N. Writes the deflection
/// past the dead band (m) and whether the flanks touch.
inline double meshForce(double k, double c, double b, double d, double dd, double* d_eff,
                        bool* contact) {
  if (b > 0) {
    const double half = 0.5 * b;
    if (d > half) {
      *d_eff = d - half;
    } else if (d < -half) {
      *d_eff = d + half;
    } else {
      *d_eff = 0;
      *contact = false;
      return 0;
    }
  } else {
    *d_eff = d;
  }
  *contact = true;
  return k * *d_eff + c * dd;
}

/// Rectangular mesh stiffness (docs/theory.md section 3.2) at u = (fractional tooth count) + phase,
/// u in [0, 2): k_double for frac(u) < duty = eps - 1, k_single otherwise. The same rule as
/// GearMeshLaw::stiffness (forces/gear_mesh.h), inlined with one floor per mesh group instead of
/// one per mesh.
inline double rectangular(const MeshParams& m, double duty, double u) {
  if (u >= 1.0) u -= 1.0;
  return u < duty ? m.k_double : m.k_single;
}

}  // namespace

ReferenceModel::ReferenceModel(const Model& model, const Options& opt) : opt_(opt) {
  require(model.stages.empty(),
          "explicit parallel stages (model.stages) are not implemented; lump them into the "
          "motor inertia and input_shaft.ratio");
  const PlanetaryParams& p = model.planetary;
  require(p.sun_planet.shape == StiffnessShape::Rectangular &&
              p.ring_planet.shape == StiffnessShape::Rectangular,
          "the reference integrator implements the rectangular mesh stiffness only (a mesh "
          "has shape=\"geometry\")");
  require(p.N >= 1 && p.N <= kMaxPlanets, "planet count must be 1.." + std::to_string(kMaxPlanets));
  require(static_cast<int>(p.planet_angles.size()) == p.N,
          "planetary.planet_angles must hold one angle per planet");
  require(opt.h > 0, "the step h must be positive");
  require(model.motor.body.J > 0 && p.sun.J > 0 && p.carrier.J > 0 && p.ring.J > 0 &&
              p.planet.J > 0 && model.drum.body.J > 0,
          "every inertia must be positive");
  require(p.planet.mass >= 0, "planet mass must not be negative");
  require(model.input_shaft.ratio > 0, "input_shaft.ratio must be positive");
  require(std::abs(model.output_shaft.ratio - 1.0) < 1e-12, "output_shaft.ratio must be 1");
  require(model.drum.kappa == 0, "the random load fluctuation (drum.kappa) is not modelled");
  require(p.sun_planet.k_single > 0 && p.sun_planet.k_double > 0 && p.ring_planet.k_single > 0 &&
              p.ring_planet.k_double > 0,
          "mesh stiffnesses must be positive");
  require(p.z_s > 0 && p.z_r > 0 && p.module > 0, "tooth numbers and module must be positive");

  N_ = p.N;
  n_ = 5 + N_;
  h_ = opt.h;

  const PlanetaryGeometry g = planetaryGeometry(p);
  J_m_ = model.motor.body.J;
  J_s_ = p.sun.J;
  J_c_ = p.carrier.J;
  J_r_ = p.ring.J;
  J_d_ = model.drum.body.J;
  J_p_ = p.planet.J;
  m_p_ = p.planet.mass;
  r_c_ = g.r_c;
  J_cp_ = J_c_ + N_ * m_p_ * r_c_ * r_c_;

  i_mp_ = model.input_shaft.ratio;
  k_mp_ = model.input_shaft.k;
  c_mp_ = model.input_shaft.c;
  k_cd_ = model.output_shaft.k;
  c_cd_ = model.output_shaft.c;
  k_r_ = p.k_r;
  c_r_ = p.c_r;

  z_s_ = p.z_s;
  z_r_ = p.z_r;
  r_bs_ = g.r_bs;
  r_bp_ = g.r_bp;
  r_br_ = g.r_br;
  eps_sp_ = g.eps_sp;
  eps_rp_ = g.eps_rp;
  ratio_ = g.ratio;
  sp_ = p.sun_planet;
  rp_ = p.ring_planet;
  duty_sp_ = eps_sp_ - 1.0;
  duty_rp_ = eps_rp_ - 1.0;
  k_sp_mean_ = meanMeshStiffness(sp_, eps_sp_);
  k_rp_mean_ = meanMeshStiffness(rp_, eps_rp_);
  if (opt.mesh_damping) {
    c_sp_ = meshDamping(sp_, eps_sp_, J_s_, r_bs_, J_p_, r_bp_);
    c_rp_ = meshDamping(rp_, eps_rp_, J_r_, r_br_, J_p_, r_bp_);
  }
  for (int n = 0; n < N_; ++n) {
    gamma_s_[n] = g.gamma_s[n];
    gamma_r_[n] = g.gamma_r[n];
    // Profile-error phase of each mesh: e = e_a sin(a + b_n), a the carrier-frame tooth angle.
    const double bs = kTwoPi * gamma_s_[n] + sp_.e_phase;
    const double br = kTwoPi * gamma_r_[n] + rp_.e_phase;
    cos_bs_[n] = std::cos(bs);
    sin_bs_[n] = std::sin(bs);
    cos_br_[n] = std::cos(br);
    sin_br_[n] = std::sin(br);
  }

  Kp_ = model.drive.ideal.Kp;
  Ki_ = model.drive.ideal.Ki;
  T_max_ = model.drive.ideal.T_max;

  const DrumParams& d = model.drum;
  D_ = d.D;
  N_l_ = d.N_l;
  m_l_ = d.m_l;
  delayed_ = d.chip_depth == ChipDepthMode::Delayed;
  if (opt.load == Options::Load::Goktan) {
    require(d.D > 0 && d.N_l >= 1 && d.m_l >= 1,
            "the Goktan load needs drum.D > 0, drum.N_l >= 1 and drum.m_l >= 1");
    if (d.position == DrumPosition::Front) {
      phi_u_ = kPi;
    } else {
      const double arg = (1.5 * d.D - d.H) / (0.5 * d.D);
      require(arg >= -1.0 && arg <= 1.0,
              "rear drum: (3 D/2 - H)/(D/2) must lie in [-1, 1] (seam height H vs D)");
      phi_u_ = std::acos(arg);
      require(phi_u_ > 0, "rear drum: engagement angle phi_u is zero (H = D)");
    }
    chip_factor_ = (1.0 - std::cos(phi_u_)) / phi_u_;
    N_c_ = 0.5 * (phi_u_ / kPi) * m_l_;
    const double x = 0.5 * (0.5 * kPi - d.alpha_a) + d.psi;
    require(std::cos(x) > 0, "Goktan angle 0.5 (pi/2 - alpha_a) + psi must be below pi/2");
    goktan_angle_ = std::sin(x) * std::sin(x) / std::cos(x);
  }

  require(opt.history_dt > 0 && opt.history_span > 0,
          "history_dt and history_span must be positive");
  stride_ = std::max(1L, std::lround(opt.history_dt / h_));
  const double dt = stride_ * h_;
  std::size_t cap = 1;
  while (static_cast<double>(cap) < opt.history_span / dt + 2) cap *= 2;
  hist_.resize(cap);
  hist_mask_ = static_cast<std::int64_t>(cap) - 1;

  setSteadyRolling(0.0);
}

double ReferenceModel::goktanTorque(double h_chip) const {
  // Z = 4 pi sigma_t h^2 sin^2(x)/cos(x) per pick; M_d = sum over the N_l lines of
  // Z D N_c / 2, all lines at the pick-tip diameter D.
  const double Z = 2.0 * kTwoPi * opt_.sigma_t * h_chip * h_chip * goktan_angle_;
  return N_l_ * Z * D_ * N_c_ * 0.5;
}

double ReferenceModel::chipAdvance(double theta_d, double X) const {
  // Haul advance since the drum was a pick spacing 2 pi / m_l behind its present angle,
  // interpolated linearly in the drum angle between stored samples (the newest segment ends
  // at the present state).
  const double target = theta_d - kTwoPi / m_l_;
  const std::int64_t first = hist_head_ - hist_size_;
  const std::int64_t last = hist_head_ - 1;
  auto at = [&](std::int64_t k) -> const Sample& { return hist_[k & hist_mask_]; };
  std::int64_t j = std::clamp(cursor_, first, last);
  while (j > first && at(j).theta > target) --j;
  while (j < last && at(j + 1).theta <= target) ++j;
  cursor_ = j;
  const Sample& a = at(j);
  if (a.theta > target) return X - a.X;  // older than the history: use the oldest sample
  double thb = theta_d, Xb = X;
  if (j < last) {
    thb = at(j + 1).theta;
    Xb = at(j + 1).X;
  }
  const double f = std::clamp((target - a.theta) / (thb - a.theta), 0.0, 1.0);
  return X - (a.X + f * (Xb - a.X));
}

void ReferenceModel::evaluate(const StateVec& x, StateVec* dx, Eval* e) const {
  const int n = n_;
  const double th_m = x[kMotor], th_s = x[kSun], th_c = x[kCarrier], th_r = x[kRing],
               th_d = x[kDrum];
  const double w_m = x[n + kMotor], w_s = x[n + kSun], w_c = x[n + kCarrier], w_r = x[n + kRing],
               w_d = x[n + kDrum];
  const double I = x[2 * n];
  const double X = x[2 * n + 1];
  std::array<double, kMaxDof>& Q = e->Q;

  // Couplings (docs/theory.md section 2).
  const double e_ms = th_m - i_mp_ * th_s, de_ms = w_m - i_mp_ * w_s;
  const double T_ms = k_mp_ * e_ms + c_mp_ * de_ms;
  const double e_cd = th_c - th_d, de_cd = w_c - w_d;
  const double T_cd = k_cd_ * e_cd + c_cd_ * de_cd;
  const double T_ring = -(k_r_ * th_r + c_r_ * w_r);

  // Ideal PI drive with clamping and conditional integration.
  double T_m = 0, dI = 0;
  if (opt_.drive) {
    const double err = opt_.w_ref - w_m;
    double T = Kp_ * err + Ki_ * I;
    dI = err;
    if (T_max_ > 0 && std::abs(T) > T_max_) {
      if (err * T > 0) dI = 0;  // would wind further into the limit
      T = std::copysign(T_max_, T);
    }
    T_m = T;
  }

  // Drum load (docs/theory.md section 4).
  double M_d = 0, h_chip = 0;
  if (opt_.load == Options::Load::Constant) {
    M_d = opt_.M_const;
  } else {
    if (delayed_) {
      h_chip = chip_factor_ * std::max(0.0, chipAdvance(th_d, X));
    } else if (w_d > 0) {
      h_chip = chip_factor_ * std::max(0.0, kTwoPi * opt_.v_q / (w_d * m_l_));
    }
    M_d = w_d > 0 ? goktanTorque(h_chip) : 0.0;
  }

  Q[kMotor] = T_m - T_ms;
  Q[kSun] = i_mp_ * T_ms;
  Q[kCarrier] = -T_cd;
  Q[kRing] = T_ring;
  Q[kDrum] = T_cd - M_d;

  double P_damp = c_mp_ * de_ms * de_ms + c_cd_ * de_cd * de_cd + c_r_ * w_r * w_r;
  double P_prof = 0;
  double V = 0.5 * (k_mp_ * e_ms * e_ms + k_cd_ * e_cd * e_cd + k_r_ * th_r * th_r);

  // Gear meshes (docs/theory.md section 3) in the carrier frame. Tooth angles a = z (relative
  // angle); the mesh-cycle coordinate is a / 2 pi plus the planet's phase.
  const double aE = z_s_ * (th_s - th_c), daE = z_s_ * (w_s - w_c);
  const double aI = z_r_ * (th_c - th_r), daI = z_r_ * (w_c - w_r);
  const double uE = frac(aE / kTwoPi), uI = frac(aI / kTwoPi);
  double sE = 0, cE = 0, sI = 0, cI = 0;
  if (opt_.profile_error) {
    sE = std::sin(aE);
    cE = std::cos(aE);
    sI = std::sin(aI);
    cI = std::cos(aI);
  }
  const double gE = r_bs_ * (th_s - th_c), dgE = r_bs_ * (w_s - w_c);
  const double gI = r_br_ * (th_r - th_c), dgI = r_br_ * (w_r - w_c);
  double sumQp = 0;
  for (int k = 0; k < N_; ++k) {
    const double th_p = x[kPlanet0 + k], w_p = x[n + kPlanet0 + k];
    bool contact = true;

    // Sun-planet (external).
    const double kE =
        opt_.switching_stiffness ? rectangular(sp_, duty_sp_, uE + gamma_s_[k]) : k_sp_mean_;
    double eE = 0, deE = 0;
    if (opt_.profile_error) {
      const double s = sE * cos_bs_[k] + cE * sin_bs_[k];
      const double c = cE * cos_bs_[k] - sE * sin_bs_[k];
      eE = sp_.e_a * s;
      deE = sp_.e_a * c * daE;
    }
    const double dE = gE + r_bp_ * th_p - eE;
    const double ddE = dgE + r_bp_ * w_p - deE;
    double effE = 0;
    const double FE = meshForce(kE, c_sp_, sp_.backlash, dE, ddE, &effE, &contact);
    if (contact) P_damp += c_sp_ * ddE * ddE;
    P_prof -= FE * deE;
    V += 0.5 * kE * effE * effE;

    // Ring-planet (internal).
    const double kI =
        opt_.switching_stiffness ? rectangular(rp_, duty_rp_, uI + gamma_r_[k]) : k_rp_mean_;
    double eI = 0, deI = 0;
    if (opt_.profile_error) {
      const double s = sI * cos_br_[k] + cI * sin_br_[k];
      const double c = cI * cos_br_[k] - sI * sin_br_[k];
      eI = rp_.e_a * s;
      deI = rp_.e_a * c * daI;
    }
    const double dI_ = gI - r_bp_ * th_p - eI;
    const double ddI = dgI - r_bp_ * w_p - deI;
    double effI = 0;
    const double FI = meshForce(kI, c_rp_, rp_.backlash, dI_, ddI, &effI, &contact);
    if (contact) P_damp += c_rp_ * ddI * ddI;
    P_prof -= FI * deI;
    V += 0.5 * kI * effI * effI;

    // Generalized forces -F d(delta)/dq.
    Q[kSun] -= FE * r_bs_;
    Q[kRing] -= FI * r_br_;
    Q[kCarrier] += FE * r_bs_ + FI * r_br_;
    const double Qp = -FE * r_bp_ + FI * r_bp_;
    Q[kPlanet0 + k] = Qp;
    sumQp += Qp;

    e->F_sp[k] = FE;
    e->F_rp[k] = FI;
    e->k_sp[k] = kE;
    e->k_rp[k] = kI;
    e->d_sp[k] = dE;
    e->d_rp[k] = dI_;
    e->de_sp[k] = effE;
    e->de_rp[k] = effI;
  }

  // Accelerations from the arrowhead mass matrix: planet rows give a_pn = Q_pn / J_p - a_c;
  // the carrier row then reduces to (J_c + N m_p r_c^2) a_c = Q_c - sum Q_pn.
  std::array<double, kMaxDof>& a = e->a;
  a[kMotor] = Q[kMotor] / J_m_;
  a[kSun] = Q[kSun] / J_s_;
  a[kRing] = Q[kRing] / J_r_;
  a[kDrum] = Q[kDrum] / J_d_;
  a[kCarrier] = (Q[kCarrier] - sumQp) / J_cp_;
  for (int k = 0; k < N_; ++k) a[kPlanet0 + k] = Q[kPlanet0 + k] / J_p_ - a[kCarrier];

  e->M_d = M_d;
  e->h_chip = h_chip;
  e->T_cd = T_cd;
  e->T_ms = T_ms;
  e->T_m = T_m;
  e->V = V;

  if (dx) {
    StateVec& f = *dx;
    for (int i = 0; i < n; ++i) {
      f[i] = x[n + i];
      f[n + i] = a[i];
    }
    f[2 * n] = dI;
    f[2 * n + 1] = opt_.v_q;
    f[2 * n + 2] = T_m * w_m;
    f[2 * n + 3] = M_d * w_d;
    f[2 * n + 4] = P_damp;
    f[2 * n + 5] = P_prof;
  }
}

const ReferenceModel::Eval& ReferenceModel::current() const {
  if (!cache_valid_) {
    evaluate(x_, nullptr, &cache_);
    cache_valid_ = true;
  }
  return cache_;
}

void ReferenceModel::commitSwitches(const Eval& start) {
  // A stiffness that changed between the starts of two steps switched during the earlier
  // one: the spring energy jumps by 1/2 dk delta^2 with no work done by the bodies.
  for (int k = 0; k < N_; ++k) {
    const double kk[2] = {start.k_sp[k], start.k_rp[k]};
    const double d2[2] = {start.de_sp[k] * start.de_sp[k], start.de_rp[k] * start.de_rp[k]};
    for (int j = 0; j < 2; ++j) {
      const int m = 2 * k + j;
      if (have_prev_ && kk[j] != k_prev_[m]) {
        E_switch_ += 0.25 * (kk[j] - k_prev_[m]) * (d2[j] + d2_prev_[m]);
      }
      k_prev_[m] = kk[j];
      d2_prev_[m] = d2[j];
    }
  }
  have_prev_ = true;
}

double ReferenceModel::switchingEnergy() const {
  double E = E_switch_;
  if (!have_prev_) return E;
  const Eval& e = current();
  for (int k = 0; k < N_; ++k) {
    const double kk[2] = {e.k_sp[k], e.k_rp[k]};
    const double d2[2] = {e.de_sp[k] * e.de_sp[k], e.de_rp[k] * e.de_rp[k]};
    for (int j = 0; j < 2; ++j) {
      const int m = 2 * k + j;
      if (kk[j] != k_prev_[m]) E += 0.25 * (kk[j] - k_prev_[m]) * (d2[j] + d2_prev_[m]);
    }
  }
  return E;
}

double ReferenceModel::energyResidual() const {
  const double net =
      motorWork() - loadWork() - dampingEnergy() + profileErrorWork() + switchingEnergy();
  return storedEnergy() - E_ref_ - net;
}

void ReferenceModel::rebaseEnergy() {
  cache_valid_ = false;
  have_prev_ = false;
  E_ref_ = 0;
  E_ref_ = energyResidual();
}

void ReferenceModel::step() {
  const double h = h_;
  StateVec k1, k2, k3, k4, xt;
  Eval& e = scratch_;
  evaluate(x_, &k1, &e);
  commitSwitches(e);
  xt = x_ + (0.5 * h) * k1;
  evaluate(xt, &k2, &e);
  xt = x_ + (0.5 * h) * k2;
  evaluate(xt, &k3, &e);
  xt = x_ + h * k3;
  evaluate(xt, &k4, &e);
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  ++n_steps_;
  if (n_steps_ % stride_ == 0) pushHistory();
  cache_valid_ = false;
}

void ReferenceModel::advanceTo(double t) {
  while (time() < t - 0.5 * h_) step();
}

void ReferenceModel::pushHistory() {
  const std::int64_t cap = static_cast<std::int64_t>(hist_.size());
  hist_[hist_head_ & hist_mask_] = Sample{time(), x_[kDrum], x_[2 * n_ + 1]};
  ++hist_head_;
  hist_size_ = std::min(hist_size_ + 1, cap);
}

void ReferenceModel::resetHistory(double w_d, double theta_d0) {
  const std::int64_t cap = static_cast<std::int64_t>(hist_.size());
  const double dt = stride_ * h_;
  const std::int64_t K = w_d > 0 ? cap - 1 : 0;
  hist_head_ = 0;
  hist_size_ = 0;
  for (std::int64_t k = K; k >= 0; --k) {
    const double t = -static_cast<double>(k) * dt;
    hist_[hist_head_ & hist_mask_] = Sample{t, theta_d0 + w_d * t, opt_.v_q * t};
    ++hist_head_;
    ++hist_size_;
  }
  cursor_ = hist_head_ - 1;
}

void ReferenceModel::resetIntegrals() {
  n_steps_ = 0;
  t0_ = 0;
  E_switch_ = 0;
  have_prev_ = false;
  cache_valid_ = false;
  E_ref_ = 0;
  E_ref_ = storedEnergy();
}

void ReferenceModel::setSteadyRolling(double w_m) {
  x_.setZero();
  const double w_s = w_m / i_mp_;
  const double w_c = w_s / ratio_;
  x_[n_ + kMotor] = w_m;
  x_[n_ + kSun] = w_s;
  x_[n_ + kCarrier] = w_c;
  x_[n_ + kRing] = 0;
  x_[n_ + kDrum] = w_c;
  // Rolling in the carrier frame: r_bs (w_s - w_c) + r_bp w_p = 0.
  for (int k = 0; k < N_; ++k) x_[n_ + kPlanet0 + k] = -r_bs_ / r_bp_ * (w_s - w_c);
  resetHistory(w_c, 0.0);
  resetIntegrals();
}

void ReferenceModel::setLoadedRolling(double w_m, double M_drum) {
  setSteadyRolling(w_m);
  // Statics: carrier torque M = N F (r_bs + r_br), equal sharing, F_E = F_I = F per planet.
  const double F = M_drum / (N_ * (r_bs_ + r_br_));
  const double sgn = F > 0 ? 1.0 : (F < 0 ? -1.0 : 0.0);
  const double d_E = F / k_sp_mean_ + sgn * 0.5 * sp_.backlash;
  const double d_I = F / k_rp_mean_ + sgn * 0.5 * rp_.backlash;
  const double th_c = 0;
  const double th_r = -N_ * F * r_br_ / k_r_;
  const double th_p = (r_br_ * (th_r - th_c) - d_I) / r_bp_;
  const double th_s = th_c + (d_E - r_bp_ * th_p) / r_bs_;
  const double T_ms = N_ * F * r_bs_ / i_mp_;
  x_[kMotor] = i_mp_ * th_s + T_ms / k_mp_;
  x_[kSun] = th_s;
  x_[kCarrier] = th_c;
  x_[kRing] = th_r;
  x_[kDrum] = th_c - M_drum / k_cd_;
  for (int k = 0; k < N_; ++k) x_[kPlanet0 + k] = th_p;
  x_[2 * n_] = Ki_ > 0 ? T_ms / Ki_ : 0.0;
  resetHistory(x_[n_ + kDrum], x_[kDrum]);
  resetIntegrals();
}

void ReferenceModel::setPosition(int coordinate, double angle) {
  require(coordinate >= 0 && coordinate < n_, "coordinate index out of range");
  x_[coordinate] = angle;
  rebaseEnergy();
}

void ReferenceModel::setSpeed(int coordinate, double speed) {
  require(coordinate >= 0 && coordinate < n_, "coordinate index out of range");
  x_[n_ + coordinate] = speed;
  rebaseEnergy();
}

double ReferenceModel::kineticEnergy() const {
  const int n = n_;
  const double w_c = x_[n + kCarrier];
  double T = J_m_ * x_[n + kMotor] * x_[n + kMotor] + J_s_ * x_[n + kSun] * x_[n + kSun] +
             J_cp_ * w_c * w_c + J_r_ * x_[n + kRing] * x_[n + kRing] +
             J_d_ * x_[n + kDrum] * x_[n + kDrum];
  for (int k = 0; k < N_; ++k) {
    const double w = w_c + x_[n + kPlanet0 + k];
    T += J_p_ * w * w;
  }
  return 0.5 * T;
}

Eigen::MatrixXd ReferenceModel::massMatrix() const {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n_, n_);
  M(kMotor, kMotor) = J_m_;
  M(kSun, kSun) = J_s_;
  M(kCarrier, kCarrier) = J_c_ + N_ * m_p_ * r_c_ * r_c_ + N_ * J_p_;
  M(kRing, kRing) = J_r_;
  M(kDrum, kDrum) = J_d_;
  for (int k = 0; k < N_; ++k) {
    M(kCarrier, kPlanet0 + k) = M(kPlanet0 + k, kCarrier) = J_p_;
    M(kPlanet0 + k, kPlanet0 + k) = J_p_;
  }
  return M;
}

Eigen::MatrixXd ReferenceModel::stiffnessMatrix() const {
  // K = sum over springs of k g g^T, g the gradient of the spring's deflection in q.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n_, n_);
  Eigen::VectorXd gvec(n_);
  auto add = [&](double k) { K += k * gvec * gvec.transpose(); };
  gvec.setZero();
  gvec[kMotor] = 1;
  gvec[kSun] = -i_mp_;
  add(k_mp_);
  gvec.setZero();
  gvec[kCarrier] = 1;
  gvec[kDrum] = -1;
  add(k_cd_);
  gvec.setZero();
  gvec[kRing] = 1;
  add(k_r_);
  const Eval& e = current();
  for (int k = 0; k < N_; ++k) {
    gvec.setZero();
    gvec[kSun] = r_bs_;
    gvec[kCarrier] = -r_bs_;
    gvec[kPlanet0 + k] = r_bp_;
    add(e.k_sp[k]);
    gvec.setZero();
    gvec[kRing] = r_br_;
    gvec[kCarrier] = -r_br_;
    gvec[kPlanet0 + k] = -r_bp_;
    add(e.k_rp[k]);
  }
  return K;
}

Eigen::VectorXd ReferenceModel::generalizedForces() const {
  const Eval& e = current();
  Eigen::VectorXd Q(n_);
  for (int i = 0; i < n_; ++i) Q[i] = e.Q[i];
  return Q;
}

Eigen::VectorXd ReferenceModel::accelerations() const {
  const Eval& e = current();
  Eigen::VectorXd a(n_);
  for (int i = 0; i < n_; ++i) a[i] = e.a[i];
  return a;
}

}  // namespace shearer::reference
