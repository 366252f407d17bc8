#include "core/sim/cvode_stop_loop.h"

#include <cvodes/cvodes.h>

#include "core/common/error.h"

namespace wedgeshift::cvode_support {

void RunStopLoop(void* mem, N_Vector y, double t0, double sample_dt, double eps_t,
                 const std::vector<double>& stops, int nroots, int first_monitor,
                 const Errors& errors, const StopLoopDriver& driver,
                 const StopLoopPosition* from) {
  std::vector<int> dirs(std::max(nroots, 1), 0);
  const bool sampling = sample_dt > 0;
  long sample_index = 0;
  auto sample_time = [&](long k) { return t0 + static_cast<double>(k) * sample_dt; };
  double last_emitted = t0;
  auto emit = [&](double te) {
    driver.emit(te);
    last_emitted = te;
  };
  double t = t0;
  std::size_t next_bp = 0;
  // Resuming: the first pass takes up the saved root return instead of calling CVode.
  bool resume = from != nullptr;
  if (resume) {
    if (from->dirs.size() != dirs.size() || from->next_stop >= stops.size())
      throw SimulationError("a saved run does not fit this one (its roots or stops differ)");
    t = from->t;
    sample_index = from->sample_index;
    last_emitted = from->last_emitted;
    next_bp = from->next_stop;
    dirs = from->dirs;
  } else {
    emit(t0);
    if (sampling) sample_index = 1;
  }

  Check(CVodeSetStopTime(mem, stops[next_bp]), "CVodeSetStopTime", errors);
  while (true) {
    const double stop = stops[next_bp];
    int flag = CV_ROOT_RETURN;
    if (resume) {
      resume = false;
    } else {
      // Samples due at the current time (an event can land exactly on one): emit the state
      // after the switch, so CVODE is never asked to integrate over a zero interval.
      while (sampling && t > t0 && sample_time(sample_index) <= t + eps_t &&
             sample_time(sample_index) < stop - eps_t) {
        emit(t);
        ++sample_index;
      }
      double tout = stop;
      if (sampling) {
        const double ts = sample_time(sample_index);
        if (ts < stop - eps_t) tout = ts;
      }
      driver.set_budget(t, tout);
      flag = CVode(mem, tout, y, &t, CV_NORMAL);
      driver.returned(flag, t);
      if (flag == CV_ROOT_RETURN) {
        CVodeGetRootInfo(mem, dirs.data());
        if (driver.at_root) driver.at_root({t, sample_index, last_emitted, next_bp, dirs});
      }
    }
    // A root within rounding of the stop is at the stop (issue 20 §5): CVODE's root time may
    // lie a few ulps either side of a breakpoint or t_end at the same instant (0.01 + 0.1
    // against 0.11); restarting there and then asking for the stop would be a stop behind t
    // or an empty interval. The restart a root there asks for is then decided together with
    // the breakpoint's switch: one CVodeReInit at the instant, or none.
    const bool at_stop = flag == CV_TSTOP_RETURN || t >= stop - eps_t;
    bool restart_now = false;
    if (flag == CV_ROOT_RETURN) {
      const bool switches =
          std::any_of(dirs.begin(), dirs.begin() + std::min(first_monitor, nroots),
                      [](int d) { return d != 0; });
      if (!switches) {
        // Monitors only: a row at the extremum, CVODE goes on from where it is.
        driver.monitor(t, dirs.data());
        if (!at_stop) continue;
      }
      if (switches) restart_now = driver.root(t, dirs.data());
      if (switches && !at_stop) {
        if (restart_now) {
          driver.restart(t);
          Check(CVodeSetStopTime(mem, stop), "CVodeSetStopTime", errors);
        } else {
          driver.continued();
        }
        continue;
      }
    }
    // CV_SUCCESS at a sample time, or the stop time.
    if (sampling && !at_stop) {
      emit(t);
      ++sample_index;
      continue;
    }
    // At a breakpoint or the end: emit the samples that coincide with it.
    if (sampling) {
      while (sample_time(sample_index) <= t + eps_t) {
        emit(t);
        ++sample_index;
      }
    }
    // The end is always the last row, even when sample_dt does not divide the duration.
    if (next_bp + 1 == stops.size() && last_emitted < t - eps_t) emit(t);
    if (next_bp + 1 == stops.size()) break;
    restart_now = driver.breakpoint(t, next_bp, restart_now);
    ++next_bp;
    if (restart_now) {
      driver.restart(t);
    } else {
      driver.continued();
    }
    Check(CVodeSetStopTime(mem, stops[next_bp]), "CVodeSetStopTime", errors);
  }
}

}  // namespace wedgeshift::cvode_support
