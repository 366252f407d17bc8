#pragma once
// The config slots of the actuators a scenario installs on clutches: a dual wedge or a
// hydraulic piston, with its hardware data, its command profile and its initial state. The
// powertrain (core/sim/scenario.h) and the driveline (core/driveline/driveline_spec.h) read
// the same slots; core/sim/clutch_actuators.h makes the actuators from them.
#include <string>

#include "core/actuator/dual_wedge.h"
#include "core/actuator/hydraulic.h"
#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"
#include "core/common/profile.h"

namespace wedgeshift {

// One dual-wedge actuator installed on a clutch of the gearbox.
struct WedgeActuatorSlot {
  std::string clutch;           // gearbox clutch it presses
  int orientation = 1;          // maps the clutch slip into the actuator's frame (MODEL.md §2)
  DualWedgeParams hardware;
  Profile current = Profile::Constant(0.0);  // commanded motor current I_cmd(t), A
  double theta_wb0 = 0.0;       // rad, initial wedge-block rotation
  double theta_wb_dot0 = 0.0;   // rad/s

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"clutch", &clutch, "gearbox clutch this actuator presses"});
    a->Visit(Count{"orientation", &orientation, -1, 1,
                   "+1 or -1: sign that maps the clutch slip into the actuator frame", false});
    a->Visit(Nested<DualWedgeParams>{"hardware", &hardware, "dual-wedge actuator data"});
    a->Visit(ProfileField{"current", &current, "current_A", 1.0, -100.0, 100.0,
                          "commanded motor current I_cmd(t) (limited by hardware.I_max_A)"});
    a->Visit(Quantity{"theta_wb0_rad", &theta_wb0, kUnit, -1.0, 1.0,
                      "initial wedge-block rotation (+ Slope A, - Slope B)", false});
    a->Visit(Quantity{"theta_wb_dot0_rad_s", &theta_wb_dot0, kUnit, -100.0, 100.0,
                      "initial wedge-block rate", false});
  }
  // orientation is a sign: Count's range [-1, 1] also admits 0, which would cut the actuator
  // off its clutch's slip (MODEL.md §2).
  void Validate(const std::string& where) const { ValidateOrientation(where, orientation); }
  static void ValidateOrientation(const std::string& where, int orientation) {
    if (orientation != 1 && orientation != -1)
      throw InputError(FieldWhere(where, "orientation") + ": " + std::to_string(orientation) +
                       " is not allowed; allowed: +1 or -1 (sign that maps the clutch slip "
                       "into the actuator frame, MODEL.md §2)");
  }
};

// One hydraulic piston on a clutch (the paper's baseline, Figs 11-13 (3.x)).
struct HydraulicActuatorSlot {
  std::string clutch;
  HydraulicParams hardware;
  Profile pressure = Profile::Constant(0.0);  // commanded pressure p_cmd(t), Pa
  double p0 = 0.0;        // Pa, initial pressure
  double s0 = 0.0;        // m, initial piston stroke (s_fill = filled)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"clutch", &clutch, "gearbox clutch this piston presses"});
    a->Visit(Nested<HydraulicParams>{"hardware", &hardware, "hydraulic actuator data"});
    a->Visit(ProfileField{"pressure", &pressure, "pressure_bar", kBar, 0.0, 100.0,
                          "commanded piston pressure p_cmd(t)"});
    a->Visit(Quantity{"p0_bar", &p0, kBar, 0.0, 100.0, "initial pressure", false});
    a->Visit(Quantity{"s0_m", &s0, kUnit, 0.0, 0.1, "initial piston stroke", false});
  }
};

}  // namespace wedgeshift
