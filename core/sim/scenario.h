#pragma once
// A scenario: which model to assemble (a bench with one actuator, or the whole powertrain),
// its component data, inputs, initial state, run length, output rate and solver settings.
// Component sections may be file references (e.g. `engine: ../engine/gasoline_2p4l.yaml`).
#include <string>
#include <vector>

#include "core/actuator/dual_wedge.h"
#include "core/actuator/hydraulic.h"
#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"
#include "core/common/profile.h"
#include "core/driveline/driveline_spec.h"
#include "core/powertrain/engine.h"
#include "core/powertrain/gearbox.h"
#include "core/powertrain/torque_converter.h"
#include "core/powertrain/vehicle.h"
#include "core/shift/shift_calibration.h"
#include "core/sim/actuator_slots.h"
#include "core/sim/solver_options.h"

namespace wedgeshift {

// The actuator bench of paper §6.1: one dual-wedge actuator, plate speed prescribed.
struct BenchConfig {
  DualWedgeParams actuator;
  int orientation = 1;
  Profile current = Profile::Constant(0.0);       // A
  Profile plate_speed = Profile::Constant(0.0);   // rad/s, friction-plate speed (driveline frame)
  double theta_wb0 = 0.0, theta_wb_dot0 = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Nested<DualWedgeParams>{"actuator", &actuator, "dual-wedge actuator data"});
    a->Visit(Count{"orientation", &orientation, -1, 1, "+1 or -1 (actuator frame)", false});
    a->Visit(ProfileField{"current", &current, "current_A", 1.0, -100.0, 100.0,
                          "commanded motor current I_cmd(t)"});
    a->Visit(ProfileField{"plate_speed", &plate_speed, "plate_speed_rpm", kRpm, -20000.0,
                          20000.0, "friction-plate speed (the dyno's speed mode, paper §6.1)"});
    a->Visit(Quantity{"theta_wb0_rad", &theta_wb0, kUnit, -1.0, 1.0, "initial rotation", false});
    a->Visit(Quantity{"theta_wb_dot0_rad_s", &theta_wb_dot0, kUnit, -100.0, 100.0,
                      "initial rate", false});
  }
  void Validate(const std::string& where) const {
    WedgeActuatorSlot::ValidateOrientation(where, orientation);
  }
};

// Engine + torque converter + gearbox + compliant shaft + vehicle, with actuators on clutches.
struct PowertrainConfig {
  EngineParams engine;
  TorqueConverterParams converter;
  GearboxSpec gearbox;
  VehicleParams vehicle;
  double J_out = 0.05;  // kg·m², gearbox output-side inertia (not printed: MODEL.md §4)
  std::vector<std::string> locked;  // clutches held rigidly (the gear, or the common clutch)
  std::vector<std::string> held;    // actuated clutches stuck at the start (stick/slip events)
  ShiftCalibration shift;           // optional clutch-to-clutch shift (kind: none = no shift)
  std::vector<WedgeActuatorSlot> wedge_actuators;
  std::vector<HydraulicActuatorSlot> hydraulic_actuators;
  Profile throttle = Profile::Constant(0.0);  // fraction 0..1
  double engine_speed0 = 0.0;   // rad/s
  double vehicle_speed0 = 0.0;  // m/s
  double input_speed0 = 0.0;    // rad/s; used only when the locked set leaves 2 DOF
  double output_torque0 = 0.0;  // N·m, initial shaft torque T_v (sets the initial twist)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Nested<EngineParams>{"engine", &engine, "engine map (A.1)"});
    a->Visit(Nested<TorqueConverterParams>{"converter", &converter, "torque converter (A.2-A.4)"});
    a->Visit(Nested<GearboxSpec>{"gearbox", &gearbox, "lever-analogy gearbox (MODEL.md §5)"});
    a->Visit(Nested<VehicleParams>{"vehicle", &vehicle, "vehicle and shaft (A.29-A.31)"});
    a->Visit(Quantity{"J_out_kgm2", &J_out, kUnit, 0.0, 100.0,
                      "gearbox output-side inertia (not printed in the paper)", false});
    a->Visit(TextList{"locked", &locked, "clutches held rigidly (leaving 1 or 2 DOF)"});
    a->Visit(TextList{"held", &held,
                      "actuated clutches stuck at the start: their torque is the reaction "
                      "until it exceeds the static capacity μ_s N R_cp F_n", false});
    a->Visit(Nested<ShiftCalibration>{"shift", &shift,
                                      "clutch-to-clutch shift calibration (paper §4)", false});
    a->Visit(NestedList<WedgeActuatorSlot>{"wedge_actuators", &wedge_actuators,
                                           "dual-wedge actuators", false});
    a->Visit(NestedList<HydraulicActuatorSlot>{"hydraulic_actuators", &hydraulic_actuators,
                                               "hydraulic actuators", false});
    a->Visit(ProfileField{"throttle", &throttle, "throttle_pct", kPercent, 0.0, 100.0,
                          "throttle opening α_th(t)"});
    a->Visit(Quantity{"engine_speed0_rpm", &engine_speed0, kRpm, 0.0, 8000.0, "initial engine speed"});
    a->Visit(Quantity{"vehicle_speed0_kmh", &vehicle_speed0, kKmh, -50.0, 300.0,
                      "initial vehicle speed"});
    a->Visit(Quantity{"input_speed0_rpm", &input_speed0, kRpm, -8000.0, 8000.0,
                      "initial gearbox input speed (2-DOF locked sets only)", false});
    a->Visit(Quantity{"output_torque0_Nm", &output_torque0, kUnit, -1e5, 1e5,
                      "initial output-shaft torque T_v: starts the shaft wound up (A.31)", false});
  }
};

struct Scenario {
  std::string name;
  std::string kind = "powertrain";  // "bench" | "powertrain" | "driveline"
  double t_end = 2.0;               // s
  double sample_rate = 1000.0;      // Hz, trajectory.csv rows
  SolverOptions solver;
  BenchConfig bench;
  PowertrainConfig powertrain;
  DrivelineConfig driveline;

  // Only the section that `kind` selects is read; the other one must be absent (anything in
  // it is reported as unknown keys rather than silently ignored).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "scenario name (used in reports)"});
    a->Visit(Choice{"kind", &kind, {"bench", "powertrain", "driveline"},
                        "which model to assemble"});
    a->Visit(Quantity{"t_end_s", &t_end, kUnit, 1e-4, 1e4, "simulated time"});
    a->Visit(Quantity{"sample_rate_Hz", &sample_rate, kUnit, 1.0, 1e6,
                      "rows per second in trajectory.csv", false});
    a->Visit(Nested<SolverOptions>{"solver", &solver, "CVODE settings", false});
    constexpr bool all = ListsAllKeys<Archive>::value;
    if (kind == "bench" || all)
      a->Visit(Nested<BenchConfig>{"bench", &bench, "actuator bench (paper §6.1)"});
    else
      a->Visit(Nested<NoKeys>{"bench", &unused_, "only with kind: bench", false});
    if (kind == "powertrain" || all)
      a->Visit(Nested<PowertrainConfig>{"powertrain", &powertrain, "powertrain model"});
    else
      a->Visit(Nested<NoKeys>{"powertrain", &unused_, "only with kind: powertrain", false});
    if (kind == "driveline" || all)
      a->Visit(Nested<DrivelineConfig>{"driveline", &driveline,
                                       "generic driveline: members, shafts, gears, clutches, "
                                       "torques (docs/driveline.md)"});
    else
      a->Visit(Nested<NoKeys>{"driveline", &unused_, "only with kind: driveline", false});
  }

 private:
  NoKeys unused_;
};

}  // namespace wedgeshift
