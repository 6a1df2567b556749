// Modal analysis of the drive train (docs/theory.md section 7): natural frequencies and mode shapes
// per meshing condition, K phi = w^2 M phi, with M from Simbody's mass matrix of the same system
// the simulations use and K from its force elements; the Campbell diagram's crossings; and
// the match of spectrogram ridges against the modes.
//
// The linearization is about the unloaded train with the drive (ideal PI) and the drum load
// left out, so the train is free-free with the ring supported: exactly one rigid-body mode,
// at 0 Hz. Every force law of the torsional model is linear in q at a frozen stiffness, so
// the static preload of an operating point does not enter K; the operating point only fixes
// which meshes are in single- or double-tooth contact (the meshing condition).
#pragma once

#include <Simbody.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "forces/gear_mesh.h"
#include "model/model.h"
#include "system/drive_train.h"

namespace shearer {

/// One natural mode of one meshing condition.
struct ModeInfo {
  double f_hz = 0;  ///< natural frequency, Hz (about 0 for a rigid-body mode)
  /// "rigid" (f below the rigid threshold), "planet" (the planet coordinates' kinetic shares
  /// add up to at least kPlanetModeShare; in the uniform conditions only they move),
  /// "drive-shaft" (those of the bodies on the motor-sun shaft, motor, explicit stage bodies
  /// and sun, exceed kDriveShaftShare) or "rotational" (the rest: drum, carrier, ring and
  /// whole-train modes). See kinetic_share.
  std::string kind;
  /// Mode shape over ModalResult::coordinates (rad; planet angles relative to the carrier),
  /// scaled so that its largest component is +1.
  std::vector<double> shape;
  /// Kinetic share of each coordinate, M_ii phi_i^2 / sum_k M_kk phi_k^2, -, summing to 1.
  std::vector<double> kinetic_share;
  /// Coordinates whose kinetic share is at least kDominantShare, largest share first.
  std::vector<std::string> dominant;
};

/// A meshing condition: the contact state of every planetary mesh.
struct MeshCondition {
  /// "single" (every mesh single-tooth), "double" (every mesh double-tooth), "mean" (every
  /// mesh at its duty-cycle mean stiffness) or "mix1", "mix2", ... (the combinations that
  /// occur over one mesh cycle, in the order they first occur).
  std::string name;
  std::vector<bool> sp_double;  ///< sun-planet mesh n in double-tooth contact (empty: mean)
  std::vector<bool> rp_double;  ///< ring-planet mesh n in double-tooth contact (empty: mean)
  /// Fraction of one planetary mesh cycle this contact state occupies, - in [0, 1]; 0 for the
  /// mean and for a uniform condition that never occurs with the model's phasing.
  double cycle_fraction = 0;
  /// A mesh-cycle position (teeth passed since the reference, in [0, 1)) where the state
  /// holds: the middle of its longest interval; -1 when it never occurs (and for the mean).
  double tau = -1;
  /// true: a position condition (phaseCondition): every planetary mesh has the stiffness its
  /// law gives at mesh-cycle position tau (the tooth-geometry TVMS, or the rectangular law's
  /// value there), sp_k and rp_k; sp_double and rp_double say which meshes have more than
  /// one tooth pair in contact there.
  bool at_position = false;
  std::vector<double> sp_k;  ///< sun-planet mesh stiffness of planet n (position only), N/m
  std::vector<double> rp_k;  ///< ring-planet mesh stiffness of planet n (position only), N/m
};

/// Modes of every meshing condition of one model.
struct ModalResult {
  /// Coordinate names in Simbody's mobility order: theta_m, theta_<link> for each explicit
  /// stage body, theta_s, theta_c, theta_p1..theta_pN, theta_r, theta_d.
  std::vector<std::string> coordinates;
  std::vector<MeshCondition> conditions;
  /// modes[c][j]: mode j of condition c, ascending frequency; mode 0 is the rigid-body mode,
  /// so mode j >= 1 is the j-th natural frequency of the paper's kind.
  std::vector<std::vector<ModeInfo>> modes;
};

/// Kinetic share the planets must hold for a "planet" mode, -: a planet mode of a mixed
/// condition moves the sun, ring and carrier a little.
constexpr double kPlanetModeShare = 0.9;
/// Kinetic share the motor-sun shaft bodies must exceed for a "drive-shaft" mode, -.
constexpr double kDriveShaftShare = 0.5;
/// A coordinate is dominant when its kinetic share reaches this value, -.
constexpr double kDominantShare = 0.1;

/// How K is obtained.
enum class StiffnessMethod {
  Analytic,         ///< sum of k g g^T over the force elements, g the deflection gradient
  FiniteDifference  ///< central difference of Simbody's generalized forces in q
};

/// Options of analyzeModes().
struct ModalOptions {
  StiffnessMethod stiffness = StiffnessMethod::Analytic;
  /// Mesh force form of the Simbody system (matters for the finite-difference path only).
  MeshForceForm mesh_form = MeshForceForm::Generalized;
  bool combinations = true;         ///< also the combinations that occur over one mesh cycle
  double rigid_threshold_hz = 0.1;  ///< a mode below this frequency is rigid, Hz
  double fd_step = 1e-6;            ///< finite-difference step on every q, rad
  /// Mesh-cycle positions (teeth passed, each in [0, 1)) analysed as well, as position
  /// conditions (phaseCondition), after the conditions of meshConditions().
  std::vector<double> phases;
};

/// Natural frequencies and modes of `model` for every meshing condition of meshConditions().
/// Explicit parallel-stage meshes are single-tooth in "single", double-tooth in "double" and
/// at their mean stiffness otherwise (their mesh cycle is not the planetary one).
ModalResult analyzeModes(const Model& model, const ModalOptions& options = {});

/// The meshing conditions of a model: single, double, mean, then (if `combinations`) every
/// distinct mixed contact state over one planetary mesh cycle, from the planet phasing and
/// the contact ratios (exact interval boundaries, not a sampled scan). A uniform state that
/// occurs is reported in "single" or "double" with its fraction, not again as a mix.
std::vector<MeshCondition> meshConditions(const Model& model, bool combinations = true);

/// `x` in the fewest significant digits (at most 17) that read back as exactly `x`
/// ("0.2", "0.2000001", "0.9999999"): distinct values give distinct text.
std::string shortestDecimal(double x);

/// The position condition at mesh-cycle position tau (teeth passed, in [0, 1)), named
/// "tau<value>" with the value in shortestDecimal() (distinct positions, distinct names): each
/// planetary mesh n at xi = tau + gamma_n, the mesh-cycle coordinate setMeshCyclePosition(tau)
/// gives it, with its stiffness there (explicit parallel-stage meshes at their mean). Throws
/// std::invalid_argument for tau outside [0, 1).
MeshCondition phaseCondition(const Model& model, double tau);

/// Build options of the system the modal analysis linearizes: no load, no drive, no damping,
/// no profile error, rectangular switching kept (mean stiffness when `switching` is false).
BuildOptions modalBuildOptions(MeshForceForm form, bool switching = true);

/// Puts the planetary of `train` in rigid rolling (no mesh deflected, ring at 0) at mesh-cycle
/// position tau (teeth passed): theta_c = 2 pi tau / z_r, theta_s - theta_c = 2 pi tau / z_s,
/// theta_p = -2 pi tau / z_p; motor and drum follow through their shafts when directly
/// coupled, explicit stage bodies stay at 0. Velocities zero.
void setMeshCyclePosition(const DriveTrain& train, SimTK::State& s, double tau);

/// Mobility-space mass matrix M from Simbody, kg m^2 (state realized to Position or later).
Eigen::MatrixXd calcMassMatrix(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s);

/// Generalized forces f = f_mobility + J^T F_body of every force element at state `s`, N m
/// (realizes a copy to Dynamics).
Eigen::VectorXd calcGeneralizedForces(const SimTK::MultibodySystem& system, const SimTK::State& s);

/// K = -df/dq by central differences of step h (rad) on each q, symmetrized, N m/rad.
Eigen::MatrixXd calcStiffnessFD(const SimTK::MultibodySystem& system, const SimTK::State& s,
                                double h);

/// Analytic K of `train` with its planetary meshes in `condition`, N m/rad: the shafts, the
/// ring support and each mesh k g g^T, g the gradient of the deflection over the mobilities.
Eigen::MatrixXd calcAnalyticStiffness(const DriveTrain& train, const SimTK::State& s,
                                      const MeshCondition& condition);

/// Eigen-solution of K phi = w^2 M phi.
struct EigenModes {
  Eigen::VectorXd f_hz;    ///< natural frequencies, ascending, Hz (negative eigenvalues -> 0)
  Eigen::MatrixXd shapes;  ///< column j: mode j, mass-normalized (phi^T M phi = 1)
};
/// Solves with Eigen's GeneralizedSelfAdjointEigenSolver; M symmetric positive definite,
/// K symmetric. Throws std::runtime_error when the solver fails.
EigenModes solveModes(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M);

/// Analytic damping matrix C of `train` with its planetary meshes in `condition`, N m s/rad:
/// sum of c g g^T over the same springs as calcAnalyticStiffness(), with c the damping of each
/// force element as built (zero when the train was built without damping). Contact states
/// do not change c.
Eigen::MatrixXd calcAnalyticDamping(const DriveTrain& train, const SimTK::State& s,
                                    const MeshCondition& condition);

/// A linear output of the linearized train, y = c_q . q + c_v . qdot + c_a . qdd, in the unit
/// of its name.
struct LinearOutput {
  std::string name;     ///< symbol_unit, as in timeseries.csv ("T_sun_Nm", "alpha_d_rad_s2")
  Eigen::VectorXd c_q;  ///< coefficient per mobility angle, unit of y per rad
  Eigen::VectorXd c_v;  ///< coefficient per mobility speed (a damper's term), per rad/s
  Eigen::VectorXd c_a;  ///< coefficient per mobility acceleration, unit of y per rad/s^2
};

/// The outputs of `train` linearized as in analyzeModes() for `condition`, in this order:
/// alpha_d_rad_s2 and alpha_s_rad_s2 (drum and sun angular accelerations), T_sun_Nm
/// (i_mp (k_mp e_ms + c_mp de_ms/dt)), T_cd_Nm, T_ring_Nm (-(k_r theta_r + c_r w_r)), then
/// F_sp<n>_N and F_rp<n>_N for each planet n (the stiffness of the condition times the
/// deflection plus the mesh damping times its rate). The damper terms (c_v) are those of
/// the train as built (zero when it was built without damping). Signs as the simulation's columns
/// (docs/theory.md section 8).
std::vector<LinearOutput> linearOutputs(const DriveTrain& train, const SimTK::State& s,
                                        const MeshCondition& condition);

/// Amplitude of each output in each undamped mode, column j of `shapes` a mass-normalized
/// mode at w_j = 2 pi f_hz[j] (rad/s), when its modal coordinate vibrates as
/// eta_j = cos(w_j t) (phi^T M phi = 1, so eta is in kg^0.5 m): the in-phase part
/// y_j = c_q . phi_j - w_j^2 c_a . phi_j and the quadrature part w_j c_v . phi_j of the
/// damper terms. Returns [j][output], the signed in-phase part when c_v . phi_j = 0, else
/// the amplitude sqrt(in-phase^2 + quadrature^2) with the in-phase part's sign; unit of y
/// per kg^0.5 m.
std::vector<std::vector<double>> modalOutputAmplitudes(const EigenModes& modes,
                                                       const std::vector<LinearOutput>& outputs);

/// Participation of every mode of one meshing condition in every linear output.
struct ConditionParticipation {
  MeshCondition condition;
  std::vector<double> f_hz;  ///< natural frequencies, ascending, Hz (index 0 the rigid mode)
  /// Modal damping ratio phi^T C phi / (2 w) of each mode, - (the diagonal of the modal
  /// damping matrix, C from calcAnalyticDamping(); 0 for the rigid mode).
  std::vector<double> zeta;
  /// Largest off-diagonal |phi_i^T C phi_j| / (2 sqrt(w_i w_j)) over j != i, -: how far the
  /// damping is from proportional for mode i (small against zeta: the diagonal suffices).
  std::vector<double> zeta_coupling;
  /// per_unit_coordinate[j][o]: output o when mode j's mass-normalized coordinate is 1,
  /// unit of the output per kg^0.5 m (signed).
  std::vector<std::vector<double>> per_unit_coordinate;
  /// per_root_joule[j][o]: amplitude of output o when mode j vibrates alone with 1 J of
  /// energy (peak kinetic energy 0.5 w^2 eta^2 = 1 J), |y_j| sqrt(2) / w_j, unit of the
  /// output per J^0.5; 0 for the rigid mode.
  std::vector<std::vector<double>> per_root_joule;
};

/// Participation of the modes `modes` (mass-normalized) in `outputs`, with the modal
/// damping of damping matrix C (N m s/rad, same coordinates); modes below rigid_hz (Hz) are
/// rigid (zeta and per_root_joule 0). `condition` is copied into the result.
ConditionParticipation modalParticipation(const EigenModes& modes, const Eigen::MatrixXd& C,
                                          const std::vector<LinearOutput>& outputs,
                                          const MeshCondition& condition, double rigid_hz);

/// Modal participation of a model: the outputs of linearOutputs() (same order in
/// `outputs`) for every mode of every condition of meshConditions(model, combinations),
/// with the linearization of analyzeModes() (analytic K) and the modal damping from the
/// model's mesh, shaft and ring-support damping.
struct ParticipationResult {
  std::vector<std::string> coordinates;  ///< as ModalResult::coordinates
  std::vector<std::string> outputs;      ///< output names
  std::vector<ConditionParticipation> conditions;
};
ParticipationResult analyzeParticipation(const Model& model, bool combinations = false);

/// 20 log10 of per_root_joule[j][o] over its largest value among the non-rigid modes of the
/// same condition, dB (0 for the mode in which output o shows most; -inf for a zero).
double participationDb(const ConditionParticipation& c, int mode, int output);

/// The table of natural frequencies (Hz) per meshing condition in the style of the paper's
/// Table 2: one row per mode, one column per condition, then a legend of the mixed states.
std::string formatFrequencyTable(const ModalResult& result);

/// Planetary mesh frequency at drum speed w_d (rad/s), Hz: z_r |w_c - w_r| / 2 pi with the
/// ring still and w_c = ratio_cd w_d (the carrier-drum shaft's ratio).
double meshFrequencyHz(const Model& model, double w_d);

/// One crossing of the Campbell diagram: order k of the mesh frequency meets a mode.
struct CampbellCrossing {
  int mode_index = 0;     ///< index into the condition's modes
  std::string condition;  ///< meshing condition name
  int order = 0;          ///< mesh-frequency order k, >= 1
  double f_hz = 0;        ///< natural frequency, Hz
  double w_d = 0;         ///< drum speed where k f_mesh(w_d) = f_hz, rad/s
};

/// Every crossing of orders k1..k2 with the non-rigid modes of the named conditions at drum
/// speeds in [w_lo, w_hi] (rad/s), sorted by condition, mode, order.
std::vector<CampbellCrossing> campbellCrossings(const ModalResult& result, const Model& model,
                                                const std::vector<std::string>& conditions,
                                                double w_lo, double w_hi, int k1, int k2);

/// A spectrogram ridge set against the natural frequencies.
struct RidgeMatch {
  double f_ridge = 0;     ///< ridge frequency, Hz (as given)
  double f_mode = 0;      ///< nearest non-rigid natural frequency over all conditions, Hz
  std::string condition;  ///< its condition; "" when no mode lies within the tolerance
  int mode_index = -1;    ///< its index in that condition's modes; -1 when none within tolerance
  int mesh_order = 0;     ///< round(f_ridge / f_mesh), 0 when f_mesh <= 0
  double relative_error = 0;  ///< |f_ridge - f_mode| / f_mode, -
};

/// One match per ridge, in the order given: the nearest non-rigid mode of any condition, a
/// hit when within tolerance_rel (relative, -); f_mesh_hz the mesh frequency at the ridge's
/// time (Hz) for its order.
std::vector<RidgeMatch> matchRidges(const ModalResult& result,
                                    const std::vector<double>& ridge_freqs_hz, double f_mesh_hz,
                                    double tolerance_rel);

}  // namespace shearer
