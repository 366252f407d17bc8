#pragma once
// The shift metrics of core/shift/shift_metrics.h written once on any scalar T (issue 7): with
// T = double they are the metrics; with T = SensAD over sample rows that carry d signal/dp
// and event times that carry dτ/dp, the same code gives each metric's exact gradient. Sample
// times stay double (the grid does not move); which sample is a peak or inside the window is
// decided on values, so a metric is differentiable where that choice does not change under a
// small perturbation: a peak must stand out from its neighbours or be a plateau whose rows all
// move as one (`smooth` says whether it is). The rows at an event carry the event's motion in
// their time column (time_s: dτ/dp, core/sim/gradient.cc), so a time read at an event row (a
// plateau that starts at a lock or a stick) is differentiable too.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/interp.h"
#include "core/shift/shift_metrics.h"

namespace wedgeshift {
namespace shift_metrics_t {

// max / min on values (the same choices std::max / std::min make on doubles).
template <typename T>
T Bigger(const T& a, const T& b) { return ValueOf(a) < ValueOf(b) ? b : a; }
template <typename T>
T Smaller(const T& a, const T& b) { return ValueOf(b) < ValueOf(a) ? b : a; }

// A trajectory on T: column names and rows, as Trajectory, or column-major (`series`: one
// vector per column, what the AutoDiff window of core/sim/gradient.cc builds: a SensAD is a
// few hundred bytes, so copying a column out of rows for every metric cost more than the
// metrics). Series gives a reference either way (row-major columns are gathered once).
template <typename T>
struct Table {
  const std::vector<std::string>* columns = nullptr;
  const std::vector<std::vector<T>>* rows = nullptr;
  T zero;  // 0 with the derivative layout of the rows
  const std::vector<std::vector<T>>* series = nullptr;  // column-major (rows unused when set)
  mutable std::vector<std::vector<T>> gathered = {};     // row-major columns, gathered on use
  bool Has(const std::string& c) const {
    return std::find(columns->begin(), columns->end(), c) != columns->end();
  }
  std::size_t Size() const {
    if (series) return series->empty() ? 0 : series->front().size();
    return rows->size();
  }
  const std::vector<T>& Series(const std::string& c) const {
    const std::size_t k = std::find(columns->begin(), columns->end(), c) - columns->begin();
    if (series) return (*series)[k];
    if (gathered.size() != columns->size()) gathered.assign(columns->size(), {});
    std::vector<T>& v = gathered[k];
    if (v.size() != rows->size()) {
      v.clear();
      v.reserve(rows->size());
      for (const auto& r : *rows) v.push_back(r[k]);
    }
    return v;
  }
  std::vector<double> Times() const {
    std::vector<double> t;
    t.reserve(Size());
    if (series) {
      for (const T& v : (*series)[0]) t.push_back(ValueOf(v));
      return t;
    }
    for (const auto& r : *rows) t.push_back(ValueOf(r[0]));
    return t;
  }
};

// The timeline's times on T (NaN / −1 as in ShiftTimeline when absent).
template <typename T>
struct Times {
  T command;  // the command time (a parameter too)
  T lock, release;
  std::vector<T> phase_starts;
};

template <typename T>
struct MetricT {
  std::string key;
  T value;
  bool smooth = true;  // false: a peak that is flat over samples (not differentiable)
};

// The rows either side of row `at` at another time (t.size() where there is none): a row at an
// event repeats the time (the states just before and after the switch, core/sim/simulate.cc),
// and a repeat is the same instant, not a neighbouring sample, when asking whether a peak
// stands out from its neighbours.
inline std::array<std::size_t, 2> Neighbours(const std::vector<double>& t, std::size_t at) {
  if (at >= t.size()) return {t.size(), t.size()};
  std::size_t lo = at, hi = at;
  while (lo > 0 && t[lo - 1] == t[at]) --lo;
  while (hi + 1 < t.size() && t[hi + 1] == t[at]) ++hi;
  return {lo == 0 ? t.size() : lo - 1, hi + 1};
}

// Row i is one of the two rows of an event (the same time as a row next to it).
inline bool IsEventRow(const std::vector<double>& t, std::size_t i) {
  return (i > 0 && t[i - 1] == t[i]) || (i + 1 < t.size() && t[i + 1] == t[i]);
}

// a and b move alike under the parameters: equal derivatives within 1e-6 of the larger (always
// for a plain scalar: there is nothing to compare).
template <typename T>
bool MovesAsOne(const T& a, const T& b) {
  if constexpr (std::is_arithmetic_v<T>) {
    return true;
  } else {
    const auto& da = a.derivatives();
    const auto& db = b.derivatives();
    const auto n = std::max(da.size(), db.size());
    double big = 0.0, diff = 0.0;
    for (decltype(da.size()) k = 0; k < n; ++k) {
      const double x = k < da.size() ? da(k) : 0.0, y = k < db.size() ? db(k) : 0.0;
      big = std::max({big, std::abs(x), std::abs(y)});
      diff = std::max(diff, std::abs(x - y));
    }
    return diff <= 1e-6 * big;
  }
}

// Whether an extremum found at row `at` (a(j): the value compared at row j, v or |v|) is
// differentiable: every row next to it in [t0, t1] whose a is within 1e-7 of a(at) (a plateau:
// a held block's force, a current at its limit) must move as one with it, so the extremum moves
// with them whichever row a perturbation picks; a peak that stands out from its neighbours is
// differentiable. The two rows of an event are one instant (Neighbours), not compared. *first:
// the plateau's first row (`at` when the peak stands out).
template <typename T, typename A>
bool ExtremumIsDifferentiable(const std::vector<double>& t, const std::vector<T>& v,
                              std::size_t at, double t0, double t1, A a,
                              std::size_t* first = nullptr) {
  if (first) *first = at;
  if (at >= t.size()) return true;
  const double peak = a(at);
  const double tol = 1e-7 * std::max(std::abs(peak), 1e-12);
  const auto flat = [&](std::size_t j) { return t[j] >= t0 && t[j] <= t1 && std::abs(a(j) - peak) <= tol; };
  bool ok = true;
  for (std::size_t j = at; j > 0 && flat(j - 1); --j) {
    if (t[j - 1] != t[at]) ok = ok && MovesAsOne(v[j - 1], v[at]);
    if (first) *first = j - 1;
  }
  for (std::size_t j = at + 1; j < t.size() && flat(j); ++j)
    if (t[j] != t[at]) ok = ok && MovesAsOne(v[j], v[at]);
  return ok;
}

template <typename T>
T ValueAtT(const std::vector<double>& t, const std::vector<T>& v, const T& time, const T& zero) {
  if (t.empty()) return zero;
  if (ValueOf(time) <= t.front()) return v.front();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] >= ValueOf(time)) {
      // At an event (the two rows of the switch at one time, core/sim/simulate.cc) the row is
      // the value there: its derivative already moves with the event time. A lone sample at
      // that time is interpolated (its time is fixed: the slope carries the time's motion).
      if (t[i] == ValueOf(time) && i + 1 < t.size() && t[i + 1] == t[i]) return v[i];
      const double dt = t[i] - t[i - 1];
      return dt > 0 ? T(v[i - 1] + (v[i] - v[i - 1]) * (time - t[i - 1]) / dt) : v[i];
    }
  return v.back();
}

// The extremum of a smooth signal between samples (issue 20 §4: peaks located, not sampled):
// the vertex of the parabola through samples at−1, at, at+1 of s·v (s = +1 for a maximum, −1
// for a minimum) on a uniform grid, when it lies within one step of `at` and all three are in
// [t0, t1]; else v[at]. Its error is O(dt³) against O(dt²) for the sample, and it moves
// smoothly with the samples (its gradient is exact for the interpolant).
// Only where the signal is smooth there: the second differences at at−1 and at+1 must agree
// with the one at `at` within half of it (a kink, e.g. at a lock, has a second difference at
// `at` only; the parabola would overshoot it).
// *t_vertex: the vertex's time with its derivatives (set only where the peak was refined).
template <typename T>
T RefinedExtremumT(const std::vector<double>& t, const std::vector<T>& v, std::size_t at,
                   double t0, double t1, double s, T* t_vertex = nullptr) {
  if (at < 2 || at + 2 >= t.size() || t[at - 2] < t0 || t[at + 2] > t1) return v[at];
  for (std::size_t k = at - 1; k <= at + 2; ++k) {
    const double h = t[k] - t[k - 1], h0 = t[at] - t[at - 1];
    if (!(h > 0.0) || std::abs(h - h0) > 1e-6 * h0) return v[at];
  }
  const T ym = s * v[at - 1], y0 = s * v[at], yp = s * v[at + 1];
  const T curv = ym - 2.0 * y0 + yp;
  if (!(ValueOf(curv) < 0.0)) return v[at];
  const double c0 = ValueOf(curv);
  const double cm = s * (ValueOf(v[at - 2]) - 2.0 * ValueOf(v[at - 1]) + ValueOf(v[at]));
  const double cp = s * (ValueOf(v[at]) - 2.0 * ValueOf(v[at + 1]) + ValueOf(v[at + 2]));
  if (std::abs(cm - c0) > 0.5 * std::abs(c0) || std::abs(cp - c0) > 0.5 * std::abs(c0)) return v[at];
  const T delta = 0.5 * (ym - yp) / curv;  // vertex offset in steps
  if (!(std::abs(ValueOf(delta)) <= 1.0)) return v[at];
  if (t_vertex) *t_vertex = T(delta * (t[at] - t[at - 1]) + t[at]);
  const T top = y0 - 0.25 * (ym - yp) * delta;
  return s * top;
}

// A quadrature Q (Q' = r², r sampled with it) at `time` by cubic Hermite interpolation between
// the samples around it, with the rates r² as the end slopes: exact to O(dt⁴) for smooth r.
template <typename T>
T HermiteAtT(const std::vector<double>& t, const std::vector<T>& Q, const std::vector<T>& r,
             const T& time, const T& zero) {
  if (t.empty()) return zero;
  if (ValueOf(time) <= t.front()) return Q.front();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] >= ValueOf(time)) {
      const double h = t[i] - t[i - 1];
      if (!(h > 0)) return Q[i];
      const T s = (time - t[i - 1]) / h;
      const T s2 = s * s, s3 = s2 * s;
      const T h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
      const T h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
      return T(h00 * Q[i - 1] + h10 * h * (r[i - 1] * r[i - 1]) + h01 * Q[i] +
               h11 * h * (r[i] * r[i]));
    }
  return Q.back();
}

// Peak |v| over t0 <= t <= t1 and whether it stands out from its neighbours in the window.
// A peak the model locates (a monitor root's two rows, core/sim/powertrain_model.h) is read
// as that row; between uniform samples it is refined (RefinedExtremumT).
template <typename T>
T PeakAbsT(const std::vector<double>& t, const std::vector<T>& v, double t0, double t1,
           const T& zero, bool* smooth) {
  using std::abs;
  T p = zero;
  std::size_t at = t.size();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      const T a = abs(v[i]);
      if (ValueOf(p) < ValueOf(a)) at = i;
      p = Bigger(p, a);
    }
  if (at < t.size() && at > 0 && at + 1 < t.size() &&
      (ValueOf(v[at - 1]) > 0) == (ValueOf(v[at]) > 0) &&
      (ValueOf(v[at + 1]) > 0) == (ValueOf(v[at]) > 0))
    p = Bigger(p, T(abs(RefinedExtremumT(t, v, at, t0, t1, ValueOf(v[at]) >= 0 ? 1.0 : -1.0))));
  if (smooth)
    *smooth = ExtremumIsDifferentiable(t, v, at, t0, t1,
                                       [&](std::size_t j) { return std::abs(ValueOf(v[j])); });
  return p;
}

template <typename T>
T RmsT(const std::vector<double>& t, const std::vector<T>& v, double t0, double t1, const T& zero) {
  using std::sqrt;
  T sum = zero;
  double span = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i - 1] < t0 || t[i] > t1) continue;
    const double dt = t[i] - t[i - 1];
    sum += 0.5 * (v[i] * v[i] + v[i - 1] * v[i - 1]) * dt;
    span += dt;
  }
  return span > 0 ? T(sqrt(sum / span)) : zero;
}

template <typename T>
std::vector<T> DerivativeT(const std::vector<double>& t, const std::vector<T>& y, const T& zero) {
  const std::size_t n = t.size();
  std::vector<T> d(n, zero);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    if (t[b] == t[a]) continue;  // repeated time stamp: leave 0
    d[i] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return d;
}

// First time at or after t0 where y reaches `level`: the first row that reaches it, moved back
// to the crossing of the line through it and the row before (when that row is at or after t0
// and below the level), so the time does not snap to the output grid (issue 20 §4). tT: the
// rows' times on T (an event row's moves with the event). The crossing moves with the rows'
// values, the level and their times; a time read at a lone sample does not (*smooth false),
// at an event row it does. c(−1) if never.
template <typename T>
T FirstReachT(const std::vector<double>& t, const std::vector<T>& tT, const std::vector<T>& y,
              double t0, const T& level, const T& zero, bool* smooth) {
  *smooth = true;
  const T y0 = ValueAtT(t, y, T(zero + t0), zero);
  const bool rising = ValueOf(level) >= ValueOf(y0);
  const double L = ValueOf(level);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0) continue;
    const double yi = ValueOf(y[i]);
    if (!(rising ? yi >= L : yi <= L)) continue;
    if (i > 0 && t[i - 1] >= t0 && t[i] > t[i - 1]) {
      const double ya = ValueOf(y[i - 1]);
      if (rising ? ya < L : ya > L)
        return T(tT[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (tT[i] - tT[i - 1]));
    }
    *smooth = IsEventRow(t, i);
    return tT[i];
  }
  *smooth = false;
  return T(zero - 1.0);
}

// The columns ShiftMetricsT reads (kept next to it: a caller that builds only these columns,
// e.g. the AutoDiff window of core/sim/gradient.cc, must follow it).
inline std::vector<std::string> ShiftMetricColumns(const ShiftTimeline& tl) {
  std::vector<std::string> c = {"time_s", "vehicle_jerk_m_s3", "vehicle_jerk_sq_integral_m2_s5",
                                "vehicle_accel_m_s2",
                                "output_torque_Nm", "input_speed_rpm", "output_speed_rpm"};
  for (const std::string& cl : {tl.oncoming, tl.offgoing})
    for (const char* suffix : {"_friction_work_J", "_electrical_energy_J", "_current_A", "_F_n_N",
                               "_clutch_torque_Nm"})
      c.push_back(cl + suffix);
  return c;
}

// ComputeShiftMetrics on T (shift_metrics.h documents the metrics).
template <typename T>
std::vector<MetricT<T>> ShiftMetricsT(const Table<T>& tr, const ShiftTimeline& tl,
                                      const Times<T>& tm, const ShiftMetricInputs& in) {
  using std::abs;
  std::vector<MetricT<T>> m;
  if (!tl.active || tr.Size() == 0) return m;
  const T& zero = tr.zero;
  const auto c = [&](double v) { return T(zero + v); };
  const std::vector<double> t = tr.Times();
  const double t_cmd = tl.command_time;
  const bool locked = tl.lock_time >= 0.0;
  const bool completed = locked && tl.lock_time - t_cmd <= in.time_limit + 1e-12;
  const T t1T = locked ? Smaller(c(t.back()), T(tm.lock + in.after_lock)) : c(t.back());
  const double t1 = ValueOf(t1T);
  m.push_back({"shift.completed", c(completed ? 1.0 : 0.0)});
  if (locked) m.push_back({"shift.shift_time_s", T(tm.lock - tm.command)});
  if (tl.release_time >= 0) m.push_back({"shift.offgoing_release_s", T(tm.release - tm.command)});
  m.push_back({"shift.command_time_s", tm.command});
  m.push_back({"shift.window_end_s", t1T});
  m.push_back({"shift.oncoming_slope_W", c(static_cast<double>(tl.oncoming_slope))});
  for (std::size_t i = 0; i < tl.phase_names.size(); ++i) {
    const double s = tl.phase_starts[i];
    if (std::isnan(s)) continue;
    const T e = i + 1 < tl.phase_starts.size() && !std::isnan(tl.phase_starts[i + 1])
                    ? tm.phase_starts[i + 1]
                    : c(t.back());
    m.push_back({"shift.phase." + tl.phase_names[i] + ".start_s",
                 T(tm.phase_starts[i] - tm.command)});
    m.push_back({"shift.phase." + tl.phase_names[i] + ".duration_s", T(e - tm.phase_starts[i])});
  }

  // Jerk of the vehicle over the window: the model's own (vehicle_jerk_m_s3, the filtered
  // jerk of core/shift/jerk_filter.h, a state) when the trajectory has it, else the derivative
  // of the sampled acceleration. Its RMS is the quadrature ∫ j² dt over the exact window when
  // the trajectory carries it (vehicle_jerk_sq_integral_m2_s5), read at the window's ends by
  // cubic Hermite interpolation with the known rate j² (O(dt⁴)), else the samples' trapezoid.
  const std::vector<T> jerk_fd = tr.Has("vehicle_jerk_m_s3")
                                     ? std::vector<T>{}
                                     : DerivativeT(t, tr.Series("vehicle_accel_m_s2"), zero);
  const std::vector<T>& jerk = tr.Has("vehicle_jerk_m_s3") ? tr.Series("vehicle_jerk_m_s3") : jerk_fd;
  bool smooth = true;
  const T jp = PeakAbsT(t, jerk, t_cmd, t1, zero, &smooth);
  m.push_back({"shift.jerk_peak_m_s3", jp, smooth});
  if (tr.Has("vehicle_jerk_sq_integral_m2_s5") && tr.Has("vehicle_jerk_m_s3")) {
    using std::sqrt;
    const auto& Q = tr.Series("vehicle_jerk_sq_integral_m2_s5");
    const auto& j = tr.Series("vehicle_jerk_m_s3");
    const T q = HermiteAtT(t, Q, j, t1T, zero) - HermiteAtT(t, Q, j, tm.command, zero);
    const T span = t1T - tm.command;
    m.push_back({"shift.jerk_rms_m_s3", ValueOf(span) > 0 && ValueOf(q) > 0 ? T(sqrt(q / span)) : zero});
  } else {
    m.push_back({"shift.jerk_rms_m_s3", RmsT(t, jerk, t_cmd, t1, zero)});
  }

  // Output torque against its pre-shift level.
  const std::vector<T>& Tv = tr.Series("output_torque_Nm");
  const T T_pre = ValueAtT(t, Tv, tm.command, zero);
  T T_min = c(std::numeric_limits<double>::infinity()), T_max = c(-std::numeric_limits<double>::infinity());
  std::size_t i_min = t.size(), i_max = t.size();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_cmd && t[i] <= t1) {
      if (ValueOf(Tv[i]) < ValueOf(T_min)) i_min = i;
      if (ValueOf(T_max) < ValueOf(Tv[i])) i_max = i;
      T_min = Smaller(T_min, Tv[i]);
      T_max = Bigger(T_max, Tv[i]);
    }
  const auto stands_out = [&](std::size_t at) {
    return ExtremumIsDifferentiable(t, Tv, at, t_cmd, t1,
                                    [&](std::size_t j) { return ValueOf(Tv[j]); });
  };
  if (i_min < t.size()) T_min = Smaller(T_min, RefinedExtremumT(t, Tv, i_min, t_cmd, t1, -1.0));
  if (i_max < t.size()) T_max = Bigger(T_max, RefinedExtremumT(t, Tv, i_max, t_cmd, t1, +1.0));
  m.push_back({"shift.output_torque_pre_Nm", T_pre});
  m.push_back({"shift.output_torque_dip_Nm", Bigger(zero, T(T_pre - T_min)), stands_out(i_min)});
  m.push_back({"shift.output_torque_overshoot_Nm", Bigger(zero, T(T_max - T_pre)),
               stands_out(i_max)});

  // Energies over the window, per clutch.
  T peak_I = zero;
  bool peak_I_smooth = true;
  for (const std::string& cl : {tl.oncoming, tl.offgoing}) {
    const std::string role = cl == tl.oncoming ? "oncoming" : "offgoing";
    if (tr.Has(cl + "_friction_work_J")) {
      const auto& w = tr.Series(cl + "_friction_work_J");
      m.push_back({"shift.friction_energy." + cl + "_J",
                   T(ValueAtT(t, w, t1T, zero) - ValueAtT(t, w, tm.command, zero))});
    }
    if (tr.Has(cl + "_electrical_energy_J")) {
      const auto& w = tr.Series(cl + "_electrical_energy_J");
      m.push_back({"shift.electrical_energy." + cl + "_J",
                   T(ValueAtT(t, w, t1T, zero) - ValueAtT(t, w, tm.command, zero))});
    }
    if (tr.Has(cl + "_current_A")) {
      bool s = true;
      const T p = PeakAbsT(t, tr.Series(cl + "_current_A"), t_cmd, t1, zero, &s);
      if (ValueOf(peak_I) < ValueOf(p)) peak_I_smooth = s;
      peak_I = Bigger(peak_I, p);
    }
    if (tr.Has(cl + "_F_n_N")) {
      bool s = true;
      const T p = PeakAbsT(t, tr.Series(cl + "_F_n_N"), t_cmd, t1, zero, &s);
      m.push_back({"shift." + role + "_peak_F_n_N", p, s});
    }
  }
  m.push_back({"shift.peak_current_A", peak_I, peak_I_smooth});

  // End-phase force rise of the on-coming clutch (paper §5: 1508 -> 3314 N in 0.12 s), within
  // the shift: from the end phase's start to the earlier of its end and the window's end t1.
  // (Searching to the end of the run picked up the slow creep of a locked clutch long after
  // the shift, a "time to the peak" longer than the whole shift.)
  const std::size_t n_ph = tl.phase_names.size();
  const double te = n_ph > 0 ? tl.phase_starts[n_ph - 1] : std::nan("");
  if (!std::isnan(te) && te <= t1 && tr.Has(tl.oncoming + "_F_n_N")) {
    const T teT = tm.phase_starts[n_ph - 1];
    const double phase_end = tl.phase_starts.size() > n_ph && !std::isnan(tl.phase_starts[n_ph])
                                 ? tl.phase_starts[n_ph]
                                 : t.back();
    const double te_end = std::min(phase_end, t1);
    const auto& F = tr.Series(tl.oncoming + "_F_n_N");
    const T F0 = ValueAtT(t, F, teT, zero);
    // Row times on T (time_s; an event row's moves with its event), for the times below.
    std::vector<T> tT_own;
    if (!tr.Has("time_s"))
      for (double ti : t) tT_own.push_back(c(ti));
    const std::vector<T>& tT = tr.Has("time_s") ? tr.Series("time_s") : tT_own;
    T Fp = F0;
    T tp = teT;
    bool F_smooth = true, tp_smooth = false;
    std::size_t at = t.size();
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= te && t[i] <= te_end && ValueOf(F[i]) > ValueOf(Fp)) {
        Fp = F[i];
        at = i;
      }
    if (at < t.size()) {
      // The peak's value and time: a located extremum (the Ḟ_n monitor root's two rows,
      // core/sim/powertrain_model.h: an event row whose time moves with dτ/dp) is read as
      // that row; between uniform samples refined (RefinedExtremumT: the vertex, moving with
      // the samples where the peak stands out); on a plateau (a held block's force) its first
      // row, whose time moves where that is an event row (the plateau starts at the block's
      // stick) when the plateau moves as one; else the peak row's (a time that does not move).
      std::size_t first = at;
      F_smooth = ExtremumIsDifferentiable(t, F, at, te, te_end,
                                          [&](std::size_t j) { return ValueOf(F[j]); }, &first);
      T tv = tT[at];
      const T Fr = RefinedExtremumT(t, F, at, te, te_end, +1.0, &tv);
      if (ValueOf(Fp) < ValueOf(Fr)) {
        Fp = Fr;
        tp = tv;
        tp_smooth = F_smooth;
      } else if (F_smooth) {
        tp = tT[first];
        tp_smooth = IsEventRow(t, first);
      } else {
        tp = tT[at];  // rows within 1e-7 that move apart: the peak's row is not decided
      }
    }
    m.push_back({"shift.end_phase.F_n_start_N", F0});
    m.push_back({"shift.end_phase.F_n_peak_N", Fp, F_smooth});
    m.push_back({"shift.end_phase.time_to_peak_s", T(tp - teT), tp_smooth});
    bool t90_smooth = true;
    const T t90 = FirstReachT(t, tT, F, te, T(F0 + 0.9 * (Fp - F0)), zero, &t90_smooth);
    if (ValueOf(t90) >= 0)
      m.push_back({"shift.end_phase.rise_time_90_s", T(t90 - teT), t90_smooth && F_smooth});
  }

  // Engine flare: upshift, input speed above its value at the command; downshift, above the
  // target gear's synchronous speed.
  const auto& w_in = tr.Series("input_speed_rpm");
  const auto& w_out = tr.Series("output_speed_rpm");
  T flare = zero;
  std::size_t i_flare = t.size();
  std::vector<T> excess(t.size(), zero);
  const T w0 = ValueAtT(t, w_in, tm.command, zero);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_cmd || t[i] > t1) continue;
    const T ref = in.kind == "downshift" ? T(in.ratio_to * w_out[i]) : w0;
    excess[i] = w_in[i] - ref;
    if (ValueOf(flare) < ValueOf(excess[i])) i_flare = i;
    flare = Bigger(flare, excess[i]);
  }
  const bool flare_smooth = ExtremumIsDifferentiable(
      t, excess, i_flare, t_cmd, t1, [&](std::size_t j) { return ValueOf(excess[j]); });
  m.push_back({"shift.engine_flare_rpm", flare, flare_smooth});

  // Tie-up: both clutches carrying torque at once (the smaller of the two, at its worst).
  if (tr.Has(tl.oncoming + "_clutch_torque_Nm") && tr.Has(tl.offgoing + "_clutch_torque_Nm")) {
    const auto& Ton = tr.Series(tl.oncoming + "_clutch_torque_Nm");
    const auto& Toff = tr.Series(tl.offgoing + "_clutch_torque_Nm");
    T tie = zero;
    std::size_t i_tie = t.size();
    std::vector<T> both(t.size(), zero);
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t_cmd && t[i] <= t1) {
        both[i] = Smaller(T(abs(Ton[i])), T(abs(Toff[i])));
        if (ValueOf(tie) < ValueOf(both[i])) i_tie = i;
        tie = Bigger(tie, both[i]);
      }
    bool s = true;
    if (i_tie < t.size()) {
      const double v = ValueOf(tie), tol = 1e-7 * std::max(std::abs(v), 1e-12);
      for (std::size_t j : Neighbours(t, i_tie))
        if (j < t.size() && t[j] >= t_cmd && t[j] <= t1 && v - ValueOf(both[j]) <= tol) s = false;
      // The worst tie-up is where one torque rises through the other (a kink of the smaller
      // of the two): between two rows where the smaller one changes clutch, it is at the
      // crossing of the two lines, above both rows (issue 20 §4: not snapped to the grid).
      // The segments run from the rows either side of the instant to its first row (the
      // state before a switch) and from its last row (the state after it): never across the
      // jump of an event, which is no crossing.
      std::size_t lo = i_tie, hi = i_tie;
      while (lo > 0 && t[lo - 1] == t[i_tie]) --lo;
      while (hi + 1 < t.size() && t[hi + 1] == t[i_tie]) ++hi;
      const std::array<std::array<std::size_t, 2>, 2> segments = {
          {{lo == 0 ? t.size() : lo - 1, lo}, {hi, hi + 1}}};
      for (const auto& [a, b] : segments) {
        if (a >= t.size() || b >= t.size() || t[a] < t_cmd || t[b] > t1) continue;
        if (!(t[b] > t[a])) continue;
        const T da = T(abs(Ton[a]) - abs(Toff[a])), db = T(abs(Ton[b]) - abs(Toff[b]));
        if (!((ValueOf(da) < 0) != (ValueOf(db) < 0))) continue;
        const T w = da / (da - db);  // crossing at a + w (b − a); it moves with the torques
        const T on = T(abs(Ton[a]) + (abs(Ton[b]) - abs(Ton[a])) * w);
        if (ValueOf(tie) < ValueOf(on)) tie = on;
      }
    }
    m.push_back({"shift.tie_up_torque_Nm", tie, s});
  }
  return m;
}

}  // namespace shift_metrics_t
}  // namespace wedgeshift
