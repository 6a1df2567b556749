// The model structs: every parameter of the cutting drive in SI units, loaded once from a
// model file and never changed afterwards. Nothing here depends on Simbody, urdfdom or an
// XML parser; the loader (model_io.h) fills these structs and the builder reads them. Where a
// force element has a parameter struct of its own (the machine, the DTC drive, the grid, the
// ideal drive, the mesh law, the shaft law), the model holds that struct itself: each value is
// declared once, in forces/, and reaches the force element without a copy.
// The defaults of a model are the schema's alone (model/schema.cpp, listed in
// models/README.md): the fields here start at zero, the loader fills every one, and a model
// built in code sets every field it uses.
#pragma once

#include <string>
#include <vector>

#include "forces/dtc_controller.h"
#include "forces/gear_mesh_law.h"
#include "forces/grid_supply.h"
#include "forces/ideal_drive_law.h"
#include "forces/induction_machine.h"
#include "forces/shaft_coupling_law.h"

namespace shearer {

/// Where a value was read from, for messages: file, 1-based line, element name.
struct SourceRef {
  std::string file;     ///< model file path as given by the user
  int line = 0;         ///< 1-based line in the file, 0 when not from a file
  std::string element;  ///< XML element name, e.g. "shearer:planetary"
};

/// One rigid body taken from a URDF link: mass and polar inertia about its own z axis.
struct BodyParams {
  std::string link;  ///< URDF link name
  double mass = 0;   ///< kg
  double J = 0;      ///< polar moment of inertia about the rotation axis, kg m^2
  double x = 0;      ///< axis position in the housing frame, m (from the URDF joint origin)
  double y = 0;      ///< axis position in the housing frame, m
  SourceRef where;
};

/// Shape of the mesh-stiffness wave over one mesh cycle (docs/theory.md section 3.2).
enum class StiffnessShape {
  Rectangular,  ///< k_double while two pairs are in contact, else k_single
  Geometry,     ///< the mesh stiffness of the tooth geometry (docs/tvms.md)
};

/// The gear steel and the tooth root, for the mesh stiffness from the tooth geometry.
struct ToothBodyParams {
  double dedendum = 0;  ///< dedendum coefficient h_f*, -, in [1, 1.5]
  double E = 0;         ///< Young's modulus, Pa, > 0
  double nu = 0;        ///< Poisson's ratio, -, in [0, 0.5)
};

/// Stiffness, damping, error and backlash of one gear mesh (docs/theory.md sections 3.1-3.2):
/// the mesh law's own parameters (GearMeshParams: k_single, k_double, e_a, e_phase, backlash)
/// and how the model derives the rest of the law.
struct MeshParams : GearMeshParams {
  double zeta = 0;  ///< mesh damping ratio, -, >= 0
  StiffnessShape shape = StiffnessShape::Rectangular;
  SourceRef where;
};

/// Torsional shaft coupling between two bodies with a ratio (docs/theory.md section 2): the
/// coupling law's own parameters (ShaftCouplingLaw: k, c, ratio) and the two bodies.
/// e = theta_from - ratio * theta_to, T = k e + c de/dt; torque on "from" -T, on "to" +ratio T.
struct ShaftParams : ShaftCouplingLaw {
  std::string from;  ///< driving body (link name)
  std::string to;    ///< driven body (link name)
  SourceRef where;
};

/// The gear of the planetary a tooth fault is on.
enum class FaultGear { Sun, Planet, Ring };
/// What is wrong with a faulted tooth (docs/tvms.md section 4).
enum class FaultType { RootCrack, Spall, Missing };
/// Depth of a root crack across the face: the same everywhere, or falling linearly to 0.
enum class CrackProfile { Uniform, Linear };

/// One faulted tooth of the planetary (docs/tvms.md section 4), declared by <shearer:fault>.
/// Only the values of its type are used; the others keep the schema's defaults.
struct ToothFaultParams {
  FaultGear gear = FaultGear::Planet;  ///< which gear
  int planet = 0;                      ///< planet number, 1..N for a planet tooth, else 0
  int tooth = 0;                       ///< tooth number, 0..z-1 (docs/tvms.md section 9)
  FaultType type = FaultType::RootCrack;
  /// Root crack depth as a fraction of q_c = h_root / sin(crack_angle), the depth at which the
  /// crack reaches the tooth centre line (h_root the half-thickness at the root circle), -,
  /// in (0, 1].
  double crack_depth = 0;
  double crack_angle = 0;           ///< crack angle nu to the tooth centre line, rad
  double crack_width_fraction = 0;  ///< share of the face width the crack spans, -, in (0, 1]
  CrackProfile crack_profile = CrackProfile::Uniform;
  double spall_width = 0;     ///< spall extent across the face, m, below the face width
  double spall_length = 0;    ///< spall extent along the involute profile, m
  double spall_position = 0;  ///< spall centre on the flank, - (0 root end of the involute, 1 tip)
  SourceRef where;
};

/// The planetary stage: sun input, carrier output, ring held by a torsional support.
struct PlanetaryParams {
  int N = 0;                              ///< number of planets, >= 1
  int z_s = 0;                            ///< sun teeth
  int z_p = 0;                            ///< planet teeth
  int z_r = 0;                            ///< ring teeth
  double module = 0;                      ///< module, m
  double alpha = 0;                       ///< pressure angle, rad
  double face_width = 0;                  ///< face width, m
  double addendum = 0;                    ///< addendum coefficient h_a*, - (tip radius r + h_a* m)
  ToothBodyParams teeth;                  ///< dedendum and steel of the three gears
  double r_bore_sun = 0;                  ///< sun bore radius, m, below its root radius
  double r_bore_planet = 0;               ///< planet bore radius, m, below its root radius
  double r_rim_ring = 0;                  ///< ring rim outer radius, m, above its root radius
  std::vector<double> planet_angles;      ///< phi_n, rad, one per planet (resolved)
  double gamma_rs = 0;                    ///< sun/ring mesh phase offset, cycles in [0, 1)
  MeshParams sun_planet;                  ///< external meshes
  MeshParams ring_planet;                 ///< internal meshes
  double k_r = 0;                         ///< ring support stiffness, N m/rad, > 0
  double c_r = 0;                         ///< ring support damping, N m s/rad, >= 0
  BodyParams sun, planet, carrier, ring;  ///< planet: one planet's inertia, used N times
  std::vector<ToothFaultParams> faults;   ///< faulted teeth, none for a healthy stage
  SourceRef where;
};

/// One explicit parallel-axis external spur pair (docs/theory.md section 3.4).
struct SpurStageParams {
  std::string name;
  std::string driver;     ///< link name of the driving gear's body
  std::string driven;     ///< link name of the driven gear's body
  int z_1 = 0;            ///< driver teeth
  int z_2 = 0;            ///< driven teeth
  double module = 0;      ///< m
  double alpha = 0;       ///< rad
  double face_width = 0;  ///< m
  double addendum = 0;    ///< -
  ToothBodyParams teeth;  ///< dedendum and steel of both gears
  double r_bore_1 = 0;    ///< driver bore radius, m, below its root radius
  double r_bore_2 = 0;    ///< driven bore radius, m, below its root radius
  double phase = 0;       ///< mesh cycle phase, cycles in [0, 1)
  MeshParams mesh;
  SourceRef where;
};

/// Front drum cuts with the full half turn; the rear drum engages over phi_u < pi.
enum class DrumPosition { Front, Rear };
/// Chip depth from the rotation over the last pick interval (default) or the instant speed.
enum class ChipDepthMode { Delayed, QuasiStatic };
/// Force law of one pick (docs/theory.md section 4), in the order of the schema's words.
enum class DrumCuttingLaw { Goktan, Evans, Power };
/// Drum load element: the mean torque of Eq. 8 (default) or the sum over the engaged picks.
enum class DrumLoadForm { Mean, Picks };

/// Cutting drum and its Goktan load law (docs/theory.md section 4).
struct DrumParams {
  BodyParams body;
  double D = 0;        ///< pick-tip diameter, m
  int N_l = 0;         ///< transversal pick lines, >= 1
  int m_l = 0;         ///< picks in one transversal line (= N_pi), >= 1
  double alpha_a = 0;  ///< pick attack angle, rad
  double psi = 0;      ///< pick-coal friction angle, rad
  DrumPosition position = DrumPosition::Front;
  double H = 0;  ///< seam height, m (used for the rear drum)
  ChipDepthMode chip_depth = ChipDepthMode::Delayed;
  double kappa = 0;            ///< random load fluctuation, relative RMS, >= 0
  double fluct_bandwidth = 0;  ///< bandwidth of the fluctuation process, Hz
  DrumCuttingLaw cutting_law = DrumCuttingLaw::Goktan;  ///< force law of one pick
  double tip_angle = 0;        ///< cone tip angle of a pick (Evans law), rad, in (0, pi)
  double power_exponent = 0;   ///< exponent a of the power law, -, in (0, 4]
  double power_ref_depth = 0;  ///< reference depth h_r of the power law, m, > 0
  DrumLoadForm load = DrumLoadForm::Mean;  ///< mean-torque or pick-by-pick element
  double lacing = 0;  ///< angle between neighbouring lines' first picks, rad (resolved)
  double pick_strength_variation = 0;  ///< relative RMS of a pick pass's sigma_t, -, [0, 1)
  SourceRef where;
};

/// Coal seam strengths.
struct CoalParams {
  double sigma_t_hard = 0;  ///< tensile strength of the hard seam, Pa
  double sigma_t_soft = 0;  ///< tensile strength of the soft seam, Pa
  double sigma_c_hard = 0;  ///< compressive strength of the hard seam, Pa (Evans law)
  double sigma_c_soft = 0;  ///< compressive strength of the soft seam, Pa (Evans law)
  SourceRef where;
};

/// Operating point the model declares.
struct OperatingPoint {
  double w_m = 0;    ///< motor speed, rad/s
  double v_q = 0;    ///< haul speed, m/s
  bool hard = true;  ///< seam: hard (true) or soft
  SourceRef where;
};

/// Squirrel-cage induction machine (docs/theory.md section 5), rotor referred to the stator:
/// the machine's own parameters (InductionMachineParams: R_s, R_r, L_ls, L_lr, L_m, p), the
/// rotor body and the ratings.
struct MotorParams : InductionMachineParams {
  BodyParams body;     ///< rotor (and lumped parallel stages when no explicit stages)
  double P_rated = 0;  ///< rated power, W (informative)
  double V_rated = 0;  ///< rated RMS line-line voltage, V
  double f_rated = 0;  ///< rated frequency, Hz
  double I_rated = 0;  ///< rated RMS current, A (the default allowable current)
  SourceRef where;
};

/// Which supply drives the motor body, in the order of the schema's words.
enum class DriveType { Ideal, Dtc, Dol };

/// The drive of the motor body: which supply, and the parameters of each (the force elements'
/// own structs). Every model has the ideal source: it drives the motor body with
/// type="ideal" and with a scenario's `--drive ideal`, whatever the model's own drive. The
/// parameters of the kinds not selected are the file's (checked) or the schema's defaults;
/// they are not written and not compared.
struct DriveParams {
  DriveType type = DriveType::Ideal;
  IdealDriveLaw ideal;  ///< the ideal source (type="ideal" or a scenario's --drive ideal)
  DtcParams dtc;        ///< the DTC inverter, used when type is Dtc
  GridSupply grid;      ///< the grid, direct on line, used when type is Dol
  SourceRef where;

  /// The DTC inverter, or nullptr when the model selects another kind.
  const DtcParams* selectedDtc() const { return type == DriveType::Dtc ? &dtc : nullptr; }
  /// The grid supply, or nullptr when the model selects another kind.
  const GridSupply* selectedGrid() const { return type == DriveType::Dol ? &grid : nullptr; }
};

/// A whole loaded model: the cutting drive from motor to drum.
struct Model {
  std::string name;         ///< URDF robot name
  std::string source_file;  ///< file it was loaded from ("" when built in code)
  MotorParams motor;
  DriveParams drive;
  std::vector<BodyParams> shafts;       ///< extra bodies of explicit parallel stages
  std::vector<SpurStageParams> stages;  ///< explicit parallel stages, empty = lumped
  ShaftParams input_shaft;              ///< motor (or last stage body) -> sun
  PlanetaryParams planetary;
  ShaftParams output_shaft;  ///< carrier -> drum, ratio 1
  DrumParams drum;
  CoalParams coal;
  OperatingPoint op;
};

}  // namespace shearer
