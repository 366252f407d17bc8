#include "core/shift/shift_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wedgeshift {

std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    if (t[b] == t[a]) continue;  // repeated time stamp: leave 0
    d[i] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return d;
}

double PeakAbs(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1) {
  double p = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) p = std::max(p, std::abs(v[i]));
  return p;
}

double Rms(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1) {
  double sum = 0.0, span = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i - 1] < t0 || t[i] > t1) continue;
    const double dt = t[i] - t[i - 1];
    sum += 0.5 * (v[i] * v[i] + v[i - 1] * v[i - 1]) * dt;
    span += dt;
  }
  return span > 0 ? std::sqrt(sum / span) : 0.0;
}

double ValueAt(const std::vector<double>& t, const std::vector<double>& v, double time) {
  if (t.empty()) return 0.0;
  if (time <= t.front()) return v.front();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] >= time) {
      const double dt = t[i] - t[i - 1];
      return dt > 0 ? v[i - 1] + (v[i] - v[i - 1]) * (time - t[i - 1]) / dt : v[i];
    }
  return v.back();
}

double FirstReach(const std::vector<double>& t, const std::vector<double>& y, double t0,
                  double level) {
  const double y0 = ValueAt(t, y, t0);
  const bool rising = level >= y0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0) continue;
    if (rising ? y[i] >= level : y[i] <= level) return t[i];
  }
  return -1.0;
}

namespace {

bool Has(const Trajectory& tr, const std::string& c) {
  return std::find(tr.columns.begin(), tr.columns.end(), c) != tr.columns.end();
}

}  // namespace

std::vector<Metric> ComputeShiftMetrics(const Trajectory& tr, const ShiftTimeline& tl,
                                        const ShiftMetricInputs& in) {
  std::vector<Metric> m;
  if (!tl.active || tr.rows.empty()) return m;
  const std::vector<double> t = tr.Series("time_s");
  const double t_cmd = tl.command_time;
  const bool locked = tl.lock_time >= 0.0;
  const bool completed = locked && tl.lock_time - t_cmd <= in.time_limit + 1e-12;
  const double t1 = std::min(t.back(), locked ? tl.lock_time + in.after_lock : t.back());
  m.push_back({"shift.completed", completed ? 1.0 : 0.0});
  if (locked) m.push_back({"shift.shift_time_s", tl.lock_time - t_cmd});
  if (tl.release_time >= 0) m.push_back({"shift.offgoing_release_s", tl.release_time - t_cmd});
  m.push_back({"shift.command_time_s", t_cmd});
  m.push_back({"shift.window_end_s", t1});
  m.push_back({"shift.oncoming_slope_W", static_cast<double>(tl.oncoming_slope)});
  for (std::size_t i = 0; i < tl.phase_names.size(); ++i) {
    const double s = tl.phase_starts[i];
    if (std::isnan(s)) continue;
    const double e = i + 1 < tl.phase_starts.size() && !std::isnan(tl.phase_starts[i + 1])
                         ? tl.phase_starts[i + 1]
                         : t.back();
    m.push_back({"shift.phase." + tl.phase_names[i] + ".start_s", s - t_cmd});
    m.push_back({"shift.phase." + tl.phase_names[i] + ".duration_s", e - s});
  }

  // Jerk of the vehicle over the window: the model's own (vehicle_jerk_m_s3, exact at every
  // sample) when the trajectory has it, else the derivative of the sampled acceleration.
  const std::vector<double> jerk = Has(tr, "vehicle_jerk_m_s3")
                                       ? tr.Series("vehicle_jerk_m_s3")
                                       : Derivative(t, tr.Series("vehicle_accel_m_s2"));
  m.push_back({"shift.jerk_peak_m_s3", PeakAbs(t, jerk, t_cmd, t1)});
  m.push_back({"shift.jerk_rms_m_s3", Rms(t, jerk, t_cmd, t1)});

  // Output torque against its pre-shift level.
  const std::vector<double> Tv = tr.Series("output_torque_Nm");
  const double T_pre = ValueAt(t, Tv, t_cmd);
  double T_min = std::numeric_limits<double>::infinity(), T_max = -T_min;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_cmd && t[i] <= t1) {
      T_min = std::min(T_min, Tv[i]);
      T_max = std::max(T_max, Tv[i]);
    }
  m.push_back({"shift.output_torque_pre_Nm", T_pre});
  m.push_back({"shift.output_torque_dip_Nm", std::max(0.0, T_pre - T_min)});
  m.push_back({"shift.output_torque_overshoot_Nm", std::max(0.0, T_max - T_pre)});

  // Energies over the window, per clutch.
  double peak_I = 0.0;
  for (const std::string& cl : {tl.oncoming, tl.offgoing}) {
    const std::string role = cl == tl.oncoming ? "oncoming" : "offgoing";
    if (Has(tr, cl + "_friction_work_J")) {
      const auto w = tr.Series(cl + "_friction_work_J");
      m.push_back({"shift.friction_energy." + cl + "_J", ValueAt(t, w, t1) - ValueAt(t, w, t_cmd)});
    }
    if (Has(tr, cl + "_electrical_energy_J")) {
      const auto w = tr.Series(cl + "_electrical_energy_J");
      m.push_back({"shift.electrical_energy." + cl + "_J",
                   ValueAt(t, w, t1) - ValueAt(t, w, t_cmd)});
    }
    if (Has(tr, cl + "_current_A")) peak_I = std::max(peak_I, PeakAbs(t, tr.Series(cl + "_current_A"), t_cmd, t1));
    if (Has(tr, cl + "_F_n_N"))
      m.push_back({"shift." + role + "_peak_F_n_N", PeakAbs(t, tr.Series(cl + "_F_n_N"), t_cmd, t1)});
  }
  m.push_back({"shift.peak_current_A", peak_I});

  // End-phase force rise of the on-coming clutch (paper §5: 1508 -> 3314 N in 0.12 s), within
  // the shift: from the end phase's start to the earlier of its end and the window's end t1.
  // (Searching to the end of the run picked up the slow creep of a locked clutch long after
  // the shift, a "time to the peak" longer than the whole shift.)
  const std::size_t n_ph = tl.phase_names.size();
  const double te = n_ph > 0 ? tl.phase_starts[n_ph - 1] : std::nan("");
  if (!std::isnan(te) && te <= t1 && Has(tr, tl.oncoming + "_F_n_N")) {
    const double phase_end = tl.phase_starts.size() > n_ph && !std::isnan(tl.phase_starts[n_ph])
                                 ? tl.phase_starts[n_ph]
                                 : t.back();
    const double te_end = std::min(phase_end, t1);
    const auto F = tr.Series(tl.oncoming + "_F_n_N");
    const double F0 = ValueAt(t, F, te);
    double Fp = F0, tp = te;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= te && t[i] <= te_end && F[i] > Fp) {
        Fp = F[i];
        tp = t[i];
      }
    m.push_back({"shift.end_phase.F_n_start_N", F0});
    m.push_back({"shift.end_phase.F_n_peak_N", Fp});
    m.push_back({"shift.end_phase.time_to_peak_s", tp - te});
    const double t90 = FirstReach(t, F, te, F0 + 0.9 * (Fp - F0));
    if (t90 >= 0) m.push_back({"shift.end_phase.rise_time_90_s", t90 - te});
  }

  // Engine flare: upshift, input speed above its value at the command; downshift, above the
  // target gear's synchronous speed.
  const auto w_in = tr.Series("input_speed_rpm");
  const auto w_out = tr.Series("output_speed_rpm");
  double flare = 0.0;
  const double w0 = ValueAt(t, w_in, t_cmd);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_cmd || t[i] > t1) continue;
    const double ref = in.kind == "downshift" ? in.ratio_to * w_out[i] : w0;
    flare = std::max(flare, w_in[i] - ref);
  }
  m.push_back({"shift.engine_flare_rpm", flare});

  // Tie-up: both clutches carrying torque at once (the smaller of the two, at its worst).
  if (Has(tr, tl.oncoming + "_clutch_torque_Nm") && Has(tr, tl.offgoing + "_clutch_torque_Nm")) {
    const auto Ton = tr.Series(tl.oncoming + "_clutch_torque_Nm");
    const auto Toff = tr.Series(tl.offgoing + "_clutch_torque_Nm");
    double tie = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t_cmd && t[i] <= t1) tie = std::max(tie, std::min(std::abs(Ton[i]), std::abs(Toff[i])));
    m.push_back({"shift.tie_up_torque_Nm", tie});
  }
  return m;
}

}  // namespace wedgeshift
