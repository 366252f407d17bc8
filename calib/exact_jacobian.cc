#include "calib/exact_jacobian.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <atomic>
#include <functional>
#include <limits>
#include <thread>

#include "core/common/parameter_path.h"
#include "core/sim/gradient.h"
#include "core/common/parallel_for.h"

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

bool ExactJacobianSupported(const PreparedFit& fit, int log, const std::vector<double>& x,
                            int threads, std::string* reason, long* simulations,
                            long* sensitivity_runs, bool zero_column_check) {
  const PreparedLog& L = fit.logs[log];
  if (L.model_vars.empty()) {
    *reason = "no model variable";
    return false;
  }
  const std::vector<int> all = All(L);
  try {  // 1. the kind and the parameter names, on two samples
    Scenario sc = LogScenarioAt(fit, log, x);
    sc.t_end = std::min(sc.t_end, 2.0 / sc.sample_rate);
    ComputeGradient(sc, RequestFor(fit, log, all));
  } catch (const std::exception& e) {
    *reason = e.what();
    return false;
  }
  if (!zero_column_check) return true;
  // 2. every parameter reaches the AutoDiff evaluation: exact vs forward differences.
  const int np = int(all.size());
  LogJacobianRun run;
  std::string err;
  bool exact_ok = false;
  std::vector<std::vector<std::vector<double>>> plus(np), base(1);
  std::vector<double> dx(np, 0.0);
  std::vector<char> ok(np + 1, 0);
  // The reference runs at the sensitivity run's tolerances: FD noise ≈ rtol / h stays small.
  const double jr = fit.problem.solver.jacobian_rtol;
  std::vector<std::function<void()>> tasks;
  tasks.push_back([&]() {
    exact_ok = LogSignalJacobian(fit, log, x, all, jr, &run, &err);
  });
  tasks.push_back([&]() {
    std::string e;
    ok[np] = PredictLog(fit, log, x, &base[0], &e, DriveKnotChange{}, jr) ? 1 : 0;
  });
  for (int q = 0; q < np; ++q)
    tasks.push_back([&, q]() {
      const int v = L.model_vars[q];
      const FitVariable& var = fit.vars[v];
      std::vector<double> xp = x;
      const double h = fit.problem.solver.fd_step * var.scale * std::max(1.0, std::abs(x[v] / var.scale));
      dx[q] = x[v] + h <= var.upper ? h : -h;  // stay inside the bounds
      xp[v] = x[v] + dx[q];
      std::string e;
      ok[q] = PredictLog(fit, log, xp, &plus[q], &e, DriveKnotChange{}, jr) ? 1 : 0;
    });
  ParallelFor(tasks.size(), static_cast<std::size_t>(std::max(1, threads)),
              [&](std::size_t i, std::size_t) { tasks[i](); });
  if (simulations) *simulations += np + 1;
  if (sensitivity_runs) *sensitivity_runs += 1;
  if (!exact_ok) {
    *reason = err;
    return false;
  }
  if (!ok[np]) return true;  // no reference: nothing to hold against the sensitivities
  std::vector<double> ne(np, 0.0), nc(np, 0.0), nd(np, 0.0);
  double largest = 0.0;
  for (int q = 0; q < np; ++q) {
    if (!ok[q]) continue;
    const double scale = fit.vars[L.model_vars[q]].scale;
    for (std::size_t s = 0; s < base[0].size(); ++s)
      for (int k = 0; k < L.n_samples; ++k) {
        const double c = (plus[q][s][k] - base[0][s][k]) / dx[q] * scale;
        const double e = run.d[q][s][k] * scale;
        if (std::isfinite(c)) nc[q] += c * c;
        if (std::isfinite(e)) ne[q] += e * e;
        if (std::isfinite(c) && std::isfinite(e)) nd[q] += (e - c) * (e - c);
      }
    largest = std::max(largest, nc[q]);
  }
  std::vector<std::string> missing, wrong;
  for (int q = 0; q < np; ++q) {
    if (!(nc[q] > 1e-6 * largest)) continue;  // a column the log hardly sees: FD noise
    const std::string& name = fit.problem.parameters[fit.vars[L.model_vars[q]].param].name;
    const bool unread = std::find(run.unread.begin(), run.unread.end(), name) != run.unread.end();
    if (ne[q] < 1e-6 * nc[q])
      missing.push_back(name + (unread ? " (read by no AutoDiff evaluation)" : ""));
    else if (nd[q] > 0.25 * 0.25 * nc[q])
      wrong.push_back(name + " (" + FormatRounded(std::sqrt(nd[q] / nc[q]) * 100.0) + " %)");
  }
  if (missing.empty() && wrong.empty()) return true;
  *reason = "";
  if (!missing.empty())
    *reason = "the sensitivities do not reach " + JoinList(missing) +
              " (exact column 0, finite differences' not)";
  if (!wrong.empty())
    *reason += (reason->empty() ? "" : "; ") + std::string("exact and finite-difference columns "
               "disagree by more than 25 % for ") + JoinList(wrong);
  return false;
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
    TightenTolerances(&sc, rtol);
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
  out->unread = g.unread;
  return true;
}

}  // namespace wedgeshift
