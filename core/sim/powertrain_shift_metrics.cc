// The powertrain model's window metrics (core/sim/model.h): the shift metrics of
// core/shift/shift_metrics.h from the rows around a commanded shift, on double after a plain
// run and on SensAD (with their parameter gradients) after a sensitivity run.
#include <algorithm>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/powertrain/gearbox.h"
#include "core/shift/shift_metrics.h"
#include "core/shift/shift_metrics_t.h"
#include "core/sim/powertrain_model.h"

namespace wedgeshift {
namespace {

ShiftMetricInputs MetricInputs(const PowertrainConfig& pc) {
  ShiftMetricInputs in;
  in.kind = pc.shift.kind;
  in.time_limit = pc.shift.time_limit;
  // The model validated the gearbox when it was built (GearboxKinematics::Build).
  in.ratio_from =
      AnalyzeGearOfValidSpec(pc.gearbox, FindGear(pc.gearbox, pc.shift.from_gear)).ratio;
  in.ratio_to = AnalyzeGearOfValidSpec(pc.gearbox, FindGear(pc.gearbox, pc.shift.to_gear)).ratio;
  return in;
}

}  // namespace

void PowertrainModel::CheckRun(double t_end) const {
  if (!c_.shift.active()) return;
  const double t_cmd = c_.shift.command_time;
  if (!(t_cmd > 0.0))
    throw InputError("powertrain.shift.command_time_s = " + FormatRounded(t_cmd) +
                     " s: the command must come after the start (> 0 s; the slope rule of "
                     "paper §4.1 reads the slip at the command)");
  if (!(t_cmd < t_end))
    throw InputError("powertrain.shift.command_time_s = " + FormatRounded(t_cmd) +
                     " s is not before t_end_s = " + FormatRounded(t_end) +
                     " s: the shift would never be commanded; lower command_time_s or raise "
                     "t_end_s");
}

MetricWindow PowertrainModel::metric_window() const {
  MetricWindow w;
  if (!c_.shift.active()) return w;
  const double after_lock = ShiftMetricInputs{}.after_lock;
  w.active = true;
  w.t_begin = c_.shift.command_time;
  w.t_cap = w.t_begin + c_.shift.time_limit + after_lock;
  w.what = "the shift window (powertrain.shift.time_limit_s = " +
           FormatRounded(c_.shift.time_limit) + " s + " + FormatRounded(after_lock) + " s)";
  w.key_to_lower = "time_limit_s";
  return w;
}

void PowertrainModel::AppendWindowMetrics(const Trajectory& window, double t_end,
                                          std::vector<Metric>* metrics,
                                          std::string* error) const {
  const ShiftTimeline tl = timeline();
  if (!tl.active) return;
  const ShiftMetricInputs in = MetricInputs(c_);
  for (Metric& m : ComputeShiftMetrics(window, tl, in)) metrics->push_back(m);
  // A window cut by the end of the run would give metrics of part of the shift.
  *error = MetricWindowError(tl, in, t_end);
}

std::vector<std::string> PowertrainModel::WindowMetricColumns() const {
  return shift_metrics_t::ShiftMetricColumns(timeline());
}

std::vector<shift_metrics_t::MetricT<SensAD>> PowertrainModel::WindowMetricsAD(
    const std::vector<std::string>& columns, const std::vector<std::vector<SensAD>>& series,
    const std::vector<const double*>& params, double t_end) const {
  const int np = static_cast<int>(params.size());
  const auto ad = [&](double v, const std::vector<double>& g) {
    SensDerivVector d = SensDerivVector::Zero(np);
    for (int k = 0; k < np && k < static_cast<int>(g.size()); ++k) d(k) = g[k];
    return SensAD(v, d);
  };
  const ShiftTimeline tl = timeline();
  shift_metrics_t::Times<SensAD> times;
  std::vector<double> d_cmd(np, 0.0);
  for (int k = 0; k < np; ++k) d_cmd[k] = params[k] == &c_.shift.command_time ? 1.0 : 0.0;
  times.command = ad(tl.command_time, d_cmd);
  times.lock = ad(tl.lock_time, lock_time_gradient());
  times.release = ad(tl.release_time, release_time_gradient());
  for (std::size_t i = 0; i < tl.phase_starts.size(); ++i)
    times.phase_starts.push_back(ad(tl.phase_starts[i], i < phase_start_gradients().size()
                                                            ? phase_start_gradients()[i]
                                                            : std::vector<double>{}));
  const ShiftMetricInputs in = MetricInputs(c_);
  const std::string cut = MetricWindowError(tl, in, t_end);
  if (!cut.empty()) throw SimulationError(cut);
  shift_metrics_t::Table<SensAD> table{&columns, nullptr, ad(0.0, {}), &series};
  return shift_metrics_t::ShiftMetricsT<SensAD>(table, tl, times, in);
}

std::vector<std::string> PowertrainModel::DefaultGradientMetrics() const {
  if (!c_.shift.active())
    return {"final.vehicle_speed_kmh", "final.output_torque_Nm", "final.engine_speed_rpm"};
  // The on-coming clutch's name is the model's; the metrics every shipped problem uses.
  const std::string on = timeline().oncoming;
  return {"shift.shift_time_s",       "shift.jerk_rms_m_s3",       "shift.friction_energy." + on + "_J",
          "shift.engine_flare_rpm",   "shift.output_torque_dip_Nm", "shift.peak_current_A",
          "final.vehicle_speed_kmh"};
}

}  // namespace wedgeshift
