#include "core/driveline/driveline_shift.h"

#include <algorithm>
#include <cmath>

#include "core/common/field.h"

namespace wedgeshift {

Trajectory DrivelineShiftTrajectory(const Trajectory& window, const DrivelineShift& s) {
  Trajectory out;
  out.columns = {"time_s", "output_torque_Nm", "input_speed_rpm", "output_speed_rpm"};
  std::vector<std::string> from = {"time_s", s.vehicle + "_shaft_torque_Nm",
                                   s.input + "_w_rad_s", s.output + "_w_rad_s"};
  std::vector<double> to = {1.0, 1.0, 1.0 / kRpm, 1.0 / kRpm};
  for (const std::string& c : {s.oncoming, s.offgoing}) {
    if (c.empty()) continue;
    out.columns.push_back(c + "_clutch_torque_Nm");
    from.push_back(c + "_torque_Nm");
    to.push_back(1.0);
    out.columns.push_back(c + "_F_n_N");
    from.push_back(c + "_fn_N");
    to.push_back(1.0);
    // An actuator's own columns (core/sim/clutch_actuator.h AddSignals), where the clutch
    // has one: the energies and the motor current the powertrain's metrics read.
    for (const char* own : {"_friction_work_J", "_electrical_energy_J", "_current_A"})
      if (std::find(window.columns.begin(), window.columns.end(), c + own) !=
          window.columns.end()) {
        out.columns.push_back(c + own);
        from.push_back(c + own);
        to.push_back(1.0);
      }
  }
  out.columns.push_back("vehicle_accel_m_s2");
  from.push_back(s.vehicle + "_accel_m_s2");
  to.push_back(1.0);
  // The model's filtered jerk and its square's integral (DrivelineModel's jerk filter,
  // core/shift/jerk_filter.h): with them the metrics read the jerk as the powertrain's do.
  for (const char* j : {"_jerk_m_s3", "_jerk_sq_integral_m2_s5"})
    if (std::find(window.columns.begin(), window.columns.end(), s.vehicle + j) !=
        window.columns.end()) {
      out.columns.push_back(std::string("vehicle") + j);
      from.push_back(s.vehicle + j);
      to.push_back(1.0);
    }
  std::vector<int> col;
  for (const std::string& f : from) col.push_back(window.Column(f));
  out.rows.reserve(window.rows.size());
  for (const std::vector<double>& r : window.rows) {
    std::vector<double> row;
    row.reserve(col.size());
    for (std::size_t j = 0; j < col.size(); ++j) row.push_back(r[col[j]] * to[j]);
    out.rows.push_back(std::move(row));
  }
  return out;
}

ShiftTimeline DrivelineShiftTimeline(const DrivelineShift& s, const std::vector<ModelEvent>& events,
                                     bool oncoming_stuck) {
  ShiftTimeline tl;
  if (!s.active()) return tl;
  tl.active = true;
  tl.oncoming = s.oncoming;
  tl.offgoing = s.offgoing;
  tl.command_time = s.command_time;
  for (const ModelEvent& e : events) {
    if (e.time_s < s.command_time) continue;
    if (oncoming_stuck && e.actuator == s.oncoming && (e.what == "lock" || e.what == "engage stuck"))
      tl.lock_time = e.time_s;  // the last one
    if (tl.release_time < 0.0 && !s.offgoing.empty() && e.actuator == s.offgoing &&
        (e.what.rfind("break-away", 0) == 0 || e.what == "free"))
      tl.release_time = e.time_s;
  }
  return tl;
}

std::vector<Metric> DrivelineShiftMetrics(const Trajectory& window, const DrivelineShift& s,
                                          const ShiftTimeline& tl, double t_end,
                                          std::string* error) {
  if (!tl.active) return {};
  const Trajectory tr = DrivelineShiftTrajectory(window, s);
  ShiftMetricInputs in;
  in.kind = s.kind;
  in.time_limit = s.time_limit;
  in.after_lock = s.after_lock;
  // A downshift's flare is above ratio_to · ω_out: the target gear's ratio, read where the
  // shift has locked (the window's last row, after_lock after the lock).
  if (s.kind == "downshift" && tl.lock_time >= 0.0 && !tr.rows.empty()) {
    const std::vector<double>& last = tr.rows.back();
    if (last[3] != 0.0) in.ratio_to = last[2] / last[3];
  }
  std::vector<Metric> m = ComputeShiftMetrics(tr, tl, in);
  if (error) *error = MetricWindowError(tl, in, t_end);
  return m;
}

}  // namespace wedgeshift
