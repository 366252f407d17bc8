#pragma once
// What every solver adapter shares (internal to optim/): the problem in scaled coordinates
// y = x / scale, the count of evaluations against the budget, the best feasible point seen,
// the gradients of f and of every g_j: exact from the problem's GradientMany where it has them
// and the option asks for them (df/dy = df/dx * scale), else central finite differences
// evaluated in one parallel batch (per-variable steps scaled to the bounds, one-sided at a
// bound or where one side fails), also for each point the problem cannot differentiate.
//
// Budget accounting (max_evaluations per start): each plain evaluation counts one, each
// exact-gradient point counts one (it is one sensitivity run per operating point instead of
// the 2n runs of a central-difference stencil; it runs longer than a plain evaluation, which
// the wall and CPU times show), a fallback counts its exact attempt plus its 2n stencil points.
#include <chrono>
#include <ctime>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "optim/nlp.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace optim_internal {

class Tracker {
 public:
  Tracker(NlpProblem* p, const OptimOptions& o, const ProgressFn& progress);

  std::size_t n() const { return n_; }
  std::size_t m() const { return m_; }
  const std::vector<double>& ylo() const { return ylo_; }
  const std::vector<double>& yhi() const { return yhi_; }
  std::vector<double> ToY(const std::vector<double>& x) const;
  std::vector<double> ToX(const double* y) const;
  std::vector<double> Repair(const std::vector<double>& x) const { return p_->Repair(x); }
  const std::vector<double>& xlo() const { return lo_; }
  const std::vector<double>& xhi() const { return hi_; }

  // Value at y (cached: the last few points are kept, solvers ask f and g separately).
  const PointValue& Value(const double* y);
  // Gradient of f (n) and Jacobian of g (m x n, row-major) at y, in y: exact or by central
  // differences (see above). Returns false when the point or every stencil point of some
  // variable failed. The point's value is always its plain evaluation; an exact gradient whose
  // run disagrees with it (another event path) falls back to differences.
  bool Gradients(const double* y, std::vector<double>* df, std::vector<double>* dg);
  bool exact() const { return exact_; }
  // Exact gradients only (auto's Ipopt stage): a point the problem cannot differentiate, or
  // whose sensitivity run took another path, makes Gradients() return false (the solver stops
  // there and hands over) instead of differencing it; the reason in last_gradient_reason().
  void set_exact_only(bool on) {
    exact_only_ = on;
    last_gradient_reason_.clear();
  }
  const std::string& last_gradient_reason() const { return last_gradient_reason_; }
  // y was evaluated recently (Value(y) costs nothing).
  bool Known(const double* y) const { return Recent(y) != nullptr; }
  // Many points at once (multi-start, global samples); recorded like the others.
  std::vector<PointValue> ValueMany(const std::vector<std::vector<double>>& ys);

  bool budget_left() const { return evaluations_ + exact_gradients_ < budget_; }
  std::size_t evaluations() const { return evaluations_; }
  std::size_t exact_gradient_count() const { return exact_gradients_; }
  std::size_t fd_fallback_count() const { return fd_fallbacks_; }
  const ProgressFn& progress() const { return progress_; }
  // NlpProblem::concurrency(): callers the problem takes at once.
  std::size_t concurrency() const { return p_->concurrency(); }
  // What the budget counts (see above).
  std::size_t spent() const { return evaluations_ + exact_gradients_; }
  void set_budget(std::size_t b) { budget_ = b; }
  // An iteration ended at y (history row, progress line).
  void Iterate(const double* y, std::size_t iteration);
  void set_start(std::size_t s) { start_ = s; }

  // auto's basins polished in parallel: a tracker for one basin, on the same problem and
  // clock, with its own counts, budget (spent() starts at 0), recent points, stage and
  // history, knowing the run's best feasible point so far; its stage CPU times are its
  // thread's (CLOCK_THREAD_CPUTIME_ID: the basins' threads overlap). `progress` receives its
  // history rows (counts its own).
  Tracker Fork(const ProgressFn& progress) const;
  // A forked tracker's counts, history and best points taken into this one, as if its
  // evaluations had been made here after this one's: history rows renumbered onto this
  // tracker's running counts and best. Absorbing the basins in basin order gives the
  // sequential run's result and history whatever the thread count.
  void Absorb(const Tracker& basin);
  void FillResult(OptimResult* r) const;
  // Stages (OptimResult::stages): the points evaluated between BeginStage and EndStage, their
  // best, cost and time.
  void BeginStage();
  StageResult EndStage(const std::string& name, std::size_t start, const std::string& method,
                       const std::string& status) const;
  // The current stage's best point so far (false: it evaluated none), in x.
  bool stage_best(std::vector<double>* x, PointValue* v) const {
    if (!stage_.have) return false;
    *x = stage_.x;
    *v = stage_.v;
    return true;
  }
  // The best feasible point so far (false: none), in x.
  bool best_feasible(std::vector<double>* x, PointValue* v) const;
  bool feasible(const PointValue& v) const { return v.ok && v.MaxViolation() <= ctol_; }
  const std::vector<HistoryRow>& history() const { return history_; }
  double elapsed() const;

 private:
  void Record(const std::vector<double>& x, const PointValue& v);
  // Best feasible / least violation bookkeeping of Record(), without counting.
  void Consider(const std::vector<double>& x, const PointValue& v);
  const PointValue* Recent(const double* y) const;
  void Remember(const double* y, const PointValue& v);
  // 1: done; 0: fall back to differences; -1: the point failed.
  int ExactGradients(const double* y, std::vector<double>* df, std::vector<double>* dg);
  bool FiniteDifferences(const double* y, std::vector<double>* df, std::vector<double>* dg);

  // The stage's best (Consider() keeps it as the run's).
  void ConsiderForStage(const std::vector<double>& x, const PointValue& v);

  NlpProblem* p_;
  OptimOptions o_;
  bool exact_only_ = false;
  std::string last_gradient_reason_;
  struct StageMark {
    std::size_t evaluations = 0, exact_gradients = 0;
    double wall_s = 0.0;
    double cpu_s = 0.0;
    bool have = false;
    std::vector<double> x;
    PointValue v;
  } stage_;
  ProgressFn progress_;
  std::size_t n_, m_;
  std::vector<double> scale_, lo_, hi_, ylo_, yhi_;
  double ctol_;
  std::size_t budget_;
  std::size_t evaluations_ = 0;
  bool exact_ = false;                 // exact gradients in use
  std::size_t exact_gradients_ = 0;    // GradientMany points
  std::size_t exact_ok_ = 0;           // of them exact
  std::size_t fd_gradients_ = 0;       // central-difference gradients (fallbacks included)
  std::size_t fd_fallbacks_ = 0;
  std::string fallback_reason_;        // the first
  std::size_t start_ = 0;
  std::vector<std::pair<std::vector<double>, PointValue>> recent_;  // last points (y)
  bool have_best_ = false;
  std::vector<double> best_x_;
  PointValue best_;
  bool have_least_ = false;        // least-violation point, when nothing is feasible
  std::vector<double> least_x_;
  PointValue least_;
  std::vector<HistoryRow> history_;
  std::chrono::steady_clock::time_point t0_;
  std::clock_t cpu0_;
  bool thread_cpu_ = false;  // stage CPU: this thread's (a forked tracker), else the process's
  double StageCpuNow() const;
};

}  // namespace optim_internal
}  // namespace wedgeshift
