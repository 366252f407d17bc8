#pragma once
// The phase machine of a clutch-to-clutch shift (paper §4): before the command, the phases of
// the calibration in order, then "done". It knows times only; the model asks it for the
// current phase, the time into it, and the times at which its commands have kinks, and tells
// it when a phase-end condition was met. Root functions (all in t, continuous between events):
//   0  t − (end of the current phase, or the command time before the command)
//   1  the phase's end condition (given by the model), 1 when the phase has none
//   2  a triangle wave in t that is zero at every kink of the phase's command profiles and
//      changes sign there: t − k_0 before the first kink k_0, then ±min(t − k_{i−1}, k_i − t)
//      with alternating signs, ±(t − k_last) after the last. A root function must cross zero
//      at each kink; t − NextKink(t) never does (it jumps from 0⁻ to the next kink's −gap).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/shift/shift_calibration.h"

namespace wedgeshift {

inline constexpr int kShiftRoots = 3;
// The monitor roots of a model with a shift (OdeSystem::first_monitor_root), after its
// sequencer's: Ṫ_v of the shift's output shaft, and Ḟ_n of the on-coming clutch in the last
// phase, whose zeros are the extrema the shift metrics read (issue 20 §4).
inline constexpr int kShiftMonitorRoots = 2;
// Phases shorter than this (s) are skipped: duration_s = 0 is allowed, and an optimiser that
// drives a duration to 0 gets the shift without that phase.
inline constexpr double kShortestPhase = 1e-9;
// Torque-phase end (end_when: offgoing_torque_zero): the off-going clutch's torque has fallen
// to this (N·m); root |T_off| − kOffgoingTorqueZeroNm (powertrain and driveline alike).
inline constexpr double kOffgoingTorqueZeroNm = 1.0;

class ShiftSequencer {
 public:
  static constexpr int kBefore = -1;

  ShiftSequencer() = default;
  explicit ShiftSequencer(const ShiftCalibration* cal) : cal_(cal) { Reset(); }

  bool active() const { return cal_ && cal_->active(); }
  const ShiftCalibration& calibration() const { return *cal_; }
  void Reset() {
    phase_ = kBefore;
    phase_start_ = 0.0;
    starts_.assign(cal_ ? cal_->phases.size() + 1 : 0, std::numeric_limits<double>::quiet_NaN());
    kinks_.clear();
    skipped_.clear();
  }

  int phase() const { return phase_; }
  bool commanded() const { return phase_ != kBefore; }
  bool done() const { return cal_ && phase_ >= static_cast<int>(cal_->phases.size()); }
  // The phase whose commands apply: the current one, or the last one after the end (its
  // profiles hold their final values).
  const ShiftPhase& command_phase() const {
    const int n = static_cast<int>(cal_->phases.size());
    return cal_->phases[phase_ < n ? phase_ : n - 1];
  }
  double command_phase_start() const {
    const int n = static_cast<int>(cal_->phases.size());
    return phase_ < n ? phase_start_ : starts_[n - 1];
  }
  double PhaseTime(double t) const { return t - command_phase_start(); }
  // Phases the last Advance() skipped (indices into calibration().phases), for the events.
  const std::vector<int>& skipped() const { return skipped_; }
  // Start time of phase i (NaN if not reached); index phases.size() = the end of the last.
  const std::vector<double>& phase_starts() const { return starts_; }

  double PhaseEndTime() const {
    if (!active()) return std::numeric_limits<double>::infinity();
    if (phase_ == kBefore) return cal_->command_time;
    if (done()) return std::numeric_limits<double>::infinity();
    return phase_start_ + cal_->phases[phase_].duration;
  }

  // Next kink (> t) of the command profiles of the current phase.
  double NextKink(double t) const {
    double next = std::numeric_limits<double>::infinity();
    if (!commanded() || done()) return next;
    const ShiftPhase& p = cal_->phases[phase_];
    for (const Profile* prof : {&p.oncoming_current, &p.offgoing_current, &p.oncoming_pressure,
                                &p.offgoing_pressure, &p.oncoming_force, &p.offgoing_force})
      for (double b : prof->breakpoints()) {
        const double tb = phase_start_ + b;
        if (tb > t + 1e-12 && tb < next) next = tb;
      }
    return next;
  }

  const std::string& end_condition() const {
    static const std::string kNone = "duration";
    if (!commanded() || done()) return kNone;
    return cal_->phases[phase_].end_when;
  }

  // g[0], g[2]; g[1] is the model's (the condition value), set to 1 here.
  void Roots(double t, double* g) const {
    const double end = PhaseEndTime();
    g[0] = std::isfinite(end) ? t - end : -1.0;
    g[1] = 1.0;
    g[2] = KinkRoot(t);
  }

  // Root 2 (header comment): continuous in t, zero and changing sign at every kink of the
  // current phase; −1 when the phase has none.
  double KinkRoot(double t) const {
    if (kinks_.empty()) return -1.0;
    if (t < kinks_.front()) return t - kinks_.front();
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(kinks_.begin(), kinks_.end(), t) -
                                 kinks_.begin());  // kinks_[i-1] <= t < kinks_[i]
    const double sign = (i % 2 == 1) ? 1.0 : -1.0;
    const double since = t - kinks_[i - 1];
    if (i == kinks_.size()) return sign * since;
    return sign * std::min(since, kinks_[i] - t);
  }

  // Moves to the next phase at t (the command, a phase's end). A phase shorter than
  // kShortestPhase is skipped (it starts and ends at t, see skipped()): its end root
  // t − (start + duration) would be zero at the restart, where CVODE cannot see it cross,
  // and the shift would stall in it to the end of the run.
  void Advance(double t) {
    skipped_.clear();
    if (done()) return;
    ++phase_;
    phase_start_ = t;
    if (phase_ < static_cast<int>(starts_.size())) starts_[phase_] = t;
    while (!done() && cal_->phases[phase_].duration < kShortestPhase) {
      skipped_.push_back(phase_);
      ++phase_;
      starts_[phase_] = t;
    }
    kinks_.clear();
    if (done()) return;
    for (double k = NextKink(t); std::isfinite(k); k = NextKink(k)) kinks_.push_back(k);
  }

 private:
  const ShiftCalibration* cal_ = nullptr;
  int phase_ = kBefore;
  double phase_start_ = 0.0;
  std::vector<double> starts_;
  std::vector<double> kinks_;  // kinks of the current phase after its start, increasing
  std::vector<int> skipped_;
};

}  // namespace wedgeshift
