// The motor bench (README.md, motor_bench): a model's induction motor alone on a load, as
// its own small Simbody system. One rotor body on a Pin about z (the motor's J_m plus an
// optional load inertia, rigidly coupled), the motor element on the DTC inverter or on the
// grid, a BenchLoad (forces/bench_load.h) and the RunMonitor a run loop needs.
#pragma once

#include <Simbody.h>

#include <optional>
#include <string>

#include "forces/bench_load.h"
#include "forces/dtc_controller.h"
#include "forces/dtc_induction_motor.h"
#include "forces/grid_induction_motor.h"
#include "forces/induction_machine.h"
#include "forces/induction_motor_element.h"
#include "model/model.h"
#include "sim/run_monitor.h"

namespace shearer {

/// What a bench run changes from the model's motor and drive data; an unset value keeps the
/// model's. SI units.
struct MotorBenchOverrides {
  std::optional<double> R_s;   ///< stator resistance, ohm
  std::optional<double> R_r;   ///< rotor resistance referred to the stator, ohm
  std::optional<double> L_ls;  ///< stator leakage inductance, H
  std::optional<double> L_lr;  ///< rotor leakage inductance referred to the stator, H
  std::optional<double> L_m;   ///< magnetizing inductance, H
  std::optional<int> poles;    ///< number of poles 2 p (even)
  std::optional<double> J_m;   ///< rotor inertia, kg m^2
  /// true: DTC inverter; false: the grid, direct on line (default: the model's drive, the
  /// inverter for an ideal drive).
  std::optional<bool> dtc;
  std::optional<double> V_line;                 ///< DOL: RMS line-line voltage, V
  std::optional<double> f_grid;                 ///< DOL: frequency, Hz
  std::optional<WindingConnection> connection;  ///< DOL: winding connection
  std::optional<double> t_on;                   ///< switch-on time, s
  std::optional<double> w_ref;                  ///< DTC: speed reference, rad/s
  std::optional<double> ramp_max;               ///< DTC: reference rate limit, rad/s^2
  BenchLoadKind load = BenchLoadKind::None;     ///< the load law
  std::optional<double> T_L;                    ///< load torque at w_L, N m
  std::optional<double> w_L;                    ///< speed of T_L, rad/s
  double J_load = 0;                            ///< extra inertia on the rotor, kg m^2
};

/// Everything a bench run uses, resolved from the model and the overrides. SI units.
struct MotorBenchSpec {
  std::string model_name;          ///< the model's name
  InductionMachineParams machine;  ///< the machine data (ohm, H, pole pairs)
  double J_m = 0;                  ///< rotor inertia, kg m^2
  double J_load = 0;               ///< extra load inertia on the rotor, kg m^2
  double I_rated = 0;              ///< rated RMS current of the model, A (0: unknown)
  double T_rated = 0;              ///< P_rated / synchronous speed at the rated frequency, N m
  bool dtc = true;                 ///< DTC inverter (true) or direct on line
  DtcParams drive;                 ///< inverter data (DTC)
  GridSupply grid;                 ///< grid data (DOL)
  double w_ref = 0;                ///< DTC speed reference applied at t_on, rad/s
  double t_on = 0;                 ///< switch-on time, s
  BenchLoadParams load;            ///< the load law (N m, rad/s)
  double step = 0;                 ///< fixed integrator step, s
  double w_max = 0;  ///< largest speed the scenario asks for, rad/s (a runaway guard's base)
  /// Rotor plus load inertia, kg m^2.
  double J_total() const { return J_m + J_load; }
};

/// True when the bench runs on the DTC inverter: the override, else the model's drive
/// unless it is direct on line.
bool motorBenchUsesDtc(const Model& model, const MotorBenchOverrides& o);

/// Resolves and validates the bench: the model's motor and drive data with the overrides,
/// the integrator step (the DTC sample period in equal parts of at most 10 us; 1000 steps
/// per grid period, at most 20 us, direct on line), the load's speed defaults and its
/// standstill band. Throws std::invalid_argument naming a bad value.
MotorBenchSpec resolveMotorBench(const Model& model, const MotorBenchOverrides& o);

/// The bench system built from a resolved spec, and named access to its parts and signals.
class MotorBench {
 public:
  explicit MotorBench(const MotorBenchSpec& spec);
  MotorBench(const MotorBench&) = delete;
  MotorBench& operator=(const MotorBench&) = delete;

  /// The resolved spec the bench was built from.
  const MotorBenchSpec& getSpec() const { return spec_; }
  /// The bench's Simbody system (the rotor, the motor, the load, the monitor).
  SimTK::MultibodySystem& updSystem() { return system_; }
  /// The bench's Simbody system, read-only.
  const SimTK::MultibodySystem& getSystem() const { return system_; }
  /// The motor element, whatever its supply (owned by the system).
  const InductionMotorElement& getMotor() const { return *motor_; }
  /// The motor on the DTC inverter, or nullptr direct on line.
  const DtcInductionMotor* getDtcMotor() const { return dtc_; }
  /// The motor on the grid, or nullptr on the inverter.
  const GridInductionMotor* getGridMotor() const { return grid_; }
  /// The load element (owned by the system).
  const BenchLoad& getLoad() const { return *load_; }
  /// The periodic hook a run loop uses (added at build time, before any state exists).
  RunMonitor& updMonitor() const { return *monitor_; }

  /// The Model-realized default state at t = 0, at rest, demagnetized; on the inverter with
  /// no later switch-on, the speed reference already set.
  SimTK::State makeState() const;
  /// Rotor speed, rad/s.
  double getSpeed(const SimTK::State& s) const { return rotor_.getOneU(s, 0); }
  /// Kinetic energy of the rotor and the load inertia, J (State realized to Velocity).
  double calcKineticEnergy(const SimTK::State& s) const { return matter_.calcKineticEnergy(s); }

 private:
  MotorBenchSpec spec_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody::Pin rotor_;
  const InductionMotorElement* motor_ = nullptr;
  const DtcInductionMotor* dtc_ = nullptr;
  const GridInductionMotor* grid_ = nullptr;
  const BenchLoad* load_ = nullptr;
  RunMonitor* monitor_ = nullptr;
};

}  // namespace shearer
