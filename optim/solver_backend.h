#pragma once
// The solver back-end registry behind Optimise() (issue 19; internal to optim/). A back end is
// one SolverBackend, defined in its own file (ipopt_solver.cc, nlopt_solver.cc, auto_backend.cc)
// and registered by one X(...) entry of WEDGESHIFT_SOLVER_BACKENDS (solver_registry.cc). The
// registry is what every other place asks: the solver-name check of the flags and the files
// (CheckSolverNameAt), the help of --solver and the docs of solver.name / solver.inner
// (SolverNamesHelp, so docs/keys/*.md are generated from it), whether a solver needs the
// problem's gradients, and Optimise()'s dispatch. Nothing outside a back end's file compares
// a solver name with a literal.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "optim/solver.h"
#include "optim/tracker.h"

namespace wedgeshift {
namespace optim_internal {

// What Optimise() hands the back end once the Tracker has the initial point: `y0` is that point
// repaired onto the bounds and the knot order (scaled coordinates).
struct BackendRun {
  NlpProblem* problem = nullptr;
  Tracker* t = nullptr;
  const std::vector<double>* y0 = nullptr;
  const OptimOptions* o = nullptr;
  std::string argument;  // the text after a family's prefix ("LN_BOBYQA" of "nlopt:LN_BOBYQA")
};

struct SolverBackend {
  // "ipopt"; a family ends in ':' ("nlopt:") and is written prefix + argument.
  std::string name;
  // How a family is written and an example ("nlopt:<ALGORITHM>", "nlopt:LN_BOBYQA"); the
  // messages list "pattern (e.g. example)". Empty for a plain name.
  std::string pattern, example;
  // What it does, in parentheses after the name in --solver and solver.name.
  std::string summary;
  // Families: the arguments allowed after the prefix and what one is ("NLopt algorithm").
  std::function<std::vector<std::string>()> arguments;
  std::string argument_kind;
  // May run inside another job's loop (design's solver.inner, a study's calibration); false
  // for a back end that runs its own parallel stages (auto).
  bool nestable = true;
  // Whether the solver written with `argument` asks the problem for gradients (refused with
  // gradients: exact on a model without sensitivities).
  std::function<bool(const std::string& argument)> takes_gradients;
  // The most evaluations a run with `o` on n variables may spend (the progress bar's total):
  // o.max_evaluations per start, what the back end adds.
  std::function<std::size_t(const OptimOptions& o, std::size_t n)> budget;
  // What it says when the model has no sensitivities and it goes on without them (empty:
  // nothing to say; a back end that takes gradients is refused instead).
  std::string without_gradients;
  // The solve after the initial point: fills r's stages, iterations, failed_starts and
  // derivative_test_output as it goes and returns the status word (OptimResult::status).
  std::function<std::string(const BackendRun& run, OptimResult* r)> run;
};

// Every registered back end, in the order the help lists them (solver_registry.cc).
const std::vector<const SolverBackend*>& SolverBackends();

// The back end of `solver` (the plain name or the family whose prefix it starts with) and, for
// a family, the argument after the prefix; null when no back end matches.
const SolverBackend* FindSolverBackend(const std::string& solver, std::string* argument);

// One start of a multi-start back end (ipopt, nlopt:): runs from y0 and returns the status
// word; `iterations` its iteration count.
using StartFn = std::function<std::string(const std::vector<double>& y0, std::size_t* iterations)>;

// The multi-start loop that ipopt and nlopt: share: start 0 from run.y0, o.starts - 1 more
// from seeded Latin-hypercube points (repaired), each with o.max_evaluations, one "start"
// stage each named `method`; a start that throws is recorded as "failed: <why>" and the run
// goes on. Returns the joined status ("start k: ..." when there are several).
std::string RunStarts(const BackendRun& run, const std::string& method, const StartFn& start,
                      OptimResult* r);

// RunStarts' budget: o.max_evaluations per start (o.starts, 0: one).
std::size_t MultiStartBudget(const OptimOptions& o, std::size_t num_variables);

}  // namespace optim_internal
}  // namespace wedgeshift
