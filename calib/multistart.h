#pragma once
// Multistart global stage of a fit (issue 8 follow-up): K starts — the problem's initial
// values plus K − 1 points of a Halton sequence inside the parameter bounds — each run by the
// local solver (to convergence, or to a capped iteration count for screening followed by a full
// polish of the best and of the initial values), the lowest final cost wins. A local least-squares solver ends in the
// basin it starts in; a low-discrepancy set covers the box evenly with few points (unlike
// random starts, no two land close together), so K points sample K basins at most.
// (HaltonPoint: core/common/samplers.h, the toolkit's one sampler family.)
#include <functional>
#include <string>
#include <vector>

namespace wedgeshift {

// The K start points: start 0 is `initial`, start k ≥ 1 is lower + u_k (upper − lower) with
// u_k the (k−1)-th Halton point shifted by half a cell so no start sits on a bound.
std::vector<std::vector<double>> MultistartPoints(const std::vector<double>& initial,
                                                  const std::vector<double>& lower,
                                                  const std::vector<double>& upper, int K);

// What one local solve returns.
struct LocalOutcome {
  std::vector<double> x;        // final point
  double cost_initial = 0.0, cost_final = 0.0;
  int iterations = 0;
  std::string status;           // e.g. CONVERGENCE, NO_CONVERGENCE, FAILURE, MODEL_FAILS
  std::string message;          // the solver's (or the model's) message
  bool converged = false;
  bool usable = true;           // false: the model could not run there (start skipped)
};

struct StartRecord {
  int index = 0;                // 0: the given initial values
  std::vector<double> start;
  LocalOutcome outcome;
};

struct MultistartResult {
  std::vector<StartRecord> starts;
  int best = -1;                // index into starts (lowest final cost among usable ones)
  bool polished = false;        // the best was re-run with the full iteration budget
  int polish_index = -1;        // the `start_index` of the run that gave final_outcome (= best
                                // when it was not polished)
  LocalOutcome final_outcome;   // the best's outcome, after the polish when there was one
};

// Runs `solve(start, max_iterations, start_index)` from every point; screening runs get
// `screen_iterations`; when that is below `max_iterations`, the best and the given initial
// values (start 0) are polished with `max_iterations` from where they stopped, those that had
// not converged (start_index = −1 − k marks the polish of start k); the lower final cost wins.
// Throws std::runtime_error when no start could be used.
using LocalSolve = std::function<LocalOutcome(const std::vector<double>&, int, int)>;
MultistartResult RunMultistart(const std::vector<std::vector<double>>& points,
                               int screen_iterations, int max_iterations, const LocalSolve& solve);

}  // namespace wedgeshift
