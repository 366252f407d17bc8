#pragma once
// Solvers on the NlpProblem interface (optim/nlp.h): Ipopt with exact gradients where the problem
// has them (else central finite differences), NLopt by algorithm name (AUGLAG around algorithms without constraint support),
// multi-start from seeded space-filling points. Every evaluation is recorded; the answer is
// the best feasible point evaluated (least objective among points with max g_j <= tol), so
// a solver that ends on an infeasible iterate still returns the best feasible one it saw.
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "optim/nlp.h"

namespace wedgeshift {

struct OptimOptions {
  std::string solver = "ipopt";   // "ipopt" | "nlopt:<ALGORITHM>" (e.g. nlopt:LN_BOBYQA)
  std::size_t max_evaluations = 400;  // simulations (FD points included), per start
  std::size_t max_iterations = 50;    // Ipopt iterations
  double tol = 1e-4;               // Ipopt tol; NLopt relative tolerance on f and x
  double constraint_tol = 1e-6;    // feasible: every g_j <= constraint_tol
  double fd_step = 1e-3;           // central-difference step, fraction of (upper - lower)
  std::size_t starts = 1;          // 1: from the initial point only; k: + (k-1) LHS points
  unsigned seed = 1;               // LHS seed
  bool derivative_test = false;    // Ipopt's first-order derivative checker
  // Gradients for Ipopt and the LD_ algorithms: "exact" (the problem's GradientMany, where
  // HasGradients(); central differences otherwise and at points it cannot differentiate) or
  // "finite_difference" (always central differences, fd_step).
  std::string gradients = "exact";
};

// The allowed values of OptimOptions::gradients; the check throws InputError "--gradients
// <mode>: unknown; allowed: exact, finite_difference".
std::vector<std::string> GradientModeNames();
void CheckGradientMode(const std::string& mode);

// One row of the convergence history (history.csv).
struct HistoryRow {
  std::size_t iteration = 0;
  std::size_t evaluations = 0;      // simulations (points), finite-difference points included
  std::size_t exact_gradients = 0;  // exact-gradient points (sensitivity runs) so far
  std::size_t fd_fallbacks = 0;     // exact gradients that fell back to finite differences
  double objective = 0.0;      // of the iterate
  double max_violation = 0.0;  // of the iterate
  double best_feasible = 0.0;  // NaN while none
  double wall_time_s = 0.0;
  std::size_t start = 0;       // multi-start index
};

struct OptimResult {
  std::string solver;
  std::string status;          // solver's own word (e.g. "Solve_Succeeded", "XTOL_REACHED")
  bool feasible = false;       // a feasible point was found
  std::vector<double> x;       // best feasible (or, if none, least violation)
  PointValue value;
  std::vector<double> x0;
  PointValue value0;           // at the initial point
  // Cost. evaluations: plain evaluations (simulations of every operating point), the
  // finite-difference points included. exact_gradients: points differentiated by GradientMany
  // (one sensitivity run per operating point each; each counts as one evaluation against
  // max_evaluations, although a sensitivity run takes longer than a plain one: compare
  // wall_time_s and cpu_time_s). fd_gradients: gradients by central differences (2n
  // evaluations each), fd_fallbacks of them where an exact gradient was asked for but the
  // problem could not give it (first reason in fallback_reason).
  std::size_t evaluations = 0;
  std::size_t exact_gradients = 0;
  std::size_t fd_gradients = 0;
  std::size_t fd_fallbacks = 0;
  std::string fallback_reason;
  // What was used: "exact" (at least one exact gradient), "finite_difference" (gradients, none
  // exact), "none" (a derivative-free algorithm).
  std::string gradients;
  std::size_t iterations = 0;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;     // process CPU time over the run (all threads)
  std::vector<HistoryRow> history;
  std::string infeasible_reason;  // when !feasible: the violated constraint or failure reason
  std::string derivative_test_output;  // Ipopt's checker report, when asked
};

// Called after each iteration (for the progress line).
using ProgressFn = std::function<void(const HistoryRow&)>;

// Throws InputError for an unknown solver or algorithm name (listing the allowed ones).
OptimResult Optimise(NlpProblem* problem, const OptimOptions& options,
                     const ProgressFn& progress = {});

// The NLopt algorithms accepted after "nlopt:" (for messages and --help).
std::vector<std::string> NloptAlgorithmNames();

}  // namespace wedgeshift
