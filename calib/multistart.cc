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
  if (screen_iterations < max_iterations && !res.final_outcome.converged) {
    LocalOutcome polish = solve(res.final_outcome.x, max_iterations, -1);
    if (polish.usable) {
      polish.cost_initial = res.final_outcome.cost_initial;
      polish.iterations += res.final_outcome.iterations;
      res.final_outcome = polish;
      res.polished = true;
    }
  }
  return res;
}

}  // namespace wedgeshift
