#pragma once
// What every solver adapter shares (internal to optim/): the problem in scaled coordinates
// y = x / scale, the count of evaluations against the budget, the best feasible point seen,
// central finite-difference gradients of f and of every g_j evaluated in one parallel batch
// (per-variable steps scaled to the bounds, one-sided at a bound or where one side fails).
#include <chrono>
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

  // Value at y (cached: the last few points are kept, solvers ask f and g separately).
  const PointValue& Value(const double* y);
  // Gradient of f (n) and Jacobian of g (m x n, row-major) at y, by central differences.
  // Returns false when the point or every stencil point of some variable failed.
  bool Gradients(const double* y, std::vector<double>* df, std::vector<double>* dg);
  // Many points at once (multi-start, global samples); recorded like the others.
  std::vector<PointValue> ValueMany(const std::vector<std::vector<double>>& ys);

  bool budget_left() const { return evaluations_ < budget_; }
  std::size_t evaluations() const { return evaluations_; }
  void set_budget(std::size_t b) { budget_ = b; }
  // An iteration ended at y (history row, progress line).
  void Iterate(const double* y, std::size_t iteration);
  void set_start(std::size_t s) { start_ = s; }

  void FillResult(OptimResult* r) const;
  bool feasible(const PointValue& v) const { return v.ok && v.MaxViolation() <= ctol_; }
  const std::vector<HistoryRow>& history() const { return history_; }
  double elapsed() const;

 private:
  void Record(const std::vector<double>& x, const PointValue& v);

  NlpProblem* p_;
  OptimOptions o_;
  ProgressFn progress_;
  std::size_t n_, m_;
  std::vector<double> scale_, lo_, hi_, ylo_, yhi_;
  double ctol_;
  std::size_t budget_;
  std::size_t evaluations_ = 0;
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
};

}  // namespace optim_internal
}  // namespace wedgeshift
