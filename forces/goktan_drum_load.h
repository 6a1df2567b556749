// Cutting torque on the drum (docs/theory.md section 4, the paper's Eqs. 6-8), with the chip
// depth taken from the drum's rotation over the last pick interval: the drum data, the base
// DrumLoad every drum load element derives from (coal strength, haul ramp, angle history), and
// the mean-torque element GoktanDrumLoad.
#pragma once

#include <Simbody.h>

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "forces/cutting_law.h"
#include "forces/linear_ramp.h"
#include "forces/pin_coordinate.h"

namespace shearer {

/// Drum and pick data of the load, and the force law of one pick.
struct GoktanParams {
  double D = 0;        ///< pick-tip diameter, m, > 0
  int N_l = 0;         ///< transversal pick lines, >= 1
  int m_l = 0;         ///< picks per line (= N_pi), >= 1
  double alpha_a = 0;  ///< attack angle, rad, in (0, pi/2)
  double psi = 0;      ///< pick-coal friction angle, rad, in [0, pi/2)
  bool rear = false;   ///< rear drum: partial engagement phi_u < pi
  double H = 0;        ///< seam height, m (rear drum only; D < H <= 2 D, rearSeamHeightProblem)
  CuttingLaw law = CuttingLaw::Goktan;  ///< force law of one pick
  double theta_tip = 0;                 ///< cone tip angle, rad, in (0, pi) (Evans law)
  CompressiveStrength sigma_c;          ///< compressive strength of the coal (Evans law)
  double a = 0;                         ///< power-law exponent, -, in (0, 4] (power law)
  double h_r = 0;                       ///< power-law reference depth, m, > 0 (power law)

  /// The pick force law's parameters (the angles and the chosen law's data).
  CuttingLawParams cuttingLaw() const;
  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
};

/// Why seam height H (m) cannot serve a rear drum of pick-tip diameter D (m), or "" when it
/// can. The engagement angle arccos((3D/2 - H) / (D/2)) needs D <= H <= 2 D, and H = D gives
/// phi_u = 0, a drum that does not reach the coal (0/0 in the mean chip depth): so D < H <= 2 D.
/// The loader and GoktanParams::validate() both use it.
std::string rearSeamHeightProblem(double D, double H);

/// Engagement angle phi_u: pi for the front drum, arccos((3D/2 - H) / (D/2)) for the rear, rad.
double engagementAngle(const GoktanParams& p);
/// Mean chip depth from the haul advance during one pick interval, m:
/// h_m = (1 - cos phi_u) / phi_u * advance.
double meanChipDepth(double phi_u, double advance);
/// Quasi-static haul advance per pick interval 2 pi v_q / (w_d m_l), m (0 for w_d <= 0).
double quasiStaticAdvance(double v_q, double w_d, int m_l);
/// Drum torque M_d = N_l Z D N_c / 2 with N_c = 0.5 (phi_u / pi) m_l and Z the Goktan pick
/// force at the mean chip depth h (m), whatever p.law, N m (>= 0).
double goktanDrumTorque(const GoktanParams& p, double sigma_t, double h);
/// The mean-torque element's M_d = N_l F(h) D N_c / 2 with F the pick force of p.law at the
/// mean chip depth h (m), N m (>= 0); equal to goktanDrumTorque for the Goktan law.
double meanDrumTorque(const GoktanParams& p, double sigma_t, double h);

/// A zero-mean, unit-variance, band-limited random process from a seed: a sum of K cosines
/// with uniform random frequencies in (0, bandwidth] and random phases. A pure function of
/// time, so the same seed gives the same signal in every run.
class BandLimitedNoise {
 public:
  BandLimitedNoise(std::uint64_t seed, double bandwidth_hz, int components = 32);
  double operator()(double t) const;

 private:
  std::vector<double> w_, phase_;
  double scale_ = 0;
};

/// Haul speed profile (m/s over s) and the haul advance X0 (m) at the ramp's start.
struct HaulRamp {
  LinearRamp v;
  double X0 = 0;
  double speed(double t) const { return v.value(t); }
  double advance(double t) const { return X0 + v.integralFromStart(t); }  ///< X(t), m
};

/// Chip-depth form: delayed over the last pick interval (default) or instantaneous.
enum class ChipDepthForm { Delayed, QuasiStatic };

/// The base of the drum load elements: applies -M_d to the drum's Pin coordinate, with M_d
/// from the derived element's calcCuttingTorque. It holds what every drum load shares: the
/// coal's tensile strength, the haul ramp and the drum angle's history for the delayed chip
/// depth. A periodic event samples (t, theta_d, X_q) every `history_period`; the advance
/// interpolates the time t' at which theta_d(t') = theta_d(t) - 2 pi / m_l and is the haul
/// advance X_q(t) - X_q(t'), the advance since the previous pick of a line passed the angle
/// where a pick is now. Before the history covers one pick interval, it is extended backwards
/// at the pre-history speed (Options::pre_history_speed, setSteadyHistory; 0: the drum starts
/// from rest, the first chips grow).
/// Discrete state: sigma_t (Pa) and the haul ramp, both set by scenario events, and the
/// history (the samples and the pre-history speed), updated in place by the sampler: a
/// copied State is a full snapshot of the load.
class DrumLoad : public SimTK::Force::Custom::Implementation {
 public:
  struct Options {
    ChipDepthForm form = ChipDepthForm::Delayed;
    double sigma_t = 0;            ///< initial tensile strength, Pa
    double v_q = 0;                ///< initial haul speed, m/s
    double kappa = 0;              ///< relative RMS fluctuation, -
    double bandwidth = 50;         ///< fluctuation bandwidth, Hz
    std::uint64_t seed = 1;        ///< fluctuation seed (and the pick strengths' seed)
    double history_period = 1e-4;  ///< drum angle sampling period, s
    /// Drum speed below which the cutting torque fades linearly to zero, rad/s (a pick that
    /// does not move forward cuts nothing); 0 disables the fade.
    double fade_speed = 0.01;
    /// Pre-history speed of a new State, rad/s (<= 0: the drum was at rest; setSteadyHistory).
    double pre_history_speed = 0;
  };

  /// Coal tensile strength, Pa.
  double getTensileStrength(const SimTK::State& s) const;
  /// Sets the coal tensile strength sigma_t (Pa, >= 0) from the state's time on.
  void setTensileStrength(SimTK::State& s, double sigma_t) const;
  /// Haul speed at the state's time, m/s.
  double getHaulSpeed(const SimTK::State& s) const;
  /// Starts a linear haul-speed ramp from the current speed to v1 (m/s), from t0 to t1 (s).
  void setHaulRamp(SimTK::State& s, double t0, double t1, double v1) const;
  /// Empties the angle history of `s` and sets the speed w_d (rad/s) the drum is taken to
  /// have turned at before it starts: steady cutting at w_d, or <= 0 for a drum at rest
  /// (call after changing the state's time backwards).
  void setSteadyHistory(SimTK::State& s, double w_d) const;
  /// The pre-history speed held in `s`, rad/s.
  double getPreHistorySpeed(const SimTK::State& s) const;
  /// Number of angle samples held in `s`, -.
  int getNumHistorySamples(const SimTK::State& s) const;

  /// Haul advance over the last pick interval, m (Position stage).
  double calcAdvance(const SimTK::State& s) const;
  /// Mean chip depth h_m = (1 - cos phi_u) / phi_u * advance, m.
  double calcChipDepth(const SimTK::State& s) const;
  /// Cutting torque M_d including the fluctuation, N m (>= 0, resists rotation).
  virtual double calcCuttingTorque(const SimTK::State& s) const = 0;
  /// Power taken out of the drum by cutting, W.
  double calcCuttingPower(const SimTK::State& s) const;
  /// Records one history sample (t, theta_d, X_q) of `s` in `s` (called by the periodic
  /// sampler; drops the samples later than the state's time and those older than needed).
  void sample(SimTK::State& s) const;
  /// The drum and pick data.
  const GoktanParams& getParams() const { return p_; }
  /// Index of the Force::Custom that holds the load in its force subsystem (to disable it).
  SimTK::ForceIndex getForceIndex() const { return force_index_; }

  /// Applies -M_d to the drum's mobility, N m.
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces,
                 SimTK::Vector& mobilityForces) const override;
  /// The load stores no energy, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// Allocates the discrete state: sigma_t, the haul ramp and the history.
  void realizeTopology(SimTK::State& s) const override;
  /// Finds the places of the body's q and u in the State (PinCoordinate).
  void realizeModel(SimTK::State& s) const override;

 protected:
  /// The load on `drum`'s Pin coordinate; throws std::invalid_argument naming a parameter
  /// out of range (`owner` names the element in the message).
  DrumLoad(const char* owner, const SimTK::GeneralForceSubsystem& forces,
           const SimTK::MobilizedBody& drum, const GoktanParams& params, const Options& options);
  /// Hands `load` to a Force::Custom in `forces` and adds its history sampler to `system`
  /// (delayed chip depth only).
  static void addToSystem(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                          DrumLoad* load);
  /// M (N m) faded below the fade speed and with the fluctuation kappa eta(t) applied, N m.
  double applyFadeAndFluctuation(const SimTK::State& s, double M) const;
  /// The drum's mobilized body.
  const SimTK::MobilizedBody& getDrum() const { return drum_; }
  /// The options the load was made with.
  const Options& getOptions() const { return opt_; }
  /// Engagement angle phi_u, rad.
  double getEngagementAngle() const { return phi_u_; }

 private:
  /// One sample: time s, drum angle rad, haul advance m.
  struct Sample {
    double t, theta, X;
  };
  /// The history held in the State: samples in time order, and the pre-history speed, rad/s.
  struct History {
    std::deque<Sample> samples;
    double w_pre = 0;
    /// Where the last search for theta(t) - spacing ended (an index into samples): the next
    /// search starts there, since the target moves on by less than a sample per step. Only a
    /// starting point: the result does not depend on it.
    mutable std::size_t hint = 0;
  };
  /// The first sample in [0, end) whose angle exceeds `theta` (std::upper_bound over the
  /// angles, which grow monotonically), searched outward from hist.hint.
  static std::size_t firstAfter(const History& hist, std::size_t end, double theta);
  const HaulRamp& ramp(const SimTK::State& s) const;
  const History& history(const SimTK::State& s) const;
  History& updHistory(SimTK::State& s) const;

  const SimTK::GeneralForceSubsystem* forces_;
  SimTK::MobilizedBody drum_;
  mutable PinCoordinate drum_pin_;  ///< q and u of drum_
  GoktanParams p_;
  Options opt_;
  double phi_u_;
  BandLimitedNoise noise_;
  SimTK::ForceIndex force_index_;
  mutable SimTK::DiscreteVariableIndex sigma_index_, ramp_index_, history_index_;
};

/// The mean-torque element (the paper's Eq. 8): M_d = meanDrumTorque at the mean chip depth,
/// faded below the fade speed and with the fluctuation, M = max(0, M_d (1 + kappa eta(t))).
class GoktanDrumLoad : public DrumLoad {
 public:
  /// Adds the load and its history sampler to `system`; returns the implementation.
  static GoktanDrumLoad& add(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                             const SimTK::MobilizedBody& drum, const GoktanParams& params,
                             const Options& options);

  /// The load on `drum`'s Pin coordinate; throws std::invalid_argument naming a parameter
  /// out of range.
  GoktanDrumLoad(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& drum,
                 const GoktanParams& params, const Options& options);

  /// Cutting torque M_d including the fluctuation, N m (>= 0, resists rotation).
  double calcCuttingTorque(const SimTK::State& s) const override;
};

}  // namespace shearer
