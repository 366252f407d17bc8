#pragma once
// Solvers on the NlpProblem interface (optim/nlp.h): Ipopt with central finite-difference
// gradients, NLopt by algorithm name (AUGLAG around algorithms without constraint support),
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
};

// One row of the convergence history (history.csv).
struct HistoryRow {
  std::size_t iteration = 0;
  std::size_t evaluations = 0;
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
  std::size_t evaluations = 0;
  std::size_t iterations = 0;
  double wall_time_s = 0.0;
  std::vector<HistoryRow> history;
  std::string infeasible_reason;  // when !feasible: the violated constraint or failure reason
  std::string derivative_test_output;  // Ipopt's checker report, when asked
};

// Called after each iteration (for the progress line).
using ProgressFn = std::function<void(const HistoryRow&)>;

// Throws InputError for an unknown solver or algorithm name (listing the allowed ones).
OptimResult Optimise(NlpProblem* problem, const OptimOptions& options,
                     const ProgressFn& progress = {});

// `count` seeded Latin-hypercube points in the box [lo, hi] (the multi-start points).
std::vector<std::vector<double>> LatinHypercube(std::size_t count, const std::vector<double>& lo,
                                                const std::vector<double>& hi, unsigned seed);

// The NLopt algorithms accepted after "nlopt:" (for messages and --help).
std::vector<std::string> NloptAlgorithmNames();

}  // namespace wedgeshift
