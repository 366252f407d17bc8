#pragma once
// The shift a driveline scenario measures (issue 25): which clutch comes on, which goes off,
// when the shift starts and where the output is. With it the driveline reports the
// powertrain's shift metrics (core/shift/shift_metrics.h, the same definitions and code):
// shift.completed, shift.shift_time_s, shift.offgoing_release_s, the output torque's pre-shift
// level, dip and overshoot, the vehicle jerk (peak, RMS), the input's flare, the tie-up torque
// and the on-coming/off-going peak F_n, over the window [command, lock + after_lock].
//
// The driveline's columns are mapped onto the metrics' (DrivelineShiftTrajectory): the output
// torque is the named vehicle's shaft torque T_v (eq A.31), the vehicle acceleration the
// model's own (<vehicle>_accel_m_s2, from ω̇), the jerk the model's jerk-filter state of that
// vehicle (<vehicle>_jerk_m_s3 and its square's integral, core/shift/jerk_filter.h, as the
// powertrain's; a window without those columns falls back to the acceleration's central
// difference), the input and output speeds the named members', the clutches' torques and
// normal forces their own, and an actuator's energies and current where it has them.
//
// With `calibration` (a ShiftCalibration, the powertrain's shift file: phases, control,
// tracking gains) the powertrain's own shift sequencer (core/shift/shift_sequencer.h) drives
// the on-coming and off-going clutches' actuators through their ClutchActuator interface
// (core/sim/clutch_actuator.h): the slope rule at the command, the phases' current or
// desired-F_n profiles, position tracking, the phases' end conditions. Its command time, kind
// and time limit must equal this section's (one shift, one window); its from_gear/to_gear are
// labels only (the clutches are oncoming/offgoing).
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"
#include "core/shift/shift_calibration.h"
#include "core/shift/shift_metrics.h"
#include "core/shift/shift_timeline.h"
#include "core/sim/model_event.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

struct DrivelineShift {
  std::string oncoming;  // clutch that locks to finish the shift ("": no shift metrics)
  std::string offgoing;  // clutch that releases ("" if none)
  std::string kind = "upshift";
  double command_time = 0.0;  // s, the window's start
  std::string vehicle;        // vehicle whose shaft torque is the output torque
  std::string input;          // member: the input speed (flare)
  std::string output;         // member: the output speed (a downshift's target speed)
  double time_limit = 1.0;    // s after the command for shift.completed
  double after_lock = 0.3;    // s of the window kept after the lock
  ShiftCalibration calibration;  // kind none: no sequencer (the actuators follow their slots)

  bool active() const { return !oncoming.empty(); }
  bool sequenced() const { return active() && calibration.active(); }

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"oncoming", &oncoming, "clutch whose lock completes the shift"});
    a->Visit(Text{"offgoing", &offgoing, "clutch released by the shift", false});
    a->Visit(Choice{"kind", &kind, {"upshift", "downshift"},
                    "upshift (flare above the input speed at the command) or downshift "
                    "(above the target gear's synchronous speed)",
                    false});
    a->Visit(Quantity{"command_time_s", &command_time, kUnit, 0.0, 1e4,
                      "start of the shift (the metric window's start)"});
    a->Visit(Text{"vehicle", &vehicle, "vehicle whose shaft torque is the output torque"});
    a->Visit(Text{"input", &input, "member whose speed is the input speed (flare)"});
    a->Visit(Text{"output", &output, "member whose speed is the output speed"});
    a->Visit(Quantity{"time_limit_s", &time_limit, kUnit, 1e-3, 100.0,
                      "time after the command within which the shift counts as completed",
                      false});
    a->Visit(Quantity{"after_lock_s", &after_lock, kUnit, 0.0, 10.0,
                      "time of the metric window after the on-coming clutch's lock", false});
    a->Visit(Nested<ShiftCalibration>{"calibration", &calibration,
                                      "the shift sequencer's calibration (a powertrain shift "
                                      "file): drives the on-coming and off-going actuators",
                                      false});
  }
  // The sequencer's section against this one (command time, kind, time limit, actuators on
  // both clutches); throws InputError naming the keys. actuated(name): the clutch has one.
  template <class HasActuator>
  void ValidateCalibration(const std::string& where, const HasActuator& actuated) const;
};

template <class HasActuator>
void DrivelineShift::ValidateCalibration(const std::string& where,
                                         const HasActuator& actuated) const {
  if (!sequenced()) return;
  const std::string cw = FieldWhere(where, "calibration");
  calibration.Validate(cw);
  const auto differs = [&](const char* ckey, const std::string& cv, const char* key,
                           const std::string& v) {
    throw InputError(FieldWhere(cw, ckey) + " = " + cv + " differs from " +
                     FieldWhere(where, key) + " = " + v +
                     ": the sequencer's shift is the one the metrics measure; allowed: equal "
                     "values");
  };
  if (calibration.kind != kind) differs("kind", calibration.kind, "kind", kind);
  if (calibration.command_time != command_time)
    differs("command_time_s", FormatRounded(calibration.command_time), "command_time_s",
            FormatRounded(command_time));
  if (calibration.time_limit != time_limit)
    differs("time_limit_s", FormatRounded(calibration.time_limit), "time_limit_s",
            FormatRounded(time_limit));
  if (offgoing.empty())
    throw InputError(FieldWhere(where, "offgoing") +
                     ": missing; with calibration the sequencer commands an off-going clutch "
                     "too (a clutch-to-clutch shift)");
  for (const std::string* c : {&oncoming, &offgoing})
    if (!actuated(*c))
      throw InputError(FieldWhere(where, c == &oncoming ? "oncoming" : "offgoing") +
                       ": clutch '" + *c +
                       "' has no actuator; with calibration the sequencer commands the "
                       "shift's actuators (allowed: a clutch under wedge_actuators or "
                       "hydraulic_actuators)");
  if (!(command_time > 0.0))
    throw InputError(FieldWhere(where, "command_time_s") + " = " + FormatRounded(command_time) +
                     " s: with calibration the command must come after the start (> 0 s; the "
                     "slope rule of paper §4.1 reads the slip at the command)");
}

// The window's rows (the driveline's columns, time_s first) in the columns the shift metrics
// read: time_s, output_torque_Nm, vehicle_accel_m_s2, input_speed_rpm, output_speed_rpm, and
// per clutch <name>_clutch_torque_Nm, <name>_F_n_N. Throws InputError naming a missing column.
Trajectory DrivelineShiftTrajectory(const Trajectory& window, const DrivelineShift& s);

// The timeline from the run's clutch events (ModelEvent: actuator = clutch name): the lock is
// the on-coming clutch's last lock at or after the command, if it is stuck at the end of the
// run (`oncoming_stuck`); the release the off-going clutch's first break-away or free at or
// after the command.
ShiftTimeline DrivelineShiftTimeline(const DrivelineShift& s, const std::vector<ModelEvent>& events,
                                     bool oncoming_stuck);

// The shift metrics (ComputeShiftMetrics) of a driveline window; *error as MetricWindowError.
std::vector<Metric> DrivelineShiftMetrics(const Trajectory& window, const DrivelineShift& s,
                                          const ShiftTimeline& tl, double t_end,
                                          std::string* error);

}  // namespace wedgeshift
