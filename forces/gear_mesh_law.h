// The law of a gear mesh along its line of action (docs/theory.md sections 3.1-3.2): the
// stiffness over the mesh cycle, the profile error, the backlash and the damping. No Simbody
// here: the adapter that applies it is forces/gear_mesh.h.
#pragma once

#include <vector>

namespace shearer {

/// The rectangular law alternates one and two tooth pairs in contact, so it holds for
/// contact ratios 1 <= eps < 2; from 2 on, two and three pairs alternate.
constexpr double kMaxRectangularContactRatio = 2.0;

/// Mean of the rectangular law's stiffness over one mesh cycle, N/m: d k_double +
/// (1 - d) k_single with d = eps - 1 the share of the cycle two pairs are in contact, k_double
/// from eps >= 2 on; k_single itself for a constant law (k_single == k_double), exactly.
inline double rectangularMeanStiffness(double k_single, double k_double, double eps) {
  if (eps >= 2.0 || k_single == k_double) return k_double;
  const double duty = eps - 1.0;
  return duty * k_double + (1.0 - duty) * k_single;
}

/// What a model declares of a mesh's law (models/README.md, shearer:mesh): the stiffnesses of
/// the rectangular law, the profile error and the backlash. The contact ratio, the damping and
/// the geometry law's tables are derived when the train is built (GearMeshLaw).
struct GearMeshParams {
  double k_single = 0;  ///< single-pair stiffness, N/m, > 0
  double k_double = 0;  ///< double-pair stiffness, N/m, > 0
  double e_a = 0;       ///< profile error amplitude, m, >= 0
  double e_phase = 0;   ///< profile error phase, rad
  double backlash = 0;  ///< total backlash, m, >= 0
};

/// The mesh law along the line of action.
///
///   xi            mesh cycle coordinate (teeth passed), -
///   k(xi)         rectangular: k_double for frac(xi) < eps - 1, else k_single, N/m;
///                 geometry (k_pair given): sum of k_pair(frac(xi) + j) over the pairs in
///                 contact, j = 0, 1, ... with frac(xi) + j < eps: a pair enters at
///                 frac(xi) = 0 and leaves eps cycles later, N/m
///   e(xi)         e_a sin(2 pi xi + e_phase), profile error, m
///   delta         deflection along the line of action, m (positive = teeth pressed)
///   F             k(xi) * d + c * d(delta)/dt, N, with d = delta, or with backlash b > 0 the
///                 dead band d = delta -/+ b/2 outside |delta| <= b/2 and F = 0 inside.
struct GearMeshLaw : GearMeshParams {
  double eps = 1.5;  ///< contact ratio, -, 1 <= eps < kMaxRectangularContactRatio
  double c = 0;      ///< mesh damping, N s/m, >= 0
  /// Single-pair stiffness along the path of contact, N/m (each > 0), at pair progress
  /// s_i = i eps / (n - 1) mesh cycles, i = 0 .. n - 1 (n >= 2), linearly interpolated: the
  /// geometry law. Empty: the rectangular law (k_single, k_double).
  std::vector<double> k_pair;
  /// Faulted pairs of the geometry law (docs/tvms.md section 8): the pair that entered contact
  /// at mesh cycle m (xi = m at its entry) takes the table fault_tables[pair_tables[m mod P]],
  /// P = pair_tables.size(), or k_pair where that entry is kHealthyPair. Each table has the
  /// points of k_pair, N/m (each >= 0: 0 for a missing tooth). Empty: every pair takes k_pair.
  std::vector<std::vector<double>> fault_tables;
  std::vector<int> pair_tables;
  /// The entry of pair_tables of a healthy pair.
  static constexpr int kHealthyPair = -1;

  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
  /// Stiffness at mesh-cycle coordinate xi, N/m.
  double stiffness(double xi) const;
  /// Whether some pair has a fault table.
  bool hasFaults() const { return !pair_tables.empty(); }
  /// Single-pair stiffness of the geometry law at pair progress s (mesh cycles since the pair
  /// entered contact, 0 <= s <= eps), N/m.
  double pairStiffness(double s) const;
  /// The same interpolation in a table with the points of k_pair, N/m.
  double tableStiffness(const std::vector<double>& table, double s) const;
  /// The healthy single-pair stiffness of the geometry law and everything derived from it
  /// below (mean, least, largest) leave the fault tables out: the damping and the modal
  /// conditions of a faulted mesh are those of the healthy one.
  /// Mean of k(xi) over one mesh cycle, N/m: d k_double + (1 - d) k_single, d = eps - 1, for
  /// the rectangular law, the integral of k_pair over [0, eps] for the geometry law.
  double meanStiffness() const;
  /// Least and largest k(xi) over one mesh cycle, N/m: k_single and k_double for the
  /// rectangular law; for the geometry law the extremes of the interpolant, taken at the
  /// table points and on both sides of a pair's entry and exit.
  double minStiffness() const;
  double maxStiffness() const;
  /// Profile error e(xi), m.
  double error(double xi) const;
  /// de/dxi, m per cycle.
  double errorSlope(double xi) const;
  /// Elastic part of the deflection after the backlash dead band, m.
  double effectiveDeflection(double delta) const;
  /// True when the flanks touch at deflection delta (m): always without backlash, else
  /// outside the dead band |delta| <= b/2.
  bool inContact(double delta) const;
  /// Mesh force F for deflection delta (m), its rate (m/s) and position xi, N.
  double force(double delta, double delta_dot, double xi) const;
  /// Stored energy 0.5 k(xi) d^2 at deflection delta (m) and position xi, J.
  double energy(double delta, double xi) const;
  /// Power dissipated by the damping, c (d delta/dt)^2 in contact, else 0, W (>= 0).
  double dissipatedPower(double delta, double delta_dot) const;
};

}  // namespace shearer
