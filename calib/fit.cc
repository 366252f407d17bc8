#include "calib/fit.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/evaluation_callback.h>

#include "core/common/error.h"
#include "calib/exact_jacobian.h"
#include "core/common/parallel_for.h"
#include "calib/multistart.h"
#include "core/common/eigen.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

using Clock = std::chrono::steady_clock;
using Series2 = std::vector<std::vector<double>>;  // [signal][sample]

// All simulations of one evaluation point: the nominal run of every log and, when Ceres asks
// for Jacobians, per log either one forward-sensitivity run (exact, calib/exact_jacobian.h) or
// the central-difference runs of every model variable. All runs of one evaluation share the
// threads (work stealing); a log with exact Jacobians and threads to spare (fewer exact logs
// than threads, no central-difference runs) splits its variables over several sensitivity runs.
class SimulationCache : public ceres::EvaluationCallback {
 public:
  SimulationCache(const PreparedFit& fit, const std::vector<double>* z, int threads, double h,
                  std::vector<char> exact, double jacobian_rtol)
      : fit_(fit), z_(z), threads_(threads), h_(h), exact_(std::move(exact)),
        jacobian_rtol_(jacobian_rtol) {
    const std::size_t nl = fit.logs.size();
    pred_.resize(nl);
    ok_.assign(nl, 0);
    dpred_.resize(nl);
    for (std::size_t l = 0; l < nl; ++l) dpred_[l].resize(fit.logs[l].model_vars.size());
  }

  // Ceres may announce Jacobians for a candidate point it then rejects, and announce a "new"
  // point that equals the last one: runs are keyed by the parameter values, and the
  // central-difference runs are made only when a residual block really asks for Jacobians.
  void PrepareForEvaluation(bool, bool) override {
    std::vector<double> x(z_->size());
    for (std::size_t v = 0; v < x.size(); ++v) x[v] = (*z_)[v] * fit_.vars[v].scale;
    if (have_point_ && x == x_) return;
    x_ = x;
    have_point_ = true;
    have_jacobian_ = false;
    // Outside the bounds: no run, the point is invalid (see the solver setup in SolveFit).
    bool inside = true;
    for (std::size_t v = 0; v < x.size(); ++v)
      inside = inside && x[v] >= fit_.vars[v].lower && x[v] <= fit_.vars[v].upper;
    if (!inside) {
      std::fill(ok_.begin(), ok_.end(), 0);
      return;
    }
    std::vector<std::function<void()>> tasks;
    for (std::size_t l = 0; l < fit_.logs.size(); ++l)
      tasks.push_back([this, l]() {
        std::string err;
        ok_[l] = PredictLog(fit_, int(l), x_, &pred_[l], &err) ? 1 : 0;
        if (!ok_[l]) SetError(err);
      });
    ParallelFor(tasks.size(), static_cast<std::size_t>(std::max(1, threads_)),
                [&](std::size_t i, std::size_t) { tasks[i](); });
    simulations_ += long(tasks.size());
    have_point_ = true;
    have_jacobian_ = false;
  }

  // Fills the Jacobians of the current point once (called from the cost functions).
  void EnsureJacobians() const {
    std::lock_guard<std::mutex> g(jac_mu_);
    if (have_jacobian_) return;
    const_cast<SimulationCache*>(this)->ComputeJacobians();
    have_jacobian_ = true;
    ++jacobian_evaluations_;
  }
  long jacobian_evaluations() const { return jacobian_evaluations_; }

  bool ok(int log) const { return ok_[log] != 0; }
  const Series2& pred(int log) const { return pred_[log]; }
  // d pred / d z of the log's i-th model variable.
  const Series2& dpred(int log, int i) const { return dpred_[log][i]; }
  const std::vector<double>& x() const { return x_; }
  // Forget the cached point (the held set changed: the same x may now run other tied values).
  void Invalidate() { have_point_ = false; have_jacobian_ = false; }
  long simulations() const { return simulations_; }
  long sensitivity_runs() const { return sensitivity_runs_; }
  long sensitivity_failures() const { return sensitivity_failures_; }
  std::string error() const { return error_; }

 private:
  void SetError(const std::string& e) {
    std::lock_guard<std::mutex> g(mu_);
    error_ = e;
  }

  void ComputeJacobians() {
    struct Job {
      int log, i;     // log, index into its model_vars
      int side;       // +1 / -1
      Series2 out;
      bool ok = false;
      double dz = 0;  // actual step in z
    };
    struct ExactJob {
      int log;
      std::vector<int> subset;  // indices into the log's model_vars
      LogJacobianRun run;
      bool ok = false;
      std::string error;
    };
    const std::size_t nl = fit_.logs.size();
    std::vector<char> central(nl, 0);
    int n_exact = 0;
    for (std::size_t l = 0; l < nl; ++l) {
      central[l] = exact_[l] ? 0 : 1;
      n_exact += exact_[l] ? 1 : 0;
    }
    bool any_central = false;
    for (std::size_t l = 0; l < nl; ++l)
      any_central = any_central || (central[l] && !fit_.logs[l].model_vars.empty());
    std::vector<ExactJob> exact_jobs;
    for (std::size_t l = 0; l < nl; ++l) {
      if (!exact_[l]) continue;
      const int nv = int(fit_.logs[l].model_vars.size());
      if (nv == 0) continue;
      const int chunks =
          any_central ? 1 : std::max(1, std::min(nv, threads_ / std::max(1, n_exact)));
      for (int c = 0; c < chunks; ++c) {
        ExactJob e;
        e.log = int(l);
        for (int i = c; i < nv; i += chunks) e.subset.push_back(i);
        exact_jobs.push_back(std::move(e));
      }
    }
    auto central_jobs = [&](std::vector<Job>* jobs) {
      for (std::size_t l = 0; l < nl; ++l)
        if (central[l])
          for (std::size_t i = 0; i < fit_.logs[l].model_vars.size(); ++i)
            for (int side : {+1, -1}) jobs->push_back({int(l), int(i), side, {}, false, 0.0});
    };
    auto central_task = [this](Job& j) {
      const int v = fit_.logs[j.log].model_vars[j.i];
      const FitVariable& var = fit_.vars[v];
      const double z = (*z_)[v];
      const double h = h_ * std::max(1.0, std::abs(z));
      double zp = z + j.side * h;
      // Stay inside the bounds: the side that would leave them becomes the nominal point.
      if (zp * var.scale > var.upper || zp * var.scale < var.lower) zp = z;
      j.dz = zp - z;
      if (j.dz == 0.0) return;
      std::vector<double> x = x_;
      x[v] = zp * var.scale;
      std::string err;
      j.ok = PredictLog(fit_, j.log, x, &j.out, &err);
    };
    std::vector<Job> jobs;
    central_jobs(&jobs);
    {
      std::vector<std::function<void()>> tasks;
      // Sensitivity runs first: they are the long ones (work stealing balances the rest).
      for (ExactJob& e : exact_jobs)
        tasks.push_back([this, &e]() {
          e.ok = LogSignalJacobian(fit_, e.log, x_, e.subset, jacobian_rtol_, &e.run, &e.error);
        });
      for (Job& j : jobs) tasks.push_back([&central_task, &j]() { central_task(j); });
      ParallelFor(tasks.size(), static_cast<std::size_t>(std::max(1, threads_)),
                  [&](std::size_t i, std::size_t) { tasks[i](); });
    }
    sensitivity_runs_ += long(exact_jobs.size());
    // A failed sensitivity run: that log falls back to central differences at this point.
    std::vector<char> fell_back(nl, 0);
    for (const ExactJob& e : exact_jobs)
      if (!e.ok && !fell_back[e.log]) {
        fell_back[e.log] = 1;
        ++sensitivity_failures_;
        SetError(e.error);
      }
    if (std::find(fell_back.begin(), fell_back.end(), 1) != fell_back.end()) {
      std::fill(central.begin(), central.end(), 0);
      for (std::size_t l = 0; l < nl; ++l) central[l] = fell_back[l];
      std::vector<Job> more;
      central_jobs(&more);
      std::vector<std::function<void()>> tasks;
      for (Job& j : more) tasks.push_back([&central_task, &j]() { central_task(j); });
      ParallelFor(tasks.size(), static_cast<std::size_t>(std::max(1, threads_)),
                  [&](std::size_t i, std::size_t) { tasks[i](); });
      for (Job& j : more) jobs.push_back(std::move(j));
      for (std::size_t l = 0; l < nl; ++l) central[l] = !exact_[l] || fell_back[l];
    }
    for (const Job& j : jobs) simulations_ += j.dz != 0.0 ? 1 : 0;
    // Exact columns: d pred / d z = (d pred / d p, per key unit) · scale (z = p / scale).
    for (const ExactJob& e : exact_jobs) {
      if (!e.ok || fell_back[e.log]) continue;
      const PreparedLog& L = fit_.logs[e.log];
      for (std::size_t q = 0; q < e.subset.size(); ++q) {
        const int i = e.subset[q];
        const double scale = fit_.vars[L.model_vars[i]].scale;
        Series2& d = dpred_[e.log][i];
        d = e.run.d[q];
        for (std::vector<double>& sig : d)
          for (double& g : sig) g = std::isfinite(g) ? g * scale : 0.0;
      }
    }
    for (std::size_t l = 0; l < nl; ++l) {
      if (!central[l]) continue;
      for (std::size_t i = 0; i < fit_.logs[l].model_vars.size(); ++i) {
        const Job* plus = nullptr;
        const Job* minus = nullptr;
        for (const Job& j : jobs)
          if (j.log == int(l) && j.i == int(i) && j.ok) (j.side > 0 ? plus : minus) = &j;
        const Series2& nom = pred_[l];
        Series2& d = dpred_[l][i];
        d.assign(nom.size(), std::vector<double>(nom.empty() ? 0 : nom[0].size(), 0.0));
        const Series2* a = plus ? &plus->out : &nom;
        const Series2* b = minus ? &minus->out : &nom;
        const double dz = (plus ? plus->dz : 0.0) - (minus ? minus->dz : 0.0);
        if (dz == 0.0) continue;  // both sides failed: no information, zero column
        for (std::size_t s = 0; s < nom.size(); ++s)
          for (std::size_t k = 0; k < nom[s].size(); ++k) {
            const double g = ((*a)[s][k] - (*b)[s][k]) / dz;
            d[s][k] = std::isfinite(g) ? g : 0.0;
          }
      }
    }
  }

  const PreparedFit& fit_;
  const std::vector<double>* z_;
  int threads_;
  double h_;
  std::vector<char> exact_;   // per log: exact Jacobians (sensitivities), else central
  double jacobian_rtol_;
  long sensitivity_runs_ = 0, sensitivity_failures_ = 0;
  std::vector<double> x_;
  std::vector<Series2> pred_;
  std::vector<char> ok_;
  std::vector<std::vector<Series2>> dpred_;
  bool have_point_ = false;
  mutable bool have_jacobian_ = false;
  mutable long jacobian_evaluations_ = 0;
  mutable std::mutex jac_mu_;
  long simulations_ = 0;
  std::mutex mu_;
  std::string error_;
};

// The robustified residual r̃ = sign(r) √ρ(r²) and its derivative factor dr̃/dr (see BlockCost).
double Robustify(const ceres::LossFunction* loss, double r, double* factor) {
  if (!loss) {
    *factor = 1.0;
    return r;
  }
  double rho[3];
  loss->Evaluate(r * r, rho);
  const double root = std::sqrt(rho[0]);
  *factor = root > 0 ? rho[1] * std::abs(r) / root : std::sqrt(rho[1]);
  return r < 0 ? -root : root;
}

// Residual block of one log × fitted signal; reads the cache filled for this point.
// Ceres applies a LossFunction to a block's whole squared norm; a spike is one sample, so the
// loss is applied here per residual instead: r̃ = sign(r) √ρ(r²), dr̃/dθ = ρ'(r²) |r| / √ρ(r²)
// dr/dθ, which makes ½ Σ r̃² the robust cost ½ Σ ρ(r²) exactly (Gauss–Newton on r̃).
class BlockCost : public ceres::CostFunction {
 public:
  BlockCost(const SimulationCache* cache, const PreparedFit* fit, const FitBlock* block,
            ceres::LossFunction* loss)
      : cache_(cache), fit_(fit), b_(block), loss_(loss) {
    set_num_residuals(int(b_->rows.size()));
    for (int v : fit_->logs[b_->log].model_vars) {
      vars_.push_back(v);
      mutable_parameter_block_sizes()->push_back(1);
    }
    if (b_->offset_var >= 0) {
      vars_.push_back(b_->offset_var);
      mutable_parameter_block_sizes()->push_back(1);
    }
  }
  const std::vector<int>& vars() const { return vars_; }

  bool Evaluate(double const* const* params, double* residuals,
                double** jacobians) const override {
    if (!cache_->ok(b_->log)) return false;
    const std::vector<double>& y = cache_->pred(b_->log)[b_->signal];
    const int n_model = int(fit_->logs[b_->log].model_vars.size());
    const double offset =
        b_->offset_var >= 0 ? params[n_model][0] * fit_->vars[b_->offset_var].scale : 0.0;
    const double w = b_->weight;
    const std::size_t m = b_->rows.size();
    if (factor_.size() != m) factor_.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      const double r = w * (y[b_->rows[i]] + offset - b_->measured[i]);
      if (!std::isfinite(r)) return false;
      residuals[i] = Robustify(loss_.get(), r, &factor_[i]);
    }
    if (jacobians) {
      cache_->EnsureJacobians();
      for (int j = 0; j < n_model; ++j) {
        if (!jacobians[j]) continue;
        const std::vector<double>& d = cache_->dpred(b_->log, j)[b_->signal];
        for (std::size_t i = 0; i < m; ++i) jacobians[j][i] = factor_[i] * w * d[b_->rows[i]];
      }
      if (b_->offset_var >= 0 && jacobians[n_model]) {
        const double g = w * fit_->vars[b_->offset_var].scale;
        for (std::size_t i = 0; i < m; ++i) jacobians[n_model][i] = factor_[i] * g;
      }
    }
    return true;
  }

 private:
  const SimulationCache* cache_;
  const PreparedFit* fit_;
  const FitBlock* b_;
  std::unique_ptr<ceres::LossFunction> loss_;
  mutable std::vector<double> factor_;  // Ceres evaluates the blocks on one thread
  std::vector<int> vars_;
};

class ProgressForwarder : public ceres::IterationCallback {
 public:
  ProgressForwarder(const FitProgressCallback& cb, std::function<long()> simulations,
                    Clock::time_point t0, const int* start, int starts, const int* stage)
      : cb_(cb), sims_(std::move(simulations)), t0_(t0), start_(start), starts_(starts),
        stage_(stage) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (cb_) {
      FitProgress p;
      p.start = *start_;
      p.starts = starts_;
      p.iteration = s.iteration;
      p.cost = s.cost;
      p.step_norm = s.step_norm;
      p.simulations = sims_();
      p.stage = *stage_;
      p.elapsed_s = std::chrono::duration<double>(Clock::now() - t0_).count();
      cb_(p);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  FitProgressCallback cb_;
  std::function<long()> sims_;
  Clock::time_point t0_;
  const int* start_;
  int starts_;
  const int* stage_;
};

ceres::LossFunction* MakeLoss(const FitLossSpec& l) {
  if (l.kind == "huber") return new ceres::HuberLoss(l.scale);
  if (l.kind == "cauchy") return new ceres::CauchyLoss(l.scale);
  if (l.kind == "soft_l1") return new ceres::SoftLOneLoss(l.scale);
  return nullptr;
}

std::string Fmt(double v) { return FormatRounded(v); }

// The driving signals' share of the parameter covariance (errors in variables). The knot
// values v of every drive profile are least-squares estimates from noisy log samples, with
// covariance Σ_v (DriveProfileFit). A change δv moves the weighted, robustified residuals by
// J̃_v δv and the Gauss–Newton solution by δz = −C J̃ᵀ J̃_v δv, with C = (J̃ᵀJ̃)⁺ the
// covariance factor of the solver variables z: so Cov(z) gains G Σ_v Gᵀ, G = C J̃ᵀ J̃_v. Without
// it the intervals reflect the fitted signals' noise only, and a noisy driving signal (the
// bench's plate speed at 5 rpm through the Stribeck term) moves the estimates by several of
// those σ. J̃_v by central differences of whole runs at the solution, 2 per uncertain knot.
struct DriveShare {
  Eigen::MatrixXd cov;   // n × n, solver variables
  long simulations = 0;
};

DriveShare DriveCovariance(const PreparedFit& fit, const SimulationCache& cache,
                           const std::vector<double>& z, const Eigen::MatrixXd& Cz,
                           const ceres::LossFunction* loss, int threads, double h_rel) {
  const int n = int(fit.vars.size());
  DriveShare out;
  out.cov = Eigen::MatrixXd::Zero(n, n);
  struct Knot {
    int log = 0, drive = 0, knot = 0;
    double h = 0.0;
    Series2 plus, minus;
    bool ok_plus = false, ok_minus = false;
  };
  std::vector<Knot> knots;
  for (std::size_t l = 0; l < fit.logs.size(); ++l)
    for (std::size_t d = 0; d < fit.logs[l].drives.size(); ++d) {
      const DriveProfileFit& df = fit.logs[l].drives[d];
      const std::size_t K = df.knot_value.size();
      double vmax = 0.0;
      for (double v : df.knot_value) vmax = std::max(vmax, std::abs(v));
      for (std::size_t k = 0; k < K; ++k) {
        // A knot known to 1e-5 of the profile's largest value counts as exact (the plateaus
        // of a quantised current, fitted through its ramps' rounding): its share is nil and
        // its 2 runs would be wasted.
        if (!(std::sqrt(df.covariance[k * K + k]) > 1e-5 * vmax)) continue;
        Knot kn;
        kn.log = int(l);
        kn.drive = int(d);
        kn.knot = int(k);
        kn.h = h_rel * std::max({std::abs(df.knot_value[k]), vmax, 1e-12});
        knots.push_back(std::move(kn));
      }
    }
  if (knots.empty()) return out;
  std::vector<std::function<void()>> tasks;
  for (Knot& kn : knots)
    for (int side : {+1, -1})
      tasks.push_back([&fit, &cache, &kn, side]() {
        const DriveProfileFit& df = fit.logs[kn.log].drives[kn.drive];
        DriveKnotChange c{kn.drive, kn.knot, df.knot_value[kn.knot] + side * kn.h};
        std::string err;
        const bool ok = PredictLog(fit, kn.log, cache.x(), side > 0 ? &kn.plus : &kn.minus,
                                   &err, c);
        (side > 0 ? kn.ok_plus : kn.ok_minus) = ok;
      });
  ParallelFor(tasks.size(), static_cast<std::size_t>(std::max(1, threads)),
              [&](std::size_t i, std::size_t) { tasks[i](); });
  out.simulations = long(tasks.size());

  // B = J̃ᵀ J̃_v (n × knots), accumulated block by block at the solution.
  const int nk = int(knots.size());
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, nk);
  Eigen::VectorXd jrow(n);
  for (const FitBlock& b : fit.blocks) {
    const PreparedLog& L = fit.logs[b.log];
    const std::vector<double>& y = cache.pred(b.log)[b.signal];
    const double off = b.offset_var >= 0 ? z[b.offset_var] * fit.vars[b.offset_var].scale : 0.0;
    std::vector<int> mine;
    for (int q = 0; q < nk; ++q)
      if (knots[q].log == b.log) mine.push_back(q);
    if (mine.empty()) continue;
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      const int k = b.rows[i];
      double f = 1.0;
      Robustify(loss, b.weight * (y[k] + off - b.measured[i]), &f);
      jrow.setZero();
      for (std::size_t j = 0; j < L.model_vars.size(); ++j)
        jrow[L.model_vars[j]] = f * b.weight * cache.dpred(b.log, int(j))[b.signal][k];
      if (b.offset_var >= 0) jrow[b.offset_var] = f * b.weight * fit.vars[b.offset_var].scale;
      for (int q : mine) {
        const Knot& kn = knots[q];
        const double yp = kn.ok_plus ? kn.plus[b.signal][k] : y[k];
        const double ym = kn.ok_minus ? kn.minus[b.signal][k] : y[k];
        const double dv = (kn.ok_plus ? kn.h : 0.0) + (kn.ok_minus ? kn.h : 0.0);
        const double g = dv > 0 ? (yp - ym) / dv : 0.0;
        if (std::isfinite(g)) B.col(q) += jrow * (f * b.weight * g);
      }
    }
  }
  const Eigen::MatrixXd G = Cz * B;
  Eigen::MatrixXd Sv = Eigen::MatrixXd::Zero(nk, nk);
  for (int a = 0; a < nk; ++a)
    for (int c = 0; c < nk; ++c) {
      const Knot& ka = knots[a];
      const Knot& kc = knots[c];
      if (ka.log != kc.log || ka.drive != kc.drive) continue;
      const DriveProfileFit& df = fit.logs[ka.log].drives[ka.drive];
      Sv(a, c) = df.covariance[ka.knot * df.knot_value.size() + kc.knot];
    }
  out.cov = G * Sv * G.transpose();
  return out;
}

// The Jacobian source of every log: exact where requested and the sensitivities cover the log
// (ExactJacobianSupported), else central with the reason.
std::vector<FitLogJacobian> JacobianSources(const PreparedFit& fit, const std::string& jacobian,
                                            const std::vector<double>& x, int threads,
                                            std::vector<char>* exact, long* simulations,
                                            long* sensitivity_runs, bool check_support = true) {
  std::vector<FitLogJacobian> out;
  exact->assign(fit.logs.size(), 0);
  for (std::size_t l = 0; l < fit.logs.size(); ++l) {
    FitLogJacobian lj;
    lj.log = fit.logs[l].name;
    lj.jacobian = "central";
    if (jacobian == "central") {
      lj.reason = "solver.jacobian: central";
    } else if (ExactJacobianSupported(fit, int(l), x, threads, &lj.reason, simulations,
                                      sensitivity_runs, check_support)) {
      lj.jacobian = "exact";
      (*exact)[l] = 1;
    }
    out.push_back(lj);
  }
  return out;
}

// Weighted JᵀJ (no loss) of the scaled solver variables at the cache's current point, whose
// Jacobians must be filled (SimulationCache::EnsureJacobians).
Eigen::MatrixXd WeightedJtJ(const PreparedFit& fit, const SimulationCache& cache) {
  const int n = int(fit.vars.size());
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(n, n);
  for (const FitBlock& b : fit.blocks) {
    const PreparedLog& L = fit.logs[b.log];
    std::vector<int> all = L.model_vars;
    if (b.offset_var >= 0) all.push_back(b.offset_var);
    Eigen::VectorXd row(all.size());
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      for (std::size_t i = 0; i < L.model_vars.size(); ++i)
        row[int(i)] = b.weight * cache.dpred(b.log, int(i))[b.signal][b.rows[r]];
      if (b.offset_var >= 0) row[int(L.model_vars.size())] = b.weight * fit.vars[b.offset_var].scale;
      for (std::size_t a = 0; a < all.size(); ++a)
        for (std::size_t c = 0; c < all.size(); ++c) JtJ(all[a], all[c]) += row[a] * row[c];
    }
  }
  return JtJ;
}

// Columns the data does not see (calib/fit.h): ‖J_v‖ ≤ fraction · max_u ‖J_u‖, and moving the
// variable across its whole bound range would change the weighted residuals by less than one
// σ (‖J_v‖ (z_hi − z_lo) < 1). The second condition keeps a relative test from holding what
// the data does see when another column is huge (a start near self-locking makes d F_n / d μ_k
// 10⁶ times a sensor offset's column).
std::vector<char> UnseenColumns(const PreparedFit& fit, const Eigen::MatrixXd& JtJ, double fraction) {
  const int n = int(JtJ.rows());
  double largest = 0.0;
  for (int v = 0; v < n; ++v) largest = std::max(largest, std::sqrt(std::max(0.0, JtJ(v, v))));
  std::vector<char> out(n, 0);
  for (int v = 0; v < n; ++v) {
    const double c = std::sqrt(std::max(0.0, JtJ(v, v)));
    const double range = (fit.vars[v].upper - fit.vars[v].lower) / fit.vars[v].scale;
    out[v] = !(c > fraction * largest) && !(c * range >= 1.0);
  }
  return out;
}

// Lag-1 autocorrelation of residuals e on model rows `rows` (pairs of adjacent rows only).
double Lag1(const std::vector<double>& e, const std::vector<int>& rows) {
  if (e.empty()) return 0.0;
  double mean = 0;
  for (double x : e) mean += x;
  mean /= double(e.size());
  double s0 = 0, s1 = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    s0 += (e[i] - mean) * (e[i] - mean);
    if (i + 1 < e.size() && rows[i + 1] == rows[i] + 1) s1 += (e[i] - mean) * (e[i + 1] - mean);
  }
  return s0 > 0 ? s1 / s0 : 0.0;
}

// s² of the weighted residuals at the cache's point z (robust losses: (1.4826 MAD)², so
// outliers do not inflate it) and the mean lag-1 autocorrelation over the blocks.
struct ResidualStats {
  double s2 = 0.0;
  double rho1_mean = 0.0;
};
ResidualStats ResidualStatistics(const PreparedFit& fit, const SimulationCache& cache,
                                 const std::vector<double>& z, double cost, int free_vars) {
  ResidualStats st;
  std::vector<double> a;
  double rho = 0.0;
  for (const FitBlock& b : fit.blocks) {
    const std::vector<double>& y = cache.pred(b.log)[b.signal];
    const double off = b.offset_var >= 0 ? z[b.offset_var] * fit.vars[b.offset_var].scale : 0.0;
    std::vector<double> e;
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      e.push_back(b.measured[i] - y[b.rows[i]] - off);
      a.push_back(std::abs(b.weight * e.back()));
    }
    rho += Lag1(e, b.rows);
  }
  st.rho1_mean = fit.blocks.empty() ? 0.0 : rho / double(fit.blocks.size());
  const int dof = int(a.size()) - free_vars;
  if (dof <= 0) return st;
  st.s2 = 2.0 * cost / dof;
  if (fit.problem.loss.kind != "squared" && !a.empty()) {
    std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
    const double mad = 1.4826 * a[a.size() / 2];
    st.s2 = mad * mad * double(a.size()) / dof;
  }
  return st;
}

// The basin test (calib/fit.h): s² ≫ 1 with autocorrelated residuals.
bool FailsBasinTest(const ResidualStats& st, double basin_s2) {
  return !(st.s2 <= basin_s2) && st.rho1_mean > 0.5;
}

std::vector<std::string> Labels(const PreparedFit& fit, const std::vector<char>& which) {
  std::vector<std::string> out;
  for (std::size_t v = 0; v < which.size(); ++v)
    if (which[v]) out.push_back(fit.vars[v].label);
  return out;
}

// One local least-squares problem over a fit (the whole window, or a continuation stage's
// WindowedFit): its own copy of the prepared fit (whose held flags it sets), simulation
// cache and Ceres problem. Not movable: the cache and the cost functions point into it.
class LocalFit {
 public:
  LocalFit(PreparedFit fit, const std::vector<char>& exact, int threads, ceres::IterationCallback* cb)
      : fit_(std::move(fit)), z_(fit_.vars.size()),
        cache_(fit_, &z_, threads, fit_.problem.solver.fd_step, exact,
               fit_.problem.solver.jacobian_rtol) {
    const std::size_t n = fit_.vars.size();
    ceres::Problem::Options po;
    po.evaluation_callback = &cache_;
    problem_ = std::make_unique<ceres::Problem>(po);
    // Bounds: a candidate outside them is an invalid step (the cost functions fail, the trust
    // region shrinks) rather than a Ceres bound: with bounds Ceres follows every rejected step
    // with a projected line search that needs Jacobians, i.e. 2n simulations per trial point.
    for (std::size_t v = 0; v < n; ++v) problem_->AddParameterBlock(&z_[v], 1);
    used_.assign(n, 0);
    for (const FitBlock& b : fit_.blocks) {
      auto* cost = new BlockCost(&cache_, &fit_, &b, MakeLoss(fit_.problem.loss));
      std::vector<double*> blocks;
      for (int v : cost->vars()) {
        blocks.push_back(&z_[v]);
        used_[v] = 1;
      }
      problem_->AddResidualBlock(cost, nullptr, blocks);
    }
    const FitSolverSpec& sp = fit_.problem.solver;
    so_.minimizer_type = ceres::TRUST_REGION;
    so_.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so_.linear_solver_type = ceres::DENSE_QR;
    so_.function_tolerance = sp.function_tolerance;
    so_.parameter_tolerance = sp.parameter_tolerance;
    so_.gradient_tolerance = sp.gradient_tolerance;
    so_.num_threads = 1;  // the simulations are the parallel part
    so_.max_num_consecutive_invalid_steps = 100;  // out-of-bound candidates cost no simulation
    so_.logging_type = ceres::SILENT;
    if (cb) so_.callbacks.push_back(cb);
  }
  LocalFit(const LocalFit&) = delete;
  LocalFit& operator=(const LocalFit&) = delete;

  const PreparedFit& fit() const { return fit_; }
  SimulationCache& cache() { return cache_; }
  ceres::Problem& problem() { return *problem_; }
  std::vector<double>& z() { return z_; }

  void SetHeld(const std::vector<char>& held) {
    if (held == fit_.held) return;
    // The held flags change what the model runs only through the order rules' ties.
    bool ties = false;
    for (const FitOrderRule& r : fit_.order_rules)
      ties = ties || held[r.lower] != fit_.held[r.lower] || held[r.upper] != fit_.held[r.upper];
    fit_.held = held;
    if (ties) cache_.Invalidate();
    for (std::size_t v = 0; v < held.size(); ++v) {
      if (!used_[v]) continue;  // a block-less variable is not in Ceres' reduced program
      if (held[v]) problem_->SetParameterBlockConstant(&z_[v]);
      else problem_->SetParameterBlockVariable(&z_[v]);
    }
  }

  // Runs every log at z0 (the held set as it is); false with *error when the model fails.
  bool Evaluate(const std::vector<double>& z0, std::string* error) {
    std::copy(z0.begin(), z0.end(), z_.begin());  // in place: Ceres and the cache hold &z[v]
    cache_.PrepareForEvaluation(false, true);
    for (std::size_t l = 0; l < fit_.logs.size(); ++l)
      if (!cache_.ok(int(l))) {
        if (error) *error = cache_.error();
        return false;
      }
    return true;
  }

  // The variables the data does not see at z0 (plus any no residual block uses), from one
  // Jacobian evaluation there (the solver's first iteration reuses it). Empty when the model
  // fails at z0.
  std::vector<char> Unseen(const std::vector<double>& z0, const std::vector<char>& held,
                           std::string* error) {
    SetHeld(held);
    if (!Evaluate(z0, error)) return {};
    cache_.PrepareForEvaluation(true, true);
    cache_.EnsureJacobians();
    std::vector<char> u = UnseenColumns(fit_, WeightedJtJ(fit_, cache_), fit_.problem.solver.unseen_fraction);
    for (std::size_t v = 0; v < u.size(); ++v) u[v] = u[v] || !used_[v];
    return u;
  }

  // The local solver from z0 with `held` constant; the cache is left at the end point.
  LocalOutcome Solve(const std::vector<double>& z0, int iterations, const std::vector<char>& held,
                     int* successful_steps, ResidualStats* stats) {
    LocalOutcome o;
    SetHeld(held);
    std::string err;
    if (!Evaluate(z0, &err)) {
      o.x = z0;
      o.usable = false;
      o.status = "MODEL_FAILS";
      o.message = err;
      return o;
    }
    so_.max_num_iterations = iterations;
    ceres::Solver::Summary sm;
    ceres::Solve(so_, problem_.get(), &sm);
    o.x = z_;
    o.cost_initial = sm.initial_cost;
    o.cost_final = sm.final_cost;
    o.iterations = int(sm.iterations.size()) - 1;
    o.status = ceres::TerminationTypeToString(sm.termination_type);
    o.message = sm.message;
    o.converged = sm.termination_type == ceres::CONVERGENCE;
    o.usable = sm.termination_type != ceres::FAILURE && std::isfinite(sm.final_cost);
    if (!o.usable && o.message.empty()) o.message = cache_.error();
    if (successful_steps) *successful_steps = sm.num_successful_steps;
    if (stats && o.usable && Evaluate(o.x, nullptr)) {
      int free_vars = 0;
      for (std::size_t v = 0; v < held.size(); ++v) free_vars += held[v] || !used_[v] ? 0 : 1;
      *stats = ResidualStatistics(fit_, cache_, z_, o.cost_final, free_vars);
    }
    return o;
  }

 private:
  PreparedFit fit_;
  std::vector<double> z_;
  SimulationCache cache_;
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Solver::Options so_;
  std::vector<char> used_;
};
// What SolveFit keeps of each start besides its outcome (calib/multistart.h).
struct StartExtra {
  bool continued = false;
  double s2 = 0.0;
  int successful_steps = 0;
  std::vector<FitStageResult> stages;
  std::vector<char> held;   // this start's held set (the initial one plus what vanished)
};

// Every start of the multistart stage as the result reports it (key units), and how many
// reached the best cost within 1 %.
void StartResults(const PreparedFit& fit, const MultistartResult& ms,
                  std::map<int, StartExtra>& extras, FitResult* out) {
  FitResult& res = *out;
  const std::size_t n = fit.vars.size();
  res.starts_at_best = 0;
  for (const StartRecord& sr : ms.starts) {
    FitStartResult fr;
    fr.index = sr.index;
    for (std::size_t v = 0; v < n; ++v) {
      fr.start.push_back(sr.start[v] * fit.vars[v].scale);
      fr.end.push_back(sr.outcome.x[v] * fit.vars[v].scale);
    }
    fr.cost_initial = sr.outcome.cost_initial;
    fr.cost_final = sr.outcome.cost_final;
    fr.iterations = sr.outcome.iterations;
    fr.status = sr.outcome.status;
    const StartExtra& ex = extras[sr.index];
    fr.residual_variance = ex.s2;
    fr.continued = ex.continued;
    fr.stages = ex.stages;
    if (sr.outcome.usable &&
        sr.outcome.cost_final <= ms.starts[ms.best].outcome.cost_final * 1.01 + 1e-12)
      ++res.starts_at_best;
    res.starts.push_back(std::move(fr));
  }
}

// The covariance of the solver variables z at the solution (ceres::Covariance with DENSE_SVD:
// the pseudo-inverse where the logs do not see a direction), before the s² scaling; NaN, and
// a warning, when it cannot be computed.
std::vector<double> SolutionCovariance(ceres::Problem* problem, std::vector<double>* z_in,
                                       FitResult* out) {
  FitResult& res = *out;
  std::vector<double>& z = *z_in;
  const std::size_t n = z.size();
  std::vector<double> C(n * n, std::numeric_limits<double>::quiet_NaN());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // pseudo-inverse: drop directions the logs do not see
  co.min_reciprocal_condition_number = 1e-14;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<const double*> blocks;
  for (std::size_t v = 0; v < n; ++v) blocks.push_back(&z[v]);
  res.covariance_ok = cov.Compute(blocks, problem) && cov.GetCovarianceMatrix(blocks, C.data());
  if (!res.covariance_ok)
    res.warnings.push_back("the covariance could not be computed (ceres::Covariance failed)");
  return C;
}

// The warnings for the variables held because no fitted signal depends on them at the start
// (and, for one tied to a free one by an order rule, where it follows).
void HeldWarnings(const PreparedFit& fit, const std::vector<char>& held, FitResult* out) {
  FitResult& res = *out;
  const FitProblem& p = fit.problem;
  const std::size_t n = fit.vars.size();
  res.held = Labels(fit, held);
  for (std::size_t v = 0; v < n; ++v) {
    if (!held[v]) continue;
    std::string tie;
    for (const FitOrderRule& r : fit.order_rules) {
      if (int(v) == r.upper && !held[r.lower])
        tie = " (raised to " + fit.vars[r.lower].label + " where the model's rule " +
              fit.vars[v].label + " >= " + fit.vars[r.lower].label + " needs it)";
      if (int(v) == r.lower && !held[r.upper])
        tie = " (lowered to " + fit.vars[r.upper].label + " where the model's rule " +
              fit.vars[r.upper].label + " >= " + fit.vars[v].label + " needs it)";
    }
    res.warnings.push_back("no fitted signal depends on " + fit.vars[v].label + " in these logs "
                           "(its Jacobian column is below " + Fmt(p.solver.unseen_fraction) +
                           " of the largest at the initial values): held at its initial value" +
                           tie);
  }
}

// One continuation stage of a start as the result reports it.
FitStageResult StageRecord(const LocalFit& lf, int stage, double fraction, const LocalOutcome& o,
                           const ResidualStats& st, const std::vector<char>& h) {
  FitStageResult r;
  r.stage = stage;
  r.window_fraction = fraction;
  r.cost_initial = o.cost_initial;
  r.cost_final = o.cost_final;
  r.residual_variance = st.s2;
  r.iterations = o.iterations;
  r.status = o.status;
  r.held = Labels(lf.fit(), h);
  return r;
}

// The parameters of the result at the solution x_end (key units): values, σ (the fitted
// signals' noise and the drives' share: Ct = s² C + D, Cd = D), 95 % intervals, bounds;
// without σ for the blind variables (held, or unseen at the end). And the correlations.
void ParameterResults(const PreparedFit& fit, const std::vector<double>& x_end,
                      const std::vector<char>& held, const std::vector<char>& blind,
                      const Eigen::MatrixXd& Ct, const Eigen::MatrixXd& Cd, double t975,
                      FitResult* out) {
  FitResult& res = *out;
  const FitProblem& p = fit.problem;
  const std::size_t n = fit.vars.size();
  for (std::size_t v = 0; v < n; ++v) {
    const FitVariable& var = fit.vars[v];
    const FitParameterSpec& spec = p.parameters[var.param];
    FitParameterResult r;
    r.label = var.label;
    r.name = spec.name;
    r.log = var.log >= 0 ? fit.logs[var.log].name : "";
    r.unit = spec.is_offset() ? UnitOfKey(spec.offset_signal()) : UnitOfKey(spec.name);
    // μ_s is a coefficient, not a time: its "_s" is the paper's "static".
    const std::string last = spec.name.substr(spec.name.find_last_of('.') + 1);
    if (last == "mu_s") r.unit = "";
    r.initial = var.initial;
    r.value = x_end[v];
    r.held = held[v] != 0;
    r.lower = var.lower;
    r.upper = var.upper;
    const double tol = 1e-3 * (var.upper - var.lower);
    r.at_bound = r.value <= var.lower + tol || r.value >= var.upper - tol;
    r.sigma = var.scale * std::sqrt(std::max(0.0, Ct(int(v), int(v))));
    r.sigma_drive = var.scale * std::sqrt(std::max(0.0, Cd(int(v), int(v))));
    r.lo95 = r.value - t975 * r.sigma;
    r.hi95 = r.value + t975 * r.sigma;
    if (blind[v]) {
      r.sigma = r.sigma_drive = r.lo95 = r.hi95 = std::numeric_limits<double>::quiet_NaN();
      r.identifiable = false;
      r.at_bound = false;  // held where it started, or not determined: no bound question
    }
    res.parameters.push_back(r);
  }
  res.correlation.assign(n, std::vector<double>(n, std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const double d = std::sqrt(Ct(int(a), int(a)) * Ct(int(b), int(b)));
      if (d > 0 && std::isfinite(d) && !blind[a] && !blind[b])
        res.correlation[a][b] = Ct(int(a), int(b)) / d;
    }

}

// The singular values of the scaled, weighted Jacobian (no loss) and the identifiability
// warnings: its null directions, strong correlations of C alone (Cz), parameters at a bound.
void Identifiability(const PreparedFit& fit, const Eigen::MatrixXd& JtJ, const Eigen::MatrixXd& Cz,
                     const std::vector<char>& blind, FitResult* out) {
  FitResult& res = *out;
  const FitProblem& p = fit.problem;
  const std::size_t n = fit.vars.size();
  // Singular values and null directions of the scaled, weighted Jacobian (no loss), over the
  // variables the data sees: a held column is zero and would only name a spurious partner.
  std::vector<int> seen;
  for (std::size_t v = 0; v < n; ++v)
    if (!blind[v]) seen.push_back(int(v));
  const int ns = int(seen.size());
  Eigen::MatrixXd JtJs(ns, ns);
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) JtJs(a, b) = JtJ(seen[a], seen[b]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJs);
  const Eigen::VectorXd lam = eig.eigenvalues().cwiseMax(0.0);
  for (int i = ns - 1; i >= 0; --i) res.singular_values.push_back(std::sqrt(lam[i]));
  const double smax = res.singular_values.empty() ? 0.0 : res.singular_values.front();
  // Identifiability: null directions of J, then strong correlations.
  for (int i = 0; i < ns; ++i) {
    const double s = std::sqrt(lam[i]);
    if (smax > 0 && s > 1e-6 * smax) continue;
    const Eigen::VectorXd dir = eig.eigenvectors().col(i);
    int a = 0;
    for (int k = 1; k < ns; ++k)
      if (std::abs(dir[k]) > std::abs(dir[a])) a = k;
    int b = a == 0 ? (ns > 1 ? 1 : 0) : 0;
    for (int k = 0; k < ns; ++k)
      if (k != a && std::abs(dir[k]) > std::abs(dir[b])) b = k;
    a = seen[a];
    b = seen[b];
    res.parameters[a].identifiable = false;
    if (b != a) res.parameters[b].identifiable = false;
    res.warnings.push_back(
        "unidentifiable: " + res.parameters[a].label +
        (b != a ? " with partner " + res.parameters[b].label : std::string()) +
        ": the logs do not change along this combination (singular value " +
        Fmt(smax > 0 ? s / smax : 0.0) + " of the largest); fix one of them or add a log "
        "that separates them");
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (blind[a] || blind[b]) continue;  // only among the variables the data sees
      // What the fitted logs can tell apart: the correlation of C alone. The drives' share
      // can correlate parameters too (one noisy speed moves several), but that is not a
      // question of identifiability, and res.correlation reports it.
      const double dn = std::sqrt(Cz(int(a), int(a)) * Cz(int(b), int(b)));
      const double r = dn > 0 && std::isfinite(dn) ? Cz(int(a), int(b)) / dn
                                                   : std::numeric_limits<double>::quiet_NaN();
      if (!(std::abs(r) > p.correlation_warning)) continue;
      res.parameters[a].identifiable = false;
      res.parameters[b].identifiable = false;
      res.warnings.push_back("unidentifiable: " + res.parameters[a].label + " with partner " +
                             res.parameters[b].label + ": correlation " + Fmt(r) +
                             " (|r| > " + Fmt(p.correlation_warning) +
                             "); the logs hardly tell them apart");
    }
  for (const FitParameterResult& r : res.parameters)
    if (r.at_bound)
      res.warnings.push_back(r.label + " = " + Fmt(r.value) + " is at its bound [" +
                             Fmt(r.lower) + ", " + Fmt(r.upper) + "]: its interval is not "
                             "meaningful; widen the bound if it is physical");

}

// The blocks of the result: traces (measured, initial, fitted) and residual statistics, with
// a warning where the residuals are not white.
void BlockResults(const PreparedFit& fit, const std::vector<Series2>& initial_pred,
                  const SimulationCache& cache, FitResult* out) {
  FitResult& res = *out;
  const FitProblem& p = fit.problem;
  for (const FitBlock& b : fit.blocks) {
    FitBlockResult br;
    br.log = fit.logs[b.log].name;
    br.signal = p.fit[b.signal].signal;
    br.sigma = p.fit[b.signal].sigma;
    const double off = b.offset_var >= 0 ? res.parameters[b.offset_var].value : 0.0;
    const double off0 = b.offset_var >= 0 ? fit.vars[b.offset_var].initial : 0.0;
    double ss = 0;
    std::vector<double> e;
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      br.time.push_back(b.time[i]);
      br.measured.push_back(b.measured[i]);
      br.initial.push_back(initial_pred[b.log][b.signal][b.rows[i]] + off0);
      br.fitted.push_back(cache.pred(b.log)[b.signal][b.rows[i]] + off);
      e.push_back(br.measured.back() - br.fitted.back());
      ss += e.back() * e.back();
    }
    br.rms = std::sqrt(ss / double(e.size()));
    br.rho1 = Lag1(e, b.rows);
    if (br.rho1 > 0.5)
      res.warnings.push_back(br.log + ": " + br.signal + ": lag-1 residual autocorrelation " +
                             Fmt(br.rho1) + ": the residuals are not white noise (a model "
                             "error or unmodelled dynamics); the intervals are optimistic");
    res.blocks.push_back(std::move(br));
  }
}

// The verdict (calib/fit.h): a Ceres CONVERGENCE is not yet a trustworthy fit.
void SetVerdict(const LocalOutcome& best, int successful_steps, int max_it, double basin_s2,
                FitResult* out) {
  FitResult& res = *out;
  double rho_mean = 0.0;
  for (const FitBlockResult& b : res.blocks) rho_mean += b.rho1;
  rho_mean /= std::max<std::size_t>(1, res.blocks.size());
  std::vector<std::string> bound;
  for (const FitParameterResult& r : res.parameters)
    if (r.at_bound) bound.push_back(r.label);
  const std::string s2 = Fmt(res.residual_variance);
  if (best.status == "FAILURE" || !best.usable) {
    res.status = "FAILURE";
    res.status_message = "the solver failed: " + best.message;
  } else if (successful_steps == 0 && max_it > 0) {
    res.status = "NO_STEP_ACCEPTED";
    res.status_message = "no step accepted: every value is where it started (cost " +
                         Fmt(res.cost_final) + "); the start may be where the model fails to "
                         "run nearby, or the problem's σ are far off";
  } else if (best.status == "NO_CONVERGENCE") {
    res.status = "NO_CONVERGENCE";
    res.status_message = "not converged after " + std::to_string(res.iterations) +
                         " iterations (solver.max_iterations)";
  } else if (!(res.residual_variance <= basin_s2) && rho_mean > 0.5) {
    res.status = "WRONG_BASIN";
    res.status_message = "converged with s² = " + s2 + " >> 1 and autocorrelated residuals "
                         "(mean lag-1 " + Fmt(rho_mean) + "): probably a wrong basin; try "
                         "solver.continuation: on, solver.multistart, or a closer start";
  } else if (!(res.residual_variance <= basin_s2)) {
    res.status = "S2_HIGH";
    res.status_message = "converged with s² = " + s2 + " > " + Fmt(basin_s2) +
                         " but white residuals: the problem's σ are too small (intervals scaled "
                         "by s)";
  } else if (!bound.empty()) {
    res.status = "AT_BOUND";
    res.status_message = "converged with a parameter at its bound: " + JoinList(bound);
  } else {
    res.status = "CONVERGED";
    res.status_message = "converged, s² = " + s2;
  }
}

}  // namespace

ResidualJacobian EvaluateResidualJacobian(const PreparedFit& fit, const std::vector<double>& x,
                                          const std::string& jacobian, int threads,
                                          bool check_support) {
  const std::size_t n = fit.vars.size();
  ResidualJacobian out;
  std::vector<char> exact;
  long check_sims = 0, check_sens = 0;
  out.sources = JacobianSources(fit, jacobian, x, threads, &exact, &check_sims, &check_sens,
                                check_support);
  std::vector<double> z(n);
  for (std::size_t v = 0; v < n; ++v) z[v] = x[v] / fit.vars[v].scale;
  SimulationCache cache(fit, &z, threads, fit.problem.solver.fd_step, exact,
                        fit.problem.solver.jacobian_rtol);
  cache.PrepareForEvaluation(true, true);
  ceres::Problem::Options po;
  po.evaluation_callback = &cache;
  ceres::Problem problem(po);
  for (std::size_t v = 0; v < n; ++v) problem.AddParameterBlock(&z[v], 1);
  for (const FitBlock& b : fit.blocks) {
    auto* cost = new BlockCost(&cache, &fit, &b, MakeLoss(fit.problem.loss));
    std::vector<double*> blocks;
    for (int v : cost->vars()) blocks.push_back(&z[v]);
    problem.AddResidualBlock(cost, nullptr, blocks);
  }
  ceres::Problem::EvaluateOptions eo;
  for (std::size_t v = 0; v < n; ++v) eo.parameter_blocks.push_back(&z[v]);
  double cost = 0.0;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eo, &cost, &out.residuals, nullptr, &crs))
    throw SimulationError("EvaluateResidualJacobian: the model fails at the given values: " +
                          cache.error());
  out.rows = crs.num_rows;
  out.cols = crs.num_cols;
  out.J.assign(std::size_t(out.rows) * out.cols, 0.0);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k)
      out.J[std::size_t(r) * out.cols + crs.cols[k]] = crs.values[k];
  out.simulations = cache.simulations() + check_sims;
  out.sensitivity_runs = cache.sensitivity_runs() + check_sens;
  return out;
}

double StudentT975(int dof) {
  const double z = 1.959963984540054;
  if (dof <= 0) return std::numeric_limits<double>::quiet_NaN();
  const double n = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

FitResult SolveFit(const PreparedFit& fit_in, const FitProgressCallback& progress) {
  const auto t_start = Clock::now();
  const FitProblem& p = fit_in.problem;
  const std::size_t n = fit_in.vars.size();
  FitResult res;
  res.warnings = fit_in.warnings;
  const int threads = static_cast<int>(ThreadCount(p.solver.threads));

  // The model's order rules at the start (μ_s ≥ μ_k): a guess that breaks one contradicts the
  // model, and neither guess is more trustworthy than the other: both move to their mean, the
  // lower one 5 % below it and the upper one 5 % above (within bounds). Not onto the rule
  // itself: while both are free a step across it is an invalid point, and from a start on it
  // every step that lowers the upper one faster would be invalid, however short.
  PreparedFit fit0 = fit_in;
  for (const FitOrderRule& r : fit0.order_rules) {
    FitVariable& lo = fit0.vars[r.lower];
    FitVariable& hi = fit0.vars[r.upper];
    if (lo.initial <= hi.initial) continue;
    const double m = 0.5 * (lo.initial + hi.initial);
    const double a = std::max(lo.lower, std::min(lo.upper, m / 1.05));
    const double b = std::max(hi.lower, std::min(hi.upper, std::max(a * 1.1, m * 1.05)));
    res.warnings.push_back("initial " + hi.label + " = " + Fmt(hi.initial) + " is below " +
                           lo.label + " = " + Fmt(lo.initial) + ", which the model forbids: " +
                           "they start at " + Fmt(b) + " and " + Fmt(a) + " (5 % either side of "
                           "their mean)");
    lo.initial = a;
    hi.initial = b;
  }
  const PreparedFit& fit = fit0;

  // Jacobian source per log (solver.jacobian): exact where the sensitivities cover the log's
  // model kind and every one of its model variables, else central differences, with the reason.
  std::vector<char> exact;
  long check_sims = 0, check_sens = 0;
  {
    std::vector<double> x0;
    for (const FitVariable& v : fit.vars) x0.push_back(v.initial);
    res.jacobians = JacobianSources(fit, p.solver.jacobian, x0, threads, &exact, &check_sims,
                                    &check_sens);
  }
  for (const FitLogJacobian& lj : res.jacobians)
    if (lj.jacobian == "central" && p.solver.jacobian == "exact")
      res.warnings.push_back(lj.log + ": central-difference Jacobians for this log (the exact "
                             "Jacobian's support check failed: " + lj.reason + ")");
  res.jacobian_rtol = p.solver.jacobian_rtol;

  const int K = p.solver.multistart;
  int current_start = 0, current_stage = -1;
  std::vector<std::unique_ptr<LocalFit>> stage_fits(p.solver.continuation_windows.size());
  std::function<long()> sims;
  ProgressForwarder fwd(progress, [&]() { return sims(); }, t_start, &current_start, K,
                        &current_stage);
  auto full_ptr = std::make_unique<LocalFit>(fit, exact, threads, &fwd);
  LocalFit& full = *full_ptr;
  SimulationCache& cache = full.cache();
  ceres::Problem& problem = full.problem();
  std::vector<double>& z = full.z();
  sims = [&]() {
    long s = cache.simulations();
    for (const auto& st : stage_fits) s += st ? st->cache().simulations() : 0;
    return s;
  };

  std::vector<double> z0(n);
  for (std::size_t v = 0; v < n; ++v) z0[v] = fit.vars[v].initial / fit.vars[v].scale;
  // The initial run, for the report and a clear error when the model cannot run at all; and
  // the structural identifiability check: what no fitted signal depends on is held.
  std::string err;
  std::vector<char> held = full.Unseen(z0, std::vector<char>(n, 0), &err);
  if (held.empty())
    throw SimulationError(p.file + ": the model fails at the initial parameter values: " + err);
  std::vector<Series2> initial_pred;
  for (std::size_t l = 0; l < fit.logs.size(); ++l) initial_pred.push_back(cache.pred(int(l)));
  const double initial_cost = [&]() {
    double c = 0.0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &c, nullptr, nullptr, nullptr);
    return c;
  }();
  HeldWarnings(fit, held, &res);
  if (std::count(held.begin(), held.end(), 0) == 0)
    throw SimulationError(p.file + ": no fitted signal depends on any fitted parameter in these "
                          "logs");

  // Multistart (solver.multistart = K): the given start plus K − 1 Halton points inside the
  // bounds (held variables keep their values), each through the local solver and, where the
  // single solve fails the basin test, the continuation over the data.
  const int max_it = p.solver.max_iterations;
  const int screen_it = K > 1 && p.solver.screen_iterations > 0
                            ? std::min(p.solver.screen_iterations, max_it) : max_it;
  std::vector<double> zlo(n), zhi(n);
  for (std::size_t v = 0; v < n; ++v) {
    zlo[v] = fit.vars[v].lower / fit.vars[v].scale;
    zhi[v] = fit.vars[v].upper / fit.vars[v].scale;
  }
  std::map<int, StartExtra> extras;
  // Whether a parameter is seen depends on where the model is: far from the truth the block
  // may run fast enough in free travel for the slip to pass zero, and μ_s shows. After each
  // stage the whole window is checked again at its end; what no signal depends on there is
  // held from then on, back at its initial value (one Jacobian per stage).
  auto hold_vanished = [&](std::vector<double>* zs, std::vector<char>* hs) {
    const std::vector<char> u = full.Unseen(*zs, *hs, nullptr);
    if (u.empty()) return;
    for (std::size_t v = 0; v < n; ++v)
      if (u[v] && !(*hs)[v] && std::count(u.begin(), u.end(), 0) > 0) {
        (*hs)[v] = 1;
        (*zs)[v] = z0[v];
      }
  };
  // The continuation over the data from s0: growing windows, each warm-started, then all.
  auto continuation = [&](const std::vector<double>& s0, int iterations, StartExtra* ex) {
    std::vector<double> zs = s0;
    ex->stages.clear();
    ex->continued = true;
    for (std::size_t i = 0; i < stage_fits.size(); ++i) {
      const double f = p.solver.continuation_windows[i];
      if (!stage_fits[i])
        stage_fits[i] = std::make_unique<LocalFit>(WindowedFit(fit, f), exact, threads, &fwd);
      LocalFit& sf = *stage_fits[i];
      current_stage = int(i);
      std::vector<char> h = sf.Unseen(zs, ex->held, nullptr);
      if (h.empty()) continue;  // the model fails here on this window: next stage
      for (std::size_t v = 0; v < n; ++v) h[v] = h[v] || ex->held[v];
      if (std::count(h.begin(), h.end(), 0) == 0) continue;
      ResidualStats st;
      const LocalOutcome o = sf.Solve(zs, iterations, h, nullptr, &st);
      ex->stages.push_back(StageRecord(sf, int(i), f, o, st, h));
      if (o.usable) zs = o.x;
      hold_vanished(&zs, &ex->held);
    }
    current_stage = int(stage_fits.size());
    ResidualStats st;
    LocalOutcome o = full.Solve(zs, iterations, ex->held, &ex->successful_steps, &st);
    ex->stages.push_back(StageRecord(full, int(stage_fits.size()), 1.0, o, st, ex->held));
    ex->s2 = st.s2;
    return o;
  };
  const LocalSolve solve = [&](const std::vector<double>& s0_in, int iterations, int index) {
    current_start = index;
    StartExtra ex;
    ex.held = index >= 0 ? held : extras[-1 - index].held;  // a polish goes on from its start
    std::vector<double> s0 = s0_in;
    for (std::size_t v = 0; v < n; ++v)
      if (held[v]) s0[v] = z0[v];
    LocalOutcome o;
    if (p.solver.continuation == "on" && index >= 0 && !stage_fits.empty()) {
      o = continuation(s0, iterations, &ex);
    } else {
      current_stage = -1;
      ResidualStats st;
      o = full.Solve(s0, iterations, ex.held, &ex.successful_steps, &st);
      ex.s2 = st.s2;
      // Only after a solve with the full budget: a screening run (solver.screen_iterations)
      // is cut short on purpose, and its s² says nothing about the basin yet.
      if (p.solver.continuation == "auto" && index >= 0 && iterations >= max_it && o.usable &&
          !stage_fits.empty() && FailsBasinTest(st, p.solver.basin_s2)) {
        StartExtra ec;
        ec.held = ex.held;
        const LocalOutcome c = continuation(s0, iterations, &ec);
        if (c.usable && c.cost_final < o.cost_final) {
          FitStageResult single;  // the single solve, marked −1
          single.stage = -1;
          single.cost_initial = o.cost_initial;
          single.cost_final = o.cost_final;
          single.residual_variance = st.s2;
          single.iterations = o.iterations;
          single.status = o.status;
          single.held = Labels(fit, ex.held);
          ec.stages.insert(ec.stages.begin(), single);
          ex = ec;
          o = c;
        } else {
          // The continuation did no better: keep the single solve (the cache moves back there).
          full.SetHeld(ex.held);
          full.Evaluate(o.x, nullptr);
          ex.stages = ec.stages;
        }
      }
    }
    extras[index] = ex;
    return o;
  };
  const MultistartResult ms =
      RunMultistart(MultistartPoints(z0, zlo, zhi, K), screen_it, max_it, solve);
  const LocalOutcome& best = ms.final_outcome;
  std::copy(best.x.begin(), best.x.end(), z.begin());
  current_start = ms.best;
  res.best_start = ms.best;
  res.polished = ms.polished;
  StartResults(fit, ms, extras, &res);
  res.stages = extras[ms.best].stages;
  {
    const std::vector<char>& hb = extras[ms.polish_index].held;
    for (std::size_t v = 0; v < n; ++v)
      if (hb[v] && !held[v])
        res.warnings.push_back("no fitted signal depends on " + fit.vars[v].label + " in these "
                               "logs where the fit went (its Jacobian column fell below " +
                               Fmt(p.solver.unseen_fraction) + " of the largest at the end of a "
                               "stage; it showed only far from the solution): held at its "
                               "initial value from there on");
    held = hb;
    res.held = Labels(fit, held);
  }
  const int successful_steps =
      (ms.polished ? extras[ms.polish_index].successful_steps : 0) + extras[ms.best].successful_steps;
  res.cost_initial = ms.starts[0].outcome.usable ? ms.starts[0].outcome.cost_initial : initial_cost;
  res.cost_final = best.cost_final;
  res.iterations = best.iterations;
  res.termination = best.status;
  res.message = best.message;
  res.converged = best.converged;
  if (K > 1 && ms.best != 0)
    res.warnings.push_back("multistart: the best of " + std::to_string(K) + " starts is start " +
                           std::to_string(ms.best) + ", not the given initial values (cost " +
                           std::to_string(ms.starts[0].outcome.cost_final) + " from them)");
  if (best.status == "FAILURE")
    res.warnings.push_back("the solver failed: " + best.message + " (" + cache.error() + ")");
  else if (best.status == "NO_CONVERGENCE")
    res.warnings.push_back("the solver stopped after " + std::to_string(res.iterations) +
                           " iterations without converging (solver.max_iterations)");
  for (const FitStartResult& fr : res.starts)
    if (fr.continued && fr.index == ms.best)
      res.warnings.push_back(
          "continuation over the data: start " + std::to_string(fr.index) + " ran through " +
          std::to_string(std::count_if(fr.stages.begin(), fr.stages.end(),
                                       [](const FitStageResult& st) { return st.stage >= 0; })) +
          " stages" + (p.solver.continuation == "on" ? std::string()
                                                     : " (its single solve failed the basin test)"));
  full.SetHeld(held);
  full.Evaluate(z, nullptr);

  // Covariance at the solution (the cache is re-filled there, with Jacobians).
  const std::vector<double> C = SolutionCovariance(&problem, &z, &res);
  cache.PrepareForEvaluation(true, true);  // the exact solution point, with Jacobians
  cache.EnsureJacobians();

  // The same check at the solution: columns that vanished there (a parameter that only
  // mattered far from it) are named; their σ is undefined too.
  const Eigen::MatrixXd JtJ = WeightedJtJ(fit, cache);
  std::vector<char> unseen_end = UnseenColumns(fit, JtJ, p.solver.unseen_fraction);
  for (std::size_t v = 0; v < n; ++v) {
    if (held[v] || !unseen_end[v]) continue;
    res.warnings.push_back("no fitted signal depends on " + fit.vars[v].label + " at the "
                           "solution (its Jacobian column is below " +
                           Fmt(p.solver.unseen_fraction) + " of the largest): its value is not "
                           "determined by these logs");
  }
  std::vector<char> blind(n, 0);  // held, or unseen at the end: σ undefined
  for (std::size_t v = 0; v < n; ++v) blind[v] = held[v] || unseen_end[v];
  const int n_free = int(std::count(held.begin(), held.end(), 0));

  res.residuals = fit.residual_count();
  res.dof = int(res.residuals) - n_free;
  res.residual_variance =
      res.dof > 0 ? ResidualStatistics(full.fit(), cache, z, res.cost_final, n_free).s2 : 1.0;
  const double t975 = StudentT975(std::max(1, res.dof));

  // Covariance of the solver variables: the fitted signals' noise, s² C, plus the driving
  // signals' share (DriveCovariance; zero when the drive profiles are exact).
  const int nv = int(n);
  Eigen::MatrixXd Cz(nv, nv);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) Cz(int(a), int(b)) = C[a * n + b];
  Eigen::MatrixXd Cd = Eigen::MatrixXd::Zero(nv, nv);
  long drive_simulations = 0;
  if (res.covariance_ok && Cz.allFinite()) {
    const std::unique_ptr<ceres::LossFunction> loss(MakeLoss(p.loss));
    const DriveShare share =
        DriveCovariance(full.fit(), cache, z, Cz, loss.get(), threads, p.solver.fd_step);
    Cd = share.cov;
    drive_simulations = share.simulations;
  }
  const Eigen::MatrixXd Ct = res.residual_variance * Cz + Cd;

  const std::vector<double> x_end = [&]() {
    std::vector<double> x(n);
    for (std::size_t v = 0; v < n; ++v) x[v] = z[v] * fit.vars[v].scale;
    return TiedValues(full.fit(), x);
  }();

  ParameterResults(fit, x_end, held, blind, Ct, Cd, t975, &res);
  Identifiability(fit, JtJ, Cz, blind, &res);
  BlockResults(fit, initial_pred, cache, &res);
  res.simulations = sims() + drive_simulations + check_sims;
  res.jacobian_evaluations = cache.jacobian_evaluations();
  res.sensitivity_runs = cache.sensitivity_runs() + check_sens;
  for (const auto& st : stage_fits)
    if (st) {
      res.jacobian_evaluations += st->cache().jacobian_evaluations();
      res.sensitivity_runs += st->cache().sensitivity_runs();
    }
  if (cache.sensitivity_failures() > 0)
    res.warnings.push_back(std::to_string(cache.sensitivity_failures()) +
                           " sensitivity run(s) failed; those Jacobians fell back to central "
                           "differences (" + cache.error() + ")");
  SetVerdict(best, successful_steps, max_it, p.solver.basin_s2, &res);
  res.trustworthy = res.status == "CONVERGED";
  res.wall_time_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return res;
}

}  // namespace wedgeshift
