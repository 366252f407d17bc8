#pragma once
// The one NLopt back end (issue 19): optim's solver `nlopt:ALGORITHM` (optim/nlopt_solver.cc,
// on the Tracker) and design's outer stages (design/design_engine.cc) both run NLopt through
// RunNloptBackend. It owns what NLopt needs around a run: the algorithm by name, the bounds,
// the stopping rules, the first step, AUGLAG around an algorithm without inequality support,
// the seed of the stochastic algorithms, the one restart after NLopt's mid-run "invalid
// argument" (issue 26), and the status word. The problem is minimise f(y) subject to
// g_j(y) <= 0, lower <= y <= upper.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace wedgeshift {

struct NloptProblem {
  std::vector<double> lower, upper;
  std::size_t num_constraints = 0;
  // f(y); grad (n entries) is non-null only for derivative-based algorithms (LD_*, GD_*). May
  // throw nlopt::forced_stop to end the run (NloptSettings::forced_stop_status).
  std::function<double(const double* y, double* grad)> objective;
  // g(y) into g (num_constraints entries); grad (num_constraints × n, row-major) or null.
  std::function<void(const double* y, double* g, double* grad)> constraints;
};

struct NloptSettings {
  std::string algorithm;            // an NLopt name without "nlopt:", e.g. "LN_BOBYQA"
  std::size_t max_evaluations = 0;  // NLopt's maxeval
  double xtol_rel = 1e-4;
  double ftol_rel = 0.0;            // 0: off (NLopt's default)
  double constraint_tol = 0.0;      // NLopt's tolerance on every g_j
  std::vector<double> initial_step; // per variable; empty: NLopt's default
  unsigned seed = 1;                // ISRES, CRS, MLSL, ESCH, STOGO_RAND only
  // With constraints and an algorithm without inequality support (BOBYQA, DIRECT_L, ...):
  // true, run it inside AUGLAG; false, give NLopt no constraints (the caller folds them into
  // f, e.g. as a penalty: NloptHandlesInequalities says when).
  bool auglag_for_constraints = true;
  // The status word when the objective throws nlopt::forced_stop.
  std::string forced_stop_status = "FORCED_STOP";
};

struct NloptOutcome {
  std::string status;   // NLopt's result name ("MAXEVAL_REACHED", "XTOL_REACHED", ...), with
                        // "AUGLAG(<algorithm>): " in front when wrapped
  std::size_t calls = 0;  // objective evaluations that returned
};

// Whether NLopt 2.7's `algorithm` takes inequality constraints itself.
bool NloptHandlesInequalities(const std::string& algorithm);

// Minimises from y (in: the start, out: NLopt's last point). Throws InputError for an
// unknown algorithm or a start NLopt refuses (before any evaluation).
NloptOutcome RunNloptBackend(const NloptProblem& problem, const NloptSettings& settings,
                             std::vector<double>* y);

}  // namespace wedgeshift
