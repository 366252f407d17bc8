#include "calib/exact_jacobian.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "core/sim/gradient.h"

namespace wedgeshift {

namespace {

GradientRequest RequestFor(const PreparedFit& fit, int log, const std::vector<int>& subset) {
  const PreparedLog& L = fit.logs[log];
  GradientRequest req;
  for (int q : subset) req.wrt.push_back(fit.problem.parameters[fit.vars[L.model_vars[q]].param].name);
  // One cheap metric every model has; the signal gradients are what is wanted.
  req.metrics = {"events.count"};
  req.keep_signal_gradients = true;
  return req;
}

std::vector<int> All(const PreparedLog& L) {
  std::vector<int> s(L.model_vars.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = int(i);
  return s;
}

}  // namespace

bool ExactJacobianSupported(const PreparedFit& fit, int log, std::string* reason) {
  const PreparedLog& L = fit.logs[log];
  if (L.model_vars.empty()) {
    *reason = "no model variable";
    return false;
  }
  std::vector<double> x;
  for (const FitVariable& v : fit.vars) x.push_back(v.initial);
  try {
    Scenario sc = LogScenarioAt(fit, log, x);
    sc.t_end = std::min(sc.t_end, 2.0 / sc.sample_rate);
    ComputeGradient(sc, RequestFor(fit, log, All(L)));
  } catch (const std::exception& e) {
    *reason = e.what();
    return false;
  }
  return true;
}

bool LogSignalJacobian(const PreparedFit& fit, int log, const std::vector<double>& x,
                       const std::vector<int>& subset, double rtol, LogJacobianRun* out,
                       std::string* error) {
  const PreparedLog& L = fit.logs[log];
  const FitProblem& p = fit.problem;
  GradientResult g;
  try {
    Scenario sc = LogScenarioAt(fit, log, x);
    // The sensitivities' accuracy follows the integration's: tighten rtol (and atol by the
    // same factor) for the Jacobian run only, never loosen what the scenario asks for.
    if (rtol < sc.solver.rtol) {
      sc.solver.atol *= rtol / sc.solver.rtol;
      sc.solver.rtol = rtol;
    }
    g = ComputeGradient(sc, RequestFor(fit, log, subset));
  } catch (const std::exception& e) {
    *error = L.name + ": sensitivity run: " + e.what();
    return false;
  }
  const int np = int(subset.size());
  const Trajectory& tr = g.trajectory;
  std::vector<int> cols;
  for (const FitSignalSpec& s : p.fit) cols.push_back(tr.Column(s.signal));
  const std::vector<int> rows = SampleRows(tr, p.sample_rate, L.n_samples);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out->d.assign(np, std::vector<std::vector<double>>(
                        p.fit.size(), std::vector<double>(L.n_samples, nan)));
  for (int k = 0; k < L.n_samples; ++k) {
    if (rows[k] < 0) continue;
    const std::vector<double>& gr = g.signal_gradients[rows[k]];
    if (gr.empty()) continue;
    for (std::size_t s = 0; s < cols.size(); ++s)
      for (int q = 0; q < np; ++q) out->d[q][s][k] = gr[std::size_t(cols[s]) * np + q];
  }
  out->stats = g.stats;
  return true;
}

}  // namespace wedgeshift
