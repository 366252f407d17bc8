#pragma once
// The one event/breakpoint/sample loop of both CVODE drivers (issue 19: the plain Integrate,
// core/sim/cvode_integrator.cc, and IntegrateSensitivities, core/sim/sensitivity_integrator.cc,
// as SUNDIALS' cvsRoberts_FSA_dns.c runs one CVode loop with or without sensitivities). The
// loop owns the times: which stop comes next, which samples are due, when CVODE is asked to
// go on, and whether a switch is followed by a CVodeReInit or by a stop that keeps CVODE's
// history. What happens at each of those points (the step budget, syncing the state out of
// CVODE, a root's mode switch and, with sensitivities, their jump, a breakpoint, a restart, a
// sample row) is the driver's, through the hooks of StopLoopDriver (called once per CVode call, not per
// step: their indirection costs nothing next to the steps).
#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

#include <nvector/nvector_serial.h>

#include "core/sim/cvode_support.h"
#include "core/sim/stop_loop_position.h"

namespace wedgeshift::cvode_support {

struct StopLoopDriver {
  // Before every CVode call to tout, from the current t: the call's step limit.
  std::function<void(double t, double tout)> set_budget;
  // After every CVode call, returning flag at t: throws on a failed call (flag < 0), else the
  // driver's state is that of CVODE at t.
  std::function<void(int flag, double t)> returned;
  // A root CVODE returned at t (dirs: which roots crossed, as CVodeGetRootInfo gives them):
  // the mode switch; true when CVODE must be re-initialised after it.
  std::function<bool(double t, const int* dirs)> root;
  // A root CVODE returned at t on monitor roots only (OdeSystem::first_monitor_root): an
  // extremum of a signal, no switch. CVODE goes on with no restart.
  std::function<void(double t, const int* dirs)> monitor;
  // Breakpoint `index` (of the stops) reached at t: the model's switch there. restart_pending:
  // a root at the same instant already asked for a restart. True = re-initialise CVODE.
  std::function<bool(double t, std::size_t index, bool restart_pending)> breakpoint;
  std::function<void(double t)> restart;  // CVodeReInit from the driver's state at t
  std::function<void()> continued;        // a switch that needed no restart (a stop only)
  std::function<void(double t)> emit;     // a sample row at t
  // Optional: at every root return, before root() switches anything, where the loop is (a
  // run saved there goes on with RunStopLoop's `from`, core/sim/stop_loop_position.h).
  std::function<void(const StopLoopPosition& at)> at_root;
};

// Keeps the breakpoints strictly inside (t0, t_end), sorted, those closer than eps_t as one
// (the first of them), and appends `end` (t_end) as the last stop. time(b) is b's time.
template <class T, class TimeOf>
void MakeStops(std::vector<T>* stops, double t0, double t_end, double eps_t, T end, TimeOf time) {
  stops->erase(std::remove_if(stops->begin(), stops->end(),
                              [&](const T& b) {
                                return time(b) <= t0 + eps_t || time(b) >= t_end - eps_t;
                              }),
               stops->end());
  std::sort(stops->begin(), stops->end(),
            [&](const T& a, const T& b) { return time(a) < time(b); });
  stops->erase(std::unique(stops->begin(), stops->end(),
                           [&](const T& a, const T& b) { return time(b) - time(a) < eps_t; }),
               stops->end());
  stops->push_back(end);
}

// Runs CVODE (mem, solving into y) from t0 through every stop in `stops` (MakeStops; the last
// is t_end), sampling at t0, t0 + sample_dt, ... (sample_dt <= 0: t0 and t_end only) and at
// the end. nroots: the model's root functions, those from first_monitor on monitors
// (driver.monitor). Exceptions of the driver propagate.
// from (not null): go on from a root return an earlier run's at_root reported, in a CVODE
// set up at from->t on the state there: the loop takes up that root (root(), restart or not,
// the rest of the instant) as the earlier run did after at_root, with the same t0, sample
// grid and stops; nothing before from->t is emitted again.
void RunStopLoop(void* mem, N_Vector y, double t0, double sample_dt, double eps_t,
                 const std::vector<double>& stops, int nroots, int first_monitor,
                 const Errors& errors, const StopLoopDriver& driver,
                 const StopLoopPosition* from = nullptr);

}  // namespace wedgeshift::cvode_support
