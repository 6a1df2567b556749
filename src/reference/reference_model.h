// Independent reference integrator of the cutting drive's equations of motion (docs/theory.md
// sections 1-4): plain C++ and Eigen, fixed-step classical RK4, its own coordinates. It is
// the oracle the Simbody model is tested against and the speed yardstick for benchmarks.
// Written from docs/theory.md alone: it uses neither Simbody nor the force elements of forces/,
// only the model structs and the gear-geometry helpers of model/.
//
// Coordinates (indices into the generalized coordinate vector, see Coordinate):
//   0 theta_m  motor, absolute                      (rad)
//   1 theta_s  sun, absolute                        (rad)
//   2 theta_c  carrier, absolute                    (rad)
//   3 theta_r  ring, absolute                       (rad)
//   4 theta_d  drum, absolute                       (rad)
//   5+n theta_pn planet n = 0..N-1, relative to the carrier (rad), as docs/theory.md section 1.
// The kinetic energy with the planets riding on the carrier at radius r_c is
//   T = 1/2 [J_m w_m^2 + J_s w_s^2 + (J_c + N m_p r_c^2) w_c^2 + sum_n J_p (w_c + w_pn)^2
//            + J_r w_r^2 + J_d w_d^2],
// so the carrier row of the mass matrix is J_c + N m_p r_c^2 + N J_p with off-diagonal J_p to
// each planet, and planet n's row is J_p on the carrier and on itself. The accelerations come
// from that arrowhead matrix in closed form; massMatrix() gives the full matrix for checks.
//
// Besides the motion, the model integrates (with the same RK4) the drive's PI integral, the
// haul advance X_q, and the energy flows: motor work, load work, damping dissipation and the
// work of the profile-error excitation. The energy put in by stiffness switches (1/2 dk
// delta^2 at each switch, the parametric excitation) is accumulated at step boundaries.
// Then   E_kin + E_pot - E_ref = W_motor - W_load - E_damp + W_profile + E_switch,
// and energyResidual() returns the left side minus the right side.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "model/model.h"

namespace shearer::reference {

/// Largest planet count the fixed-size state supports.
constexpr int kMaxPlanets = 12;
/// Largest number of generalized coordinates: five bodies plus the planets.
constexpr int kMaxDof = 5 + kMaxPlanets;
/// Largest RK4 state: angles, speeds, drive integral, haul advance and four energy integrals.
constexpr int kMaxState = 2 * kMaxDof + 6;

/// Index of a body's generalized coordinate; planet n (0-based) is kPlanet0 + n.
enum Coordinate : int { kMotor = 0, kSun = 1, kCarrier = 2, kRing = 3, kDrum = 4, kPlanet0 = 5 };

/// Settings of the reference integrator. The fields marked "settable" may be changed through
/// ReferenceModel::options() between steps; the others are read by the constructor.
struct Options {
  double h = 5e-6;  ///< RK4 step, s, > 0
  /// Drum load law: a constant torque, or the Goktan mean load of docs/theory.md section 4 (chip
  /// depth delayed or quasi-static as model.drum.chip_depth says).
  enum class Load { Constant, Goktan } load = Load::Goktan;
  /// Constant drum torque when load == Constant, N m, resists positive drum rotation
  /// (settable).
  double M_const = 0;
  double w_ref = 0;                 ///< ideal-drive motor speed reference, rad/s (settable)
  double v_q = 0;                   ///< haul speed, m/s, constant within a step (settable)
  double sigma_t = 0;               ///< coal tensile strength for the Goktan load, Pa (settable)
  bool mesh_damping = true;         ///< mesh damping c = 2 zeta sqrt(k_mean m_e) on
  bool profile_error = true;        ///< profile error e_a sin(2 pi xi + e_phase) on
  bool switching_stiffness = true;  ///< rectangular k(xi); off: the duty-cycle mean stiffness
  bool drive = true;         ///< ideal PI drive on (false: motor torque 0, free motor) (settable)
  double history_dt = 1e-4;  ///< spacing of the stored drum-angle history, s (rounded to a
                             ///< whole number of steps)
  double history_span = 10;  ///< time span the history keeps, s; a pick interval longer
                             ///< than this uses the oldest sample
};

/// The reference model: state, RK4 stepping and outputs. All quantities SI.
class ReferenceModel {
 public:
  /// Builds the integrator for a model with the lumped motor axis. The motor is driven by the
  /// ideal PI drive of model.drive.ideal (Kp, Ki, T_max) whatever kind model.drive selects;
  /// the induction machine and DTC are not part of this model. Throws
  /// std::invalid_argument for explicit parallel stages (model.stages not empty), more than
  /// kMaxPlanets planets, a random load fluctuation (model.drum.kappa != 0), or parameters
  /// that make the equations meaningless (non-positive inertia, step or ratio).
  ReferenceModel(const Model& model, const Options& opt);

  /// All bodies rolling kinematically at motor speed w_m (rad/s) with the ring at rest, all
  /// angles and geometric deflections zero (a mesh deflection is then -e(xi) with the profile
  /// error on), t = 0, drive integral 0, haul advance 0, energy integrals 0.
  /// The drum-angle history is filled as if the drum had turned at its present speed and the
  /// haul had moved at options().v_q for all earlier time (set v_q before calling this).
  void setSteadyRolling(double w_m);

  /// As setSteadyRolling, but with the static shaft, mesh and ring deflections that carry a
  /// drum torque M_drum (N m) at the duty-cycle mean mesh stiffness, equal load sharing, and
  /// the drive integral preloaded so the motor torque balances it at w_ref = w_m. It is an
  /// exact equilibrium with switching_stiffness and profile_error off and a constant load
  /// M_const = M_drum; otherwise a start close to the loaded state.
  void setLoadedRolling(double w_m, double M_drum);

  /// Sets one generalized coordinate (rad; planets relative to the carrier). The history is
  /// not changed; the energy reference is re-based so energyResidual() stays continuous.
  void setPosition(int coordinate, double angle);
  /// Sets one generalized speed (rad/s; planets relative to the carrier). As setPosition.
  void setSpeed(int coordinate, double speed);

  /// One RK4 step of options().h. No heap allocation.
  void step();
  /// Steps until time() >= t - h/2.
  void advanceTo(double t);
  /// Simulated time, s.
  double time() const { return t0_ + static_cast<double>(n_steps_) * h_; }

  /// The options; change w_ref, v_q, M_const, sigma_t or drive between steps. Each call
  /// refreshes the cached outputs, so read outputs after changing through a new call.
  Options& options() {
    cache_valid_ = false;
    return opt_;
  }
  const Options& options() const { return opt_; }

  /// Number of planets N.
  int planets() const { return N_; }
  /// Number of generalized coordinates, 5 + N.
  int dof() const { return n_; }

  /// Generalized coordinate i (rad), see Coordinate.
  double q(int i) const { return x_[i]; }
  /// Generalized speed i (rad/s), see Coordinate.
  double u(int i) const { return x_[n_ + i]; }

  /// Motor speed, rad/s.
  double w_m() const { return x_[n_ + kMotor]; }
  /// Sun speed, rad/s.
  double w_s() const { return x_[n_ + kSun]; }
  /// Carrier speed, rad/s.
  double w_c() const { return x_[n_ + kCarrier]; }
  /// Ring speed, rad/s.
  double w_r() const { return x_[n_ + kRing]; }
  /// Drum speed, rad/s.
  double w_d() const { return x_[n_ + kDrum]; }
  /// Speed of planet n relative to the carrier, rad/s.
  double w_p(int n) const { return x_[n_ + kPlanet0 + n]; }
  /// Motor angle, rad.
  double theta_m() const { return x_[kMotor]; }
  /// Sun angle, rad.
  double theta_s() const { return x_[kSun]; }
  /// Carrier angle, rad.
  double theta_c() const { return x_[kCarrier]; }
  /// Ring angle, rad.
  double theta_r() const { return x_[kRing]; }
  /// Drum angle, rad.
  double theta_d() const { return x_[kDrum]; }
  /// Angle of planet n relative to the carrier, rad.
  double theta_p(int n) const { return x_[kPlanet0 + n]; }

  /// Sun-planet mesh force of planet n, N, positive = teeth pressed.
  double F_sp(int n) const { return current().F_sp[n]; }
  /// Ring-planet mesh force of planet n, N, positive = teeth pressed.
  double F_rp(int n) const { return current().F_rp[n]; }
  /// Sun-planet mesh stiffness of planet n now, N/m.
  double k_sp(int n) const { return current().k_sp[n]; }
  /// Ring-planet mesh stiffness of planet n now, N/m.
  double k_rp(int n) const { return current().k_rp[n]; }
  /// Sun-planet deflection along the line of action incl. profile error, m
  /// (docs/theory.md section 3.1).
  double delta_sp(int n) const { return current().d_sp[n]; }
  /// Ring-planet deflection along the line of action incl. profile error, m.
  double delta_rp(int n) const { return current().d_rp[n]; }
  /// Sun-planet mesh damping, N s/m (0 when options().mesh_damping is off).
  double c_sp() const { return c_sp_; }
  /// Ring-planet mesh damping, N s/m (0 when options().mesh_damping is off).
  double c_rp() const { return c_rp_; }
  /// Drum cutting torque M_d, N m, >= 0, acting as -M_d on the drum.
  double M_d() const { return current().M_d; }
  /// Chip depth h of the Goktan load, m (0 for the constant load).
  double chipDepth() const { return current().h_chip; }
  /// Drum shaft torque T_cd = k_cd e_cd + c_cd de_cd/dt, N m.
  double T_cd() const { return current().T_cd; }
  /// Input shaft torque T_ms = k_mp e_ms + c_mp de_ms/dt, N m (motor side).
  double T_ms() const { return current().T_ms; }
  /// Motor torque of the ideal drive, N m (0 with the drive off).
  double T_m() const { return current().T_m; }
  /// The drive's integral of (w_ref - w_m), rad.
  double driveIntegral() const { return x_[2 * n_]; }
  /// Haul advance X_q = integral of v_q dt since the last reset, m.
  double haulAdvance() const { return x_[2 * n_ + 1]; }

  /// Kinetic energy, J.
  double kineticEnergy() const;
  /// Potential energy of the shafts, the ring support and the meshes, J.
  double potentialEnergy() const { return current().V; }
  /// Work done by the motor torque on the motor, integral of T_m w_m dt, J.
  double motorWork() const { return x_[2 * n_ + 2]; }
  /// Work done by the drum on the coal, integral of M_d w_d dt, J.
  double loadWork() const { return x_[2 * n_ + 3]; }
  /// Energy dissipated by shaft, ring-support and mesh damping, J.
  double dampingEnergy() const { return x_[2 * n_ + 4]; }
  /// Work done on the system by the profile-error excitation, integral of -F de/dt, J.
  double profileErrorWork() const { return x_[2 * n_ + 5]; }
  /// Energy put into the mesh springs by stiffness switches, sum of 1/2 dk delta^2, J
  /// (estimated with the mean of delta^2 at the two ends of the step with the switch).
  double switchingEnergy() const;
  /// Energy balance residual (E_kin + E_pot - E_ref) - (W_motor - W_load - E_damp + W_profile
  /// + E_switch), J. E_ref is the stored energy at the last reset.
  double energyResidual() const;

  /// Mass matrix from the kinetic energy, dof x dof, kg m^2.
  Eigen::MatrixXd massMatrix() const;
  /// Stiffness matrix of the shafts, ring support and meshes at the stiffness in force now
  /// (the drive not included), dof x dof, N m/rad.
  Eigen::MatrixXd stiffnessMatrix() const;
  /// Generalized forces at the current state, dof, N m.
  Eigen::VectorXd generalizedForces() const;
  /// Generalized accelerations at the current state, dof, rad/s^2.
  Eigen::VectorXd accelerations() const;

 private:
  using StateVec = Eigen::Matrix<double, kMaxState, 1>;

  /// Everything one evaluation of the equations gives.
  struct Eval {
    std::array<double, kMaxPlanets> F_sp{}, F_rp{}, k_sp{}, k_rp{}, d_sp{}, d_rp{};
    std::array<double, kMaxPlanets> de_sp{}, de_rp{};  ///< dead-band deflections, m
    std::array<double, kMaxDof> Q{}, a{};
    double M_d = 0, h_chip = 0, T_cd = 0, T_ms = 0, T_m = 0, V = 0;
  };

  /// One sample of the drum-angle history.
  struct Sample {
    double t = 0, theta = 0, X = 0;  ///< s, rad, m
  };

  void evaluate(const StateVec& x, StateVec* dx, Eval* e) const;
  double chipAdvance(double theta_d, double X) const;
  double goktanTorque(double h_chip) const;
  const Eval& current() const;
  void resetHistory(double w_d, double theta_d0);
  void pushHistory();
  void resetIntegrals();
  void commitSwitches(const Eval& start);
  double storedEnergy() const { return kineticEnergy() + potentialEnergy(); }
  void rebaseEnergy();

  Options opt_;
  int N_ = 0;  ///< planets
  int n_ = 0;  ///< generalized coordinates
  double h_ = 0;

  // Bodies.
  double J_m_ = 0, J_s_ = 0, J_c_ = 0, J_r_ = 0, J_d_ = 0, J_p_ = 0, m_p_ = 0;
  double J_cp_ = 0;  ///< J_c + N m_p r_c^2: the carrier with the planets' masses, kg m^2
  // Couplings.
  double i_mp_ = 1, k_mp_ = 0, c_mp_ = 0, k_cd_ = 0, c_cd_ = 0, k_r_ = 0, c_r_ = 0;
  // Planetary geometry and meshes.
  int z_s_ = 0, z_r_ = 0;
  double r_bs_ = 0, r_bp_ = 0, r_br_ = 0, r_c_ = 0, eps_sp_ = 0, eps_rp_ = 0, ratio_ = 0;
  MeshParams sp_, rp_;
  double duty_sp_ = 0, duty_rp_ = 0;  ///< double-contact share of the cycle, eps - 1
  double k_sp_mean_ = 0, k_rp_mean_ = 0, c_sp_ = 0, c_rp_ = 0;
  std::array<double, kMaxPlanets> gamma_s_{}, gamma_r_{};
  std::array<double, kMaxPlanets> cos_bs_{}, sin_bs_{}, cos_br_{}, sin_br_{};  ///< phases
  // Drive.
  double Kp_ = 0, Ki_ = 0, T_max_ = 0;
  // Drum load.
  double D_ = 0, phi_u_ = 0, chip_factor_ = 0, N_c_ = 0, goktan_angle_ = 0;
  int N_l_ = 0, m_l_ = 0;
  bool delayed_ = true;

  // State.
  StateVec x_;
  std::int64_t n_steps_ = 0;
  double t0_ = 0;
  double E_ref_ = 0;     ///< stored energy the balance is referred to, J
  double E_switch_ = 0;  ///< committed switching energy, J
  std::array<double, 2 * kMaxPlanets> k_prev_{}, d2_prev_{};  ///< k and delta^2 at the
                                                              ///< start of the last step
  bool have_prev_ = false;

  // Drum-angle history: a ring buffer of samples every stride_ steps.
  std::vector<Sample> hist_;    ///< capacity a power of two
  std::int64_t hist_mask_ = 0;  ///< capacity - 1
  std::int64_t hist_head_ = 0;  ///< absolute index of the next sample to write
  std::int64_t hist_size_ = 0;  ///< valid samples
  int stride_ = 1;
  mutable std::int64_t cursor_ = 0;  ///< search hint: absolute index of the last hit

  Eval scratch_;  ///< per-stage evaluation buffer of step()
  mutable Eval cache_;
  mutable bool cache_valid_ = false;
};

}  // namespace shearer::reference
