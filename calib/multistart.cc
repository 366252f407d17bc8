#include "calib/multistart.h"

#include "core/common/samplers.h"

#include <stdexcept>

namespace wedgeshift {

std::vector<std::vector<double>> MultistartPoints(const std::vector<double>& initial,
                                                  const std::vector<double>& lower,
                                                  const std::vector<double>& upper, int K) {
  std::vector<std::vector<double>> pts;
  if (K < 1) return pts;
  pts.push_back(initial);
  const int d = int(initial.size());
  for (int k = 1; k < K; ++k) {
    std::vector<double> u = HaltonPoint(k - 1, d);
    std::vector<double> x(d);
    // Halton points of index < p^m lie on the grid j/p^m; keep clear of the bounds by a margin
    // of 1 % of the range (a start on a bound gets one-sided differences only).
    for (int j = 0; j < d; ++j) x[j] = lower[j] + (0.01 + 0.98 * u[j]) * (upper[j] - lower[j]);
    pts.push_back(std::move(x));
  }
  return pts;
}

MultistartResult RunMultistart(const std::vector<std::vector<double>>& points,
                               int screen_iterations, int max_iterations, const LocalSolve& solve) {
  MultistartResult res;
  for (std::size_t k = 0; k < points.size(); ++k) {
    StartRecord rec;
    rec.index = int(k);
    rec.start = points[k];
    rec.outcome = solve(points[k], screen_iterations, int(k));
    if (rec.outcome.usable &&
        (res.best < 0 || rec.outcome.cost_final < res.starts[res.best].outcome.cost_final))
      res.best = int(k);
    res.starts.push_back(std::move(rec));
  }
  if (res.best < 0) throw std::runtime_error("no start point could be used");
  res.final_outcome = res.starts[res.best].outcome;
  res.polish_index = res.best;
  if (screen_iterations >= max_iterations) return res;
  // Polish the screen's best and, when it is another start, the given initial values: the
  // cost after a capped screening run ranks starts that are still descending, and the user's
  // own start, polished, is often the deeper basin (the dyno fit: start 0 at 12 iterations
  // cost 35886 against start 4's 28260, polished 1055 against 27988). A multistart fit is
  // then never worse than the single fit from the initial values. Polish k has index −1 − k.
  std::vector<int> candidates = {res.best};
  if (res.best != 0 && res.starts[0].outcome.usable) candidates.push_back(0);
  const int screened_best = res.best;
  for (int k : candidates) {
    const LocalOutcome& screened = res.starts[k].outcome;
    LocalOutcome polished = screened;
    bool ran = false;
    if (!screened.converged) {
      LocalOutcome o = solve(screened.x, max_iterations, -1 - k);
      if (o.usable) {
        o.cost_initial = screened.cost_initial;
        o.iterations += screened.iterations;
        polished = o;
        ran = true;
      }
    }
    if (k == screened_best || polished.cost_final < res.final_outcome.cost_final) {
      res.best = k;
      res.final_outcome = polished;
      res.polished = ran;
      res.polish_index = ran ? -1 - k : k;
    }
  }
  return res;
}

}  // namespace wedgeshift
