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
