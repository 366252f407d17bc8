#pragma once
// Shift-quality metrics (issue 3) from a sampled trajectory and the shift's timeline: pure
// functions of the samples, so they can be checked on synthetic signals with known answers.
#include <string>
#include <vector>

#include "core/shift/shift_timeline.h"
#include "core/sim/sim_result.h"

namespace wedgeshift {

// d y / d t by central differences on the samples (one-sided at the ends).
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y);
// Peak |v| and RMS of v over samples with t0 <= t <= t1 (time-weighted by the trapezoid rule).
double PeakAbs(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1);
double Rms(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1);
// Linear interpolation of a sampled signal at time t.
double ValueAt(const std::vector<double>& t, const std::vector<double>& v, double time);
// Time for y to first reach `level` at or after t0; −1 if never.
double FirstReach(const std::vector<double>& t, const std::vector<double>& y, double t0, double level);

struct ShiftMetricInputs {
  std::string kind;         // upshift | downshift
  double time_limit = 1.5;  // s after the command
  double ratio_from = 1.0, ratio_to = 1.0;
  double after_lock = 0.3;  // s of the window kept after the lock (or to the end of the run)
};

// The metric window [command, lock + after_lock] must fit inside the run (issue 20 §6): ""
// when it does (or the shift did not lock), else an error naming t_end_s and the end needed.
std::string MetricWindowError(const ShiftTimeline& tl, const ShiftMetricInputs& in, double t_end);

// "shift.*" metrics: completed, shift_time_s, phases, jerk, output-torque dip and overshoot,
// friction and electrical energy per clutch over the shift window, peak current, peak F_n
// and its end-phase rise, engine flare, tie-up torque.
std::vector<Metric> ComputeShiftMetrics(const Trajectory& tr, const ShiftTimeline& tl,
                                        const ShiftMetricInputs& in);

}  // namespace wedgeshift
