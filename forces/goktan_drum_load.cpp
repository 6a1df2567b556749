#include "forces/goktan_drum_load.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "forces/constants.h"
#include "forces/param_checks.h"

namespace shearer {
namespace {

/// Owner named in every parameter message of this element.
const char* const kOwner = "Goktan drum load";

}  // namespace

CuttingLawParams GoktanParams::cuttingLaw() const {
  CuttingLawParams c;
  c.law = law;
  c.alpha_a = alpha_a;
  c.psi = psi;
  c.theta_tip = theta_tip;
  c.sigma_c = sigma_c;
  c.a = a;
  c.h_r = h_r;
  return c;
}

void GoktanParams::validate() const {
  checks::requirePositive(kOwner, "pick-tip diameter D", "m", D);
  if (N_l < 1) checks::reject(kOwner, "pick lines N_l must be >= 1", N_l);
  if (m_l < 1) checks::reject(kOwner, "picks per line m_l must be >= 1", m_l);
  if (!(alpha_a > 0 && alpha_a < 0.5 * kPi))
    checks::reject(kOwner, "attack angle alpha_a must be in (0, pi/2) rad", alpha_a);
  if (!(psi >= 0 && psi < 0.5 * kPi))
    checks::reject(kOwner, "friction angle psi must be in [0, pi/2) rad", psi);
  if (rear) {
    const std::string why = rearSeamHeightProblem(D, H);
    if (!why.empty()) checks::reject(kOwner, why, H);
  }
  cuttingLaw().validate();
}

std::string rearSeamHeightProblem(double D, double H) {
  if (H > D && H <= 2.0 * D) return {};
  return "a rear drum needs D < seam height H <= 2 D (D = " + checks::formatValue(D) +
         " m): arccos((3D/2 - H) / (D/2)) is then defined and above 0";
}

double engagementAngle(const GoktanParams& p) {
  if (!p.rear) return kPi;
  // D < H <= 2 D (validate()) puts the argument in [-1, 1); round-off at H = 2 D can push it
  // a few ulps below -1, where acos is NaN.
  return std::acos(std::max(-1.0, (1.5 * p.D - p.H) / (0.5 * p.D)));
}

double meanChipDepth(double phi_u, double advance) {
  return (1.0 - std::cos(phi_u)) / phi_u * advance;
}

double quasiStaticAdvance(double v_q, double w_d, int m_l) {
  if (w_d <= 0) return 0.0;
  return kTwoPi * v_q / (w_d * m_l);
}

double goktanDrumTorque(const GoktanParams& p, double sigma_t, double h) {
  const double phi_u = engagementAngle(p);
  const double N_c = 0.5 * (phi_u / kPi) * p.m_l;
  return p.N_l * goktanPickForce(sigma_t, h, p.alpha_a, p.psi) * p.D * N_c / 2.0;
}

double meanDrumTorque(const GoktanParams& p, double sigma_t, double h) {
  const double phi_u = engagementAngle(p);
  const double N_c = 0.5 * (phi_u / kPi) * p.m_l;
  return p.N_l * pickForce(p.cuttingLaw(), sigma_t, h) * p.D * N_c / 2.0;
}

BandLimitedNoise::BandLimitedNoise(std::uint64_t seed, double bandwidth_hz, int components) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < components; ++k) {
    w_.push_back(kTwoPi * bandwidth_hz * (1.0 - unit(rng)));
    phase_.push_back(kTwoPi * unit(rng));
  }
  // Each cosine has variance 1/2; the sum of K has K/2.
  scale_ = std::sqrt(2.0 / components);
}

double BandLimitedNoise::operator()(double t) const {
  double s = 0;
  for (std::size_t k = 0; k < w_.size(); ++k) s += std::cos(w_[k] * t + phase_[k]);
  return scale_ * s;
}

void DrumLoad::addToSystem(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                           DrumLoad* load) {
  load->force_index_ = SimTK::Force::Custom(forces, load).getForceIndex();
  if (load->opt_.form == ChipDepthForm::Delayed) {
    class Sampler : public SimTK::PeriodicEventHandler {
     public:
      Sampler(const DrumLoad& load, double period)
          : SimTK::PeriodicEventHandler(period), load_(load) {}
      void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { load_.sample(s); }

     private:
      const DrumLoad& load_;
    };
    system.addEventHandler(new Sampler(*load, load->opt_.history_period));
  }
}

DrumLoad::DrumLoad(const char* owner, const SimTK::GeneralForceSubsystem& forces,
                   const SimTK::MobilizedBody& drum, const GoktanParams& params,
                   const Options& options)
    : forces_(&forces),
      drum_(drum),
      drum_pin_(drum),
      p_(params),
      opt_(options),
      noise_(options.seed, options.bandwidth) {
  p_.validate();
  checks::requireNonNegative(owner, "tensile strength sigma_t", "Pa", opt_.sigma_t);
  checks::requireNonNegative(owner, "fluctuation kappa", "", opt_.kappa);
  checks::requirePositive(owner, "history period", "s", opt_.history_period);
  phi_u_ = engagementAngle(p_);
}

GoktanDrumLoad& GoktanDrumLoad::add(SimTK::MultibodySystem& system,
                                    SimTK::GeneralForceSubsystem& forces,
                                    const SimTK::MobilizedBody& drum, const GoktanParams& params,
                                    const Options& options) {
  auto* impl = new GoktanDrumLoad(forces, drum, params, options);
  addToSystem(system, forces, impl);
  return *impl;
}

GoktanDrumLoad::GoktanDrumLoad(const SimTK::GeneralForceSubsystem& forces,
                               const SimTK::MobilizedBody& drum, const GoktanParams& params,
                               const Options& options)
    : DrumLoad(kOwner, forces, drum, params, options) {}

void DrumLoad::realizeTopology(SimTK::State& s) const {
  sigma_index_ = forces_->allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                   new SimTK::Value<double>(opt_.sigma_t));
  HaulRamp r;
  r.v.v0 = r.v.v1 = opt_.v_q;
  ramp_index_ =
      forces_->allocateDiscreteVariable(s, SimTK::Stage::Dynamics, new SimTK::Value<HaulRamp>(r));
  History h;
  h.w_pre = opt_.pre_history_speed;
  // A sample repeats the state's own (t, theta_d, X_q) and drops only samples the
  // interpolation no longer reaches: the force at the state it is taken from keeps its
  // interpolation pair and value. So the sampler invalidates no computed stage (a run loop
  // may keep the derivatives it has), and every later state moves t and q, which invalidate
  // the force. setSteadyHistory, which does change the force, invalidates Dynamics itself.
  history_index_ =
      forces_->allocateDiscreteVariable(s, SimTK::Stage::Report, new SimTK::Value<History>(h));
}

double DrumLoad::getTensileStrength(const SimTK::State& s) const {
  return SimTK::Value<double>::downcast(forces_->getDiscreteVariable(s, sigma_index_)).get();
}

void DrumLoad::setTensileStrength(SimTK::State& s, double sigma_t) const {
  SimTK::Value<double>::downcast(forces_->updDiscreteVariable(s, sigma_index_)).upd() = sigma_t;
}

const HaulRamp& DrumLoad::ramp(const SimTK::State& s) const {
  return SimTK::Value<HaulRamp>::downcast(forces_->getDiscreteVariable(s, ramp_index_)).get();
}

const DrumLoad::History& DrumLoad::history(const SimTK::State& s) const {
  return SimTK::Value<History>::downcast(forces_->getDiscreteVariable(s, history_index_)).get();
}

DrumLoad::History& DrumLoad::updHistory(SimTK::State& s) const {
  return SimTK::Value<History>::downcast(forces_->updDiscreteVariable(s, history_index_)).upd();
}

void DrumLoad::setSteadyHistory(SimTK::State& s, double w_d) const {
  History& h = updHistory(s);
  h.samples.clear();
  h.w_pre = w_d;
  s.invalidateAll(SimTK::Stage::Dynamics);
}

double DrumLoad::getPreHistorySpeed(const SimTK::State& s) const {
  return history(s).w_pre;
}

int DrumLoad::getNumHistorySamples(const SimTK::State& s) const {
  return static_cast<int>(history(s).samples.size());
}

double DrumLoad::getHaulSpeed(const SimTK::State& s) const {
  return ramp(s).speed(s.getTime());
}

void DrumLoad::setHaulRamp(SimTK::State& s, double t0, double t1, double v1) const {
  const HaulRamp old = ramp(s);
  HaulRamp r;
  r.v = old.v.rampedTo(t0, t1, v1);
  r.X0 = old.advance(t0);
  SimTK::Value<HaulRamp>::downcast(forces_->updDiscreteVariable(s, ramp_index_)).upd() = r;
}

void DrumLoad::sample(SimTK::State& s) const {
  const double t = s.getTime();
  const double theta = drum_pin_.getQ(s);
  const double X = ramp(s).advance(t);
  // In place: the samples are not copied.
  std::deque<Sample>& h = updHistory(s).samples;
  while (!h.empty() && h.back().t > t) h.pop_back();
  h.push_back({t, theta, X});
  // Keep one sample older than one pick interval before the newest.
  const double spacing = kTwoPi / p_.m_l;
  while (h.size() > 2 && h[1].theta <= theta - 1.5 * spacing) h.pop_front();
}

double DrumLoad::calcAdvance(const SimTK::State& s) const {
  const double t = s.getTime();
  const double theta = drum_pin_.getQ(s);
  const HaulRamp& r = ramp(s);
  if (opt_.form == ChipDepthForm::QuasiStatic)
    return quasiStaticAdvance(r.speed(t), drum_pin_.getU(s), p_.m_l);
  const double X = r.advance(t);
  const double target = theta - kTwoPi / p_.m_l;
  const History& hist = history(s);
  const std::deque<Sample>& h = hist.samples;
  // Samples up to the state's time; the current point closes the interpolation. The drum
  // angle grows monotonically in cutting (its vibration is far smaller than the pick
  // spacing), so the sample pair around theta(t) - spacing is found by a search. The sampler
  // runs at the step starts, so every sample is usually at or before t.
  const std::size_t n_end =
      h.empty() || h.back().t <= t
          ? h.size()
          : static_cast<std::size_t>(
                std::upper_bound(h.begin(), h.end(), t,
                                 [](double tt, const Sample& x) { return tt < x.t; }) -
                h.begin());
  const std::size_t i_after = firstAfter(hist, n_end, target);
  if (i_after > 0) {
    const Sample& lo = h[i_after - 1];
    const double th_hi = i_after == n_end ? theta : h[i_after].theta;
    const double X_hi = i_after == n_end ? X : h[i_after].X;
    const double span = th_hi - lo.theta;
    const double f = span > 0 ? (target - lo.theta) / span : 0.0;
    return X - (lo.X + f * (X_hi - lo.X));
  }
  // History shorter than one pick interval: extend it back at the pre-history speed.
  const bool none = n_end == 0;
  const double th_first = none ? theta : h.front().theta;
  const double X_first = none ? X : h.front().X;
  const double t_first = none ? t : h.front().t;
  double X_then = X_first;
  if (hist.w_pre > 0) X_then -= r.speed(t_first) * (th_first - target) / hist.w_pre;
  return X - X_then;
}

std::size_t DrumLoad::firstAfter(const History& hist, std::size_t end, double theta) {
  const std::deque<Sample>& h = hist.samples;
  const auto after = [&](std::size_t i) { return theta < h[i].theta; };
  // Bracket the answer [lo, hi] by doubling steps from the hint, then bisect inside it: the
  // same index as std::upper_bound over [0, end), in a few reads near the last answer.
  std::size_t lo = 0, hi = end;
  const std::size_t i = std::min(hist.hint, end);
  if (i == end || after(i)) {
    hi = i;
    for (std::size_t step = 1; hi > 0; step *= 2) {
      const std::size_t j = hi > step ? hi - step : 0;
      if (!after(j)) {
        lo = j + 1;
        break;
      }
      hi = j;
    }
  } else {
    lo = i + 1;
    for (std::size_t step = 1; lo < end; step *= 2) {
      const std::size_t j = std::min(end - 1, lo + step - 1);
      if (after(j)) {
        hi = j;
        break;
      }
      lo = j + 1;
    }
  }
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (after(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  hist.hint = lo;
  return lo;
}

double DrumLoad::calcChipDepth(const SimTK::State& s) const {
  return meanChipDepth(phi_u_, std::max(0.0, calcAdvance(s)));
}

double DrumLoad::applyFadeAndFluctuation(const SimTK::State& s, double M) const {
  if (opt_.fade_speed > 0) M *= std::clamp(drum_pin_.getU(s) / opt_.fade_speed, 0.0, 1.0);
  if (opt_.kappa <= 0) return M;
  return std::max(0.0, M * (1.0 + opt_.kappa * noise_(s.getTime())));
}

double GoktanDrumLoad::calcCuttingTorque(const SimTK::State& s) const {
  return applyFadeAndFluctuation(
      s, meanDrumTorque(getParams(), getTensileStrength(s), calcChipDepth(s)));
}

double DrumLoad::calcCuttingPower(const SimTK::State& s) const {
  return calcCuttingTorque(s) * drum_pin_.getU(s);
}

void DrumLoad::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                         SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  drum_pin_.applyMobilityForce(s, -calcCuttingTorque(s), mobilityForces);
}

void DrumLoad::realizeModel(SimTK::State& s) const {
  drum_pin_.realizeModel(s);
}

}  // namespace shearer
