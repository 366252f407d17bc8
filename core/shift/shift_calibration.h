#pragma once
// The calibration of one clutch-to-clutch shift (paper §4, MODEL.md §6): a small, explicit set
// of numbers the optimiser tunes. Per phase: a length (or a maximum length and an end
// condition) and, per actuator, a short piecewise-linear command in time from the phase start:
// a motor current for a dual-wedge actuator, a pressure for a hydraulic one, or a desired F_n
// when position tracking is on.
//
// Current signs are written for Slope A (positive pushes the block onto the slope that the
// rule of paper §4.1 picks); the sequencer multiplies them by the slope in use, W = sign of the
// on-coming slip in the actuator's frame at the shift command (and, for the off-going
// actuator, the slope it already works). `wrong_slope` flips the on-coming slope on purpose:
// paper Fig. 11 (2.x), an upshift on its self-weakening slope; or a kick-down, whose on-coming
// clutch slips against its later reaction before sync and takes the reaction after the input
// flares through it, so the slope that holds the new gear is the other one (data/layouts/
// README.md "Kick-downs").
#include <string>
#include <vector>

#include "core/common/field.h"
#include "core/common/profile.h"

namespace wedgeshift {

struct ShiftPhase {
  std::string name;        // fill | torque | inertia | end
  double duration = 0.1;   // s; with an end condition, the longest the phase may last
  std::string end_when = "duration";
  Profile oncoming_current = Profile::Constant(0.0);   // A (Slope A sign)
  Profile offgoing_current = Profile::Constant(0.0);   // A (Slope A sign)
  Profile oncoming_pressure = Profile::Constant(0.0);  // Pa
  Profile offgoing_pressure = Profile::Constant(0.0);  // Pa
  Profile oncoming_force = Profile::Constant(0.0);     // N, desired F_n (position tracking)
  Profile offgoing_force = Profile::Constant(0.0);     // N

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Choice{"name", &name, {"fill", "torque", "inertia", "end"}, "shift phase (paper §4)"});
    a->Visit(Quantity{"duration_s", &duration, kUnit, 0.0, 10.0,
                      "phase length; with end_when, its maximum"});
    a->Visit(Choice{"end_when", &end_when,
                    {"duration", "offgoing_torque_zero", "oncoming_slip_below"},
                    "what ends the phase before duration_s", false});
    a->Visit(ProfileField{"oncoming_current", &oncoming_current, "current_A", 1.0, -50.0, 50.0,
                          "on-coming motor current from the phase start (Slope A sign; "
                          "default 0)", false});
    a->Visit(ProfileField{"offgoing_current", &offgoing_current, "current_A", 1.0, -50.0, 50.0,
                          "off-going motor current (Slope A sign; default 0)", false});
    a->Visit(ProfileField{"oncoming_pressure", &oncoming_pressure, "pressure_bar", kBar, 0.0, 100.0,
                          "on-coming piston pressure (hydraulic actuators; default 0)", false});
    a->Visit(ProfileField{"offgoing_pressure", &offgoing_pressure, "pressure_bar", kBar, 0.0, 100.0,
                          "off-going piston pressure (hydraulic actuators; default 0)", false});
    a->Visit(ProfileField{"oncoming_force", &oncoming_force, "F_n_N", 1.0, -20000.0, 20000.0,
                          "desired on-coming F_n (control: position; <= 0 retracts)", false});
    a->Visit(ProfileField{"offgoing_force", &offgoing_force, "F_n_N", 1.0, -20000.0, 20000.0,
                          "desired off-going F_n (control: position; <= 0 retracts)", false});
  }
};

// Position tracking (paper §4; MODEL.md §6): desired F_n -> desired θ_m through the inverse of
// eq 18 without its dynamic terms, then I = Kp e + Ki ∫e − Kd θ̇_m, saturated at I_max with
// conditional integration (no wind-up). The rate term is needed: the spring pack alone is
// almost undamped (ζ ≈ 0.002 with Table 1).
struct TrackingGains {
  // Defaults for the consistent actuator (MODEL.md §8): about 10 Hz, near critical damping.
  double Kp = 0.5;    // A per rad of θ_m
  double Ki = 5.0;    // A per rad·s
  double Kd = 0.012;  // A per rad/s of θ̇_m

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"Kp_A_per_rad", &Kp, kUnit, 0.0, 100.0, "proportional gain on θ_m error", false});
    a->Visit(Quantity{"Ki_A_per_rad_s", &Ki, kUnit, 0.0, 1000.0, "integral gain on θ_m error", false});
    a->Visit(Quantity{"Kd_A_s_per_rad", &Kd, kUnit, 0.0, 10.0, "gain on the motor speed θ̇_m", false});
  }
};

struct ShiftCalibration {
  std::string name;
  std::string kind = "none";   // none | upshift | downshift
  std::string from_gear, to_gear;
  double command_time = 0.0;   // s, the shift command
  double time_limit = 1.5;     // s after the command: not locked by then = failed
  double slip_threshold = 50.0 * 3.14159265358979323846 / 30.0;  // rad/s (inertia-phase end)
  double lock_slip = 1.0 * 3.14159265358979323846 / 30.0;        // rad/s: the clutch sticks
  std::string control = "current";  // current | position
  bool wrong_slope = false;
  double current_limit = 0.0;  // A; 0 = the actuator's own I_max
  TrackingGains tracking;
  std::vector<ShiftPhase> phases;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "calibration name"});
    a->Visit(Choice{"kind", &kind, {"none", "upshift", "downshift"},
                    "upshift: fill, torque, inertia, end; downshift: fill, inertia, torque, end"});
    if (kind == "none" && !ListsAllKeys<Archive>::value) return;
    a->Visit(Text{"from_gear", &from_gear, "gear before the shift (gearbox gears[].name)"});
    a->Visit(Text{"to_gear", &to_gear, "gear after the shift"});
    a->Visit(Quantity{"command_time_s", &command_time, kUnit, 0.0, 1e4, "time of the shift command"});
    a->Visit(Quantity{"time_limit_s", &time_limit, kUnit, 0.01, 100.0,
                      "the on-coming clutch must lock within this time after the command"});
    a->Visit(Quantity{"slip_threshold_rpm", &slip_threshold, kRpm, 0.0, 5000.0,
                      "on-coming slip that ends the inertia phase (end_when: oncoming_slip_below)",
                      false});
    a->Visit(Quantity{"lock_slip_rpm", &lock_slip, kRpm, 1e-3, 100.0,
                      "slip below which a clutch with enough capacity sticks (lock on sync)", false});
    a->Visit(Choice{"control", &control, {"current", "position"},
                    "current: phase current profiles; position: desired F_n -> θ_m PI tracking",
                    false});
    a->Visit(Quantity{"current_limit_A", &current_limit, kUnit, 0.0, 1000.0,
                      "motor current limit of the shift's actuators (0: each actuator's "
                      "I_max_A; never above it)", false});
    a->Visit(Flag{"wrong_slope", &wrong_slope,
                  "use the slope the §4.1 rule rejects: self-weakening for an upshift "
                  "(paper Fig. 11 (2.x)); a kick-down's new-gear reaction slope", false});
    a->Visit(Nested<TrackingGains>{"tracking", &tracking, "position-tracking gains", false});
    a->Visit(NestedList<ShiftPhase>{"phases", &phases, "the phases, in the order of `kind`"});
  }

  // Phase order and count by kind; throws InputError naming the key.
  void Validate(const std::string& where) const;
  bool active() const { return kind != "none"; }
};

// The phase order a shift kind requires (paper §4.1–4.2).
std::vector<std::string> PhaseOrder(const std::string& kind);

}  // namespace wedgeshift
