#pragma once
// Solvers on the NlpProblem interface (optim/nlp.h): "auto" (the default, optim/auto_solver.cc: a
// parallel space-filling stage, local polish from the best distinct basins, Ipopt with exact
// gradients where the metrics are differentiable at the incumbent), Ipopt with exact gradients
// where the problem has them (else central finite differences), NLopt by algorithm name (AUGLAG
// around algorithms without constraint support), multi-start from seeded space-filling points
// (each start repaired onto the bounds and the knot order first, NlpProblem::Repair). Every evaluation is recorded; the answer is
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
  std::string solver = "auto";    // "auto" | "ipopt" | "nlopt:<ALGORITHM>" (e.g. nlopt:LN_BOBYQA)
  // Simulations (FD points included) per start; for auto, per basin polished (its local
  // polish and Ipopt stage), the space-filling stage's `samples` on top.
  std::size_t max_evaluations = 400;
  // auto: points of the space-filling stage (0: kAutoSamplesPerVariable per variable).
  std::size_t samples = 0;
  // auto: the local method of its polish stage (an NLopt name without "nlopt:"; AUGLAG around
  // it when it has no constraint support). Empty: kAutoLocal.
  std::string auto_local;
  // NLopt derivative-free algorithms' first step, fraction of each range (0: NLopt's default).
  double initial_step = 0.0;
  std::size_t max_iterations = 50;    // Ipopt iterations
  double tol = 1e-4;               // Ipopt tol; NLopt relative tolerance on f and x
  double constraint_tol = 1e-6;    // feasible: every g_j <= constraint_tol
  double fd_step = 1e-3;           // central-difference step, fraction of (upper - lower)
  // ipopt, nlopt: 1: from the initial point only; k: + (k-1) LHS points. auto: the basins
  // raced (the best k distinct points of the initial point and the samples, one local run
  // each; kAutoFinalists of them restarted, basin 0 and the best of them given to Ipopt).
  // 0: the solver's default (1; auto: kAutoBasins).
  std::size_t starts = 0;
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

// One stage of a run (summary.json "stages"): auto's sample / local / ipopt stages, or one
// start of the ipopt and nlopt solvers. Its own best point (best feasible of the points the
// stage evaluated, else the least violation), cost and time.
struct StageResult {
  std::string name;            // "sample", "local", "ipopt", "start"
  std::size_t start = 0;       // basin or start index
  std::string method;          // e.g. "latin_hypercube", "AUGLAG(LN_BOBYQA)", "ipopt (exact)"
  std::string status;          // the solver's word, "skipped: <why>" or "failed: <why>"
  bool feasible = false;
  std::vector<double> x;       // the stage's best point (empty: it evaluated none)
  PointValue value;
  std::size_t evaluations = 0;      // plain evaluations of the stage
  std::size_t exact_gradients = 0;  // sensitivity runs of the stage
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;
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
  std::vector<StageResult> stages;
  std::size_t failed_starts = 0;  // starts that ended in an error (reason in their stage status)
  std::string infeasible_reason;  // when !feasible: the violated constraint or failure reason
  std::string derivative_test_output;  // Ipopt's checker report, when asked
};

// Called after each iteration (for the progress line).
using ProgressFn = std::function<void(const HistoryRow&)>;

// Throws InputError for an unknown solver or algorithm name (listing the allowed ones).
OptimResult Optimise(NlpProblem* problem, const OptimOptions& options,
                     const ProgressFn& progress = {});

// auto: the space-filling stage's default size, the basins raced and, of them, the finalists
// that go on to the restarts and Ipopt (basin 0 and the best others by their local round;
// measured on the benchmark and confirmed on a held-out set of the all-shifts problems,
// optim/README.md "solver: auto": 4 basins and 2 finalists missed the best basin by 2.6 % and
// 3.5 % on two held-out problems, whose winning starts ranked 7th of the samples).
constexpr std::size_t kAutoSamplesPerVariable = 12;
constexpr std::size_t kAutoBasins = 8;
constexpr std::size_t kAutoFinalists = 3;
// auto's local method (measured against LN_BOBYQA inside AUGLAG, optim/README.md).
constexpr const char* kAutoLocal = "LN_BOBYQA";

// The solver names, read from the back-end registry (optim/solver_backend.h: auto, ipopt,
// nlopt:<ALGORITHM> today). A new back end is its own file plus one line of
// WEDGESHIFT_SOLVER_BACKENDS (optim/solver_registry.cc); every function below follows.

// The one check of a solver name, from a flag or a file (an optimiser problem's solver.name, a
// design's solver.inner, a study's calibration solver). allow_auto false: only the back ends
// that may run nested in another job's loop (every one but auto). `where` names the flag or the
// file and key; the InputError is "<where>: 'X' is not a solver; allowed: ..." and, for an
// unknown argument of a family, "<where>: 'nlopt:X' is not a solver: unknown NLopt algorithm
// (did you mean ...); allowed: ...".
void CheckSolverNameAt(const std::string& where, const std::string& solver, bool allow_auto = true);
// The same, `what` after the name (kept for its callers).
void CheckSolverName(const std::string& solver, const std::string& what);

// Every name the check accepts ("auto", "ipopt", "nlopt:LN_BOBYQA", ...), in registry order.
std::vector<std::string> SolverNames(bool nested_only = false);

// The registered solvers for --solver and the docs of solver.name / solver.inner: "auto (...),
// ipopt (...) or nlopt:<ALGORITHM> (...; NLopt algorithm: LN_BOBYQA, ...)". Static storage (a
// field descriptor keeps the pointer).
const std::string& SolverNamesHelp(bool nested_only = false);

// The most evaluations Optimise() may spend with `o` on n variables (the ETA's total).
std::size_t SolverBudget(const OptimOptions& o, std::size_t num_variables);
// What o.solver says when it runs on a model without sensitivities (empty: nothing).
std::string SolverNoteWithoutGradients(const std::string& solver);

// Whether `solver` asks the problem for gradients (ipopt, nlopt:LD_*): refused with
// gradients: exact on a model without sensitivities. False for an unknown name.
bool SolverTakesGradients(const std::string& solver);

// The NLopt algorithms accepted after "nlopt:" (for messages and --help).
std::vector<std::string> NloptAlgorithmNames();

}  // namespace wedgeshift
