#include "core/shift/shift_metrics.h"

#include "core/shift/shift_metrics_t.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/parameter_path.h"

namespace wedgeshift {

std::string MetricWindowError(const ShiftTimeline& tl, const ShiftMetricInputs& in, double t_end) {
  if (!tl.active || !(tl.lock_time >= 0.0)) return "";
  const double need = tl.lock_time + in.after_lock;
  if (need <= t_end + 1e-9 * std::max(1.0, t_end)) return "";
  return "t_end_s = " + FormatRounded(t_end) + " s cuts the shift-metric window: the shift locked at " +
         FormatRounded(tl.lock_time) + " s and its metrics need " + FormatRounded(in.after_lock) +
         " s after the lock; raise t_end_s to at least " + FormatRounded(need) + " s";
}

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

std::vector<Metric> ComputeShiftMetrics(const Trajectory& tr, const ShiftTimeline& tl,
                                        const ShiftMetricInputs& in) {
  // One implementation on any scalar (core/shift/shift_metrics_t.h), here on doubles.
  shift_metrics_t::Table<double> table{&tr.columns, &tr.rows, 0.0};
  shift_metrics_t::Times<double> times{tl.command_time, tl.lock_time, tl.release_time,
                                       tl.phase_starts};
  std::vector<Metric> m;
  for (const auto& v : shift_metrics_t::ShiftMetricsT<double>(table, tl, times, in))
    m.push_back({v.key, v.value});
  return m;
}

}  // namespace wedgeshift
