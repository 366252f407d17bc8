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
// model's own (<vehicle>_accel_m_s2, from ω̇), whose central difference over the window's rows
// is the jerk (a driveline has no jerk filter state: the powertrain's fallback), the input
// and output speeds the named members', the clutches' torques and normal forces their own.
#include <string>
#include <vector>

#include "core/common/field.h"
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

  bool active() const { return !oncoming.empty(); }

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
  }
};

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
