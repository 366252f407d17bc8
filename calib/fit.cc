#include "calib/fit.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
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
    // Outside the bounds: no run, the point is invalid (see the solver setup in RunFit).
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
  ProgressForwarder(const FitProgressCallback& cb, const SimulationCache* cache, Clock::time_point t0,
                    const int* start, int starts)
      : cb_(cb), cache_(cache), t0_(t0), start_(start), starts_(starts) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (cb_) {
      FitProgress p;
      p.start = *start_;
      p.starts = starts_;
      p.iteration = s.iteration;
      p.cost = s.cost;
      p.step_norm = s.step_norm;
      p.simulations = cache_->simulations();
      p.elapsed_s = std::chrono::duration<double>(Clock::now() - t0_).count();
      cb_(p);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  FitProgressCallback cb_;
  const SimulationCache* cache_;
  Clock::time_point t0_;
  const int* start_;
  int starts_;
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

FitResult RunFit(const PreparedFit& fit, const FitProgressCallback& progress) {
  const auto t_start = Clock::now();
  const FitProblem& p = fit.problem;
  const std::size_t n = fit.vars.size();
  FitResult res;
  res.warnings = fit.warnings;

  std::vector<double> z(n);
  for (std::size_t v = 0; v < n; ++v) z[v] = fit.vars[v].initial / fit.vars[v].scale;
  const int threads = static_cast<int>(ThreadCount(p.solver.threads));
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
      res.warnings.push_back(lj.log + ": central-difference Jacobians (the sensitivities do not "
                             "cover this log: " + lj.reason + ")");
  res.jacobian_rtol = p.solver.jacobian_rtol;
  SimulationCache cache(fit, &z, threads, p.solver.fd_step, exact, p.solver.jacobian_rtol);

  // The initial run, for the report and a clear error when the model cannot run at all.
  cache.PrepareForEvaluation(false, true);
  std::vector<Series2> initial_pred;
  for (std::size_t l = 0; l < fit.logs.size(); ++l) {
    if (!cache.ok(int(l)))
      throw SimulationError(p.file + ": the model fails at the initial parameter values: " +
                            cache.error());
    initial_pred.push_back(cache.pred(int(l)));
  }

  ceres::Problem::Options po;
  po.evaluation_callback = &cache;
  ceres::Problem problem(po);
  // Bounds: a candidate outside them is an invalid step (the cost functions fail, the trust
  // region shrinks) rather than a Ceres bound: with bounds Ceres follows every rejected step
  // with a projected line search that needs Jacobians, i.e. 2n simulations per trial point.
  for (std::size_t v = 0; v < n; ++v) problem.AddParameterBlock(&z[v], 1);
  for (const FitBlock& b : fit.blocks) {
    auto* cost = new BlockCost(&cache, &fit, &b, MakeLoss(p.loss));
    std::vector<double*> blocks;
    for (int v : cost->vars()) blocks.push_back(&z[v]);
    problem.AddResidualBlock(cost, nullptr, blocks);
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = p.solver.max_iterations;
  so.function_tolerance = p.solver.function_tolerance;
  so.parameter_tolerance = p.solver.parameter_tolerance;
  so.gradient_tolerance = p.solver.gradient_tolerance;
  so.num_threads = 1;  // the simulations are the parallel part
  so.max_num_consecutive_invalid_steps = 100;  // out-of-bound candidates cost no simulation
  so.logging_type = ceres::SILENT;
  // Multistart (solver.multistart = K): the given start plus K − 1 Halton points inside the
  // bounds, each run by the local solver, the lowest final cost wins (calib/multistart.h).
  const int K = p.solver.multistart;
  const int max_it = p.solver.max_iterations;
  const int screen_it = K > 1 && p.solver.screen_iterations > 0
                            ? std::min(p.solver.screen_iterations, max_it) : max_it;
  std::vector<double> zlo(n), zhi(n);
  for (std::size_t v = 0; v < n; ++v) {
    zlo[v] = fit.vars[v].lower / fit.vars[v].scale;
    zhi[v] = fit.vars[v].upper / fit.vars[v].scale;
  }
  int current_start = 0;
  ProgressForwarder fwd(progress, &cache, t_start, &current_start, K);
  so.callbacks.push_back(&fwd);
  const LocalSolve solve = [&](const std::vector<double>& s0, int iterations, int index) {
    LocalOutcome o;
    current_start = index;
    std::copy(s0.begin(), s0.end(), z.begin());  // in place: Ceres and the cache hold &z[v]
    if (index > 0) {  // the given start was checked above
      cache.PrepareForEvaluation(false, true);
      for (std::size_t l = 0; l < fit.logs.size(); ++l)
        if (!cache.ok(int(l))) {
          o.x = s0;
          o.usable = false;
          o.status = "MODEL_FAILS";
          o.message = cache.error();
          return o;
        }
    }
    so.max_num_iterations = iterations;
    ceres::Solver::Summary sm;
    ceres::Solve(so, &problem, &sm);
    o.x = z;
    o.cost_initial = sm.initial_cost;
    o.cost_final = sm.final_cost;
    o.iterations = int(sm.iterations.size()) - 1;
    o.status = ceres::TerminationTypeToString(sm.termination_type);
    o.message = sm.message;
    o.converged = sm.termination_type == ceres::CONVERGENCE;
    o.usable = sm.termination_type != ceres::FAILURE && std::isfinite(sm.final_cost);
    if (!o.usable && o.message.empty()) o.message = cache.error();
    return o;
  };
  const MultistartResult ms =
      RunMultistart(MultistartPoints(z, zlo, zhi, K), screen_it, max_it, solve);
  const LocalOutcome& best = ms.final_outcome;
  std::copy(best.x.begin(), best.x.end(), z.begin());
  current_start = ms.best;
  res.best_start = ms.best;
  res.polished = ms.polished;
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
    if (sr.outcome.usable &&
        sr.outcome.cost_final <= ms.starts[ms.best].outcome.cost_final * 1.01 + 1e-12)
      ++res.starts_at_best;
    res.starts.push_back(std::move(fr));
  }
  res.cost_initial = ms.starts[0].outcome.cost_initial;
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

  // Covariance at the solution (the cache is re-filled there, with Jacobians).
  std::vector<double> C(n * n, std::numeric_limits<double>::quiet_NaN());
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // pseudo-inverse: drop directions the logs do not see
    co.min_reciprocal_condition_number = 1e-14;
    co.num_threads = 1;
    ceres::Covariance cov(co);
    std::vector<const double*> blocks;
    for (std::size_t v = 0; v < n; ++v) blocks.push_back(&z[v]);
    res.covariance_ok = cov.Compute(blocks, &problem) && cov.GetCovarianceMatrix(blocks, C.data());
    if (!res.covariance_ok)
      res.warnings.push_back("the covariance could not be computed (ceres::Covariance failed)");
  }
  cache.PrepareForEvaluation(true, true);  // the exact solution point, with Jacobians
  cache.EnsureJacobians();

  res.residuals = fit.residual_count();
  res.dof = int(res.residuals) - int(n);
  res.residual_variance = res.dof > 0 ? 2.0 * res.cost_final / res.dof : 1.0;
  if (p.loss.kind != "squared" && res.dof > 0) {
    // A robust loss expects outliers: their linear cost would inflate s². Take the scale
    // of the bulk instead, s = 1.4826 MAD of the weighted residuals (the normal's σ).
    std::vector<double> a;
    for (const FitBlock& b : fit.blocks) {
      const std::vector<double>& y = cache.pred(b.log)[b.signal];
      const double off = b.offset_var >= 0 ? z[b.offset_var] * fit.vars[b.offset_var].scale : 0.0;
      for (std::size_t i = 0; i < b.rows.size(); ++i)
        a.push_back(std::abs(b.weight * (y[b.rows[i]] + off - b.measured[i])));
    }
    std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
    const double mad = 1.4826 * a[a.size() / 2];
    res.residual_variance = mad * mad * double(res.residuals) / res.dof;
  }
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
        DriveCovariance(fit, cache, z, Cz, loss.get(), threads, p.solver.fd_step);
    Cd = share.cov;
    drive_simulations = share.simulations;
  }
  const Eigen::MatrixXd Ct = res.residual_variance * Cz + Cd;

  // Scaled, weighted Jacobian (no loss) for the singular values and null directions.
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(int(n), int(n));
  for (const FitBlock& b : fit.blocks) {
    const PreparedLog& L = fit.logs[b.log];
    std::vector<int> cols;
    std::vector<const std::vector<double>*> d;
    for (std::size_t i = 0; i < L.model_vars.size(); ++i) {
      cols.push_back(L.model_vars[i]);
      d.push_back(&cache.dpred(b.log, int(i))[b.signal]);
    }
    Eigen::VectorXd row(cols.size() + (b.offset_var >= 0 ? 1 : 0));
    std::vector<int> all = cols;
    if (b.offset_var >= 0) all.push_back(b.offset_var);
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      for (std::size_t i = 0; i < cols.size(); ++i) row[i] = b.weight * (*d[i])[b.rows[r]];
      if (b.offset_var >= 0) row[cols.size()] = b.weight * fit.vars[b.offset_var].scale;
      for (std::size_t a = 0; a < all.size(); ++a)
        for (std::size_t c = 0; c < all.size(); ++c) JtJ(all[a], all[c]) += row[a] * row[c];
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJ);
  const Eigen::VectorXd lam = eig.eigenvalues().cwiseMax(0.0);
  for (int i = int(n) - 1; i >= 0; --i) res.singular_values.push_back(std::sqrt(lam[i]));
  const double smax = res.singular_values.empty() ? 0.0 : res.singular_values.front();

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
    r.value = z[v] * var.scale;
    r.lower = var.lower;
    r.upper = var.upper;
    const double tol = 1e-3 * (var.upper - var.lower);
    r.at_bound = r.value <= var.lower + tol || r.value >= var.upper - tol;
    r.sigma = var.scale * std::sqrt(std::max(0.0, Ct(int(v), int(v))));
    r.sigma_drive = var.scale * std::sqrt(std::max(0.0, Cd(int(v), int(v))));
    r.lo95 = r.value - t975 * r.sigma;
    r.hi95 = r.value + t975 * r.sigma;
    res.parameters.push_back(r);
  }
  res.correlation.assign(n, std::vector<double>(n, std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const double d = std::sqrt(Ct(int(a), int(a)) * Ct(int(b), int(b)));
      if (d > 0 && std::isfinite(d)) res.correlation[a][b] = Ct(int(a), int(b)) / d;
    }

  // Identifiability: null directions of J, then strong correlations.
  for (int i = 0; i < int(n); ++i) {
    const double s = std::sqrt(lam[i]);
    if (smax > 0 && s > 1e-6 * smax) continue;
    const Eigen::VectorXd dir = eig.eigenvectors().col(i);
    int a = 0;
    for (int k = 1; k < int(n); ++k)
      if (std::abs(dir[k]) > std::abs(dir[a])) a = k;
    int b = a == 0 ? (n > 1 ? 1 : 0) : 0;
    for (int k = 0; k < int(n); ++k)
      if (k != a && std::abs(dir[k]) > std::abs(dir[b])) b = k;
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

  // Blocks: traces and residual statistics.
  for (const FitBlock& b : fit.blocks) {
    FitBlockResult br;
    br.log = fit.logs[b.log].name;
    br.signal = p.fit[b.signal].signal;
    br.sigma = p.fit[b.signal].sigma;
    const double off = b.offset_var >= 0 ? res.parameters[b.offset_var].value : 0.0;
    const double off0 = b.offset_var >= 0 ? fit.vars[b.offset_var].initial : 0.0;
    double ss = 0, s0 = 0, s1 = 0;
    std::vector<double> e;
    for (std::size_t i = 0; i < b.rows.size(); ++i) {
      br.time.push_back(b.time[i]);
      br.measured.push_back(b.measured[i]);
      br.initial.push_back(initial_pred[b.log][b.signal][b.rows[i]] + off0);
      br.fitted.push_back(cache.pred(b.log)[b.signal][b.rows[i]] + off);
      e.push_back(br.measured.back() - br.fitted.back());
      ss += e.back() * e.back();
    }
    double mean = 0;
    for (double x : e) mean += x;
    mean /= double(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      s0 += (e[i] - mean) * (e[i] - mean);
      if (i + 1 < e.size() && b.rows[i + 1] == b.rows[i] + 1)
        s1 += (e[i] - mean) * (e[i + 1] - mean);
    }
    br.rms = std::sqrt(ss / double(e.size()));
    br.rho1 = s0 > 0 ? s1 / s0 : 0.0;
    if (br.rho1 > 0.5)
      res.warnings.push_back(br.log + ": " + br.signal + ": lag-1 residual autocorrelation " +
                             Fmt(br.rho1) + ": the residuals are not white noise (a model "
                             "error or unmodelled dynamics); the intervals are optimistic");
    res.blocks.push_back(std::move(br));
  }
  res.simulations = cache.simulations() + drive_simulations + check_sims;
  res.jacobian_evaluations = cache.jacobian_evaluations();
  res.sensitivity_runs = cache.sensitivity_runs() + check_sens;
  if (cache.sensitivity_failures() > 0)
    res.warnings.push_back(std::to_string(cache.sensitivity_failures()) +
                           " sensitivity run(s) failed; those Jacobians fell back to central "
                           "differences (" + cache.error() + ")");
  res.wall_time_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return res;
}

}  // namespace wedgeshift
