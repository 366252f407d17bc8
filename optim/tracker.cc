#include "optim/tracker.h"

#include <algorithm>
#include <cmath>
#include <time.h>

#include "core/common/parameter_path.h"

namespace wedgeshift {

double PointValue::MaxViolation() const {
  if (!ok) return std::numeric_limits<double>::infinity();
  double v = 0.0;
  for (double gj : g) v = std::max(v, gj);
  return v;
}

std::vector<PointGradient> NlpProblem::GradientMany(const std::vector<std::vector<double>>& xs) {
  std::vector<PointGradient> out(xs.size());
  for (PointGradient& g : out) g.reason = "the problem has no exact gradients";
  return out;
}

std::vector<double> NlpProblem::Repair(const std::vector<double>& x) const {
  const std::vector<double> lo = lower(), hi = upper();
  std::vector<double> y = x;
  for (std::size_t i = 0; i < y.size() && i < lo.size(); ++i)
    y[i] = std::isfinite(y[i]) ? std::min(hi[i], std::max(lo[i], y[i])) : 0.5 * (lo[i] + hi[i]);
  return y;
}

namespace optim_internal {

Tracker::Tracker(NlpProblem* p, const OptimOptions& o, const ProgressFn& progress)
    : p_(p), o_(o), progress_(progress), n_(p->num_variables()), m_(p->num_constraints()),
      scale_(p->scale()), lo_(p->lower()), hi_(p->upper()), ctol_(o.constraint_tol),
      budget_(o.max_evaluations), t0_(std::chrono::steady_clock::now()), cpu0_(std::clock()) {
  exact_ = o.gradients == "exact" && p->HasGradients();
  for (std::size_t i = 0; i < n_; ++i) {
    if (!(scale_[i] > 0)) scale_[i] = 1.0;
    ylo_.push_back(lo_[i] / scale_[i]);
    yhi_.push_back(hi_[i] / scale_[i]);
  }
}

std::vector<double> Tracker::ToY(const std::vector<double>& x) const {
  std::vector<double> y(n_);
  for (std::size_t i = 0; i < n_; ++i) y[i] = x[i] / scale_[i];
  return y;
}

std::vector<double> Tracker::ToX(const double* y) const {
  std::vector<double> x(n_);
  // Clamp: a solver may step a rounding error outside the bounds.
  for (std::size_t i = 0; i < n_; ++i) x[i] = std::min(hi_[i], std::max(lo_[i], y[i] * scale_[i]));
  return x;
}

double Tracker::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void Tracker::Record(const std::vector<double>& x, const PointValue& v) {
  ++evaluations_;
  Consider(x, v);
}

void Tracker::ConsiderForStage(const std::vector<double>& x, const PointValue& v) {
  // Feasible beats infeasible; among feasible the least f, among infeasible the least violation.
  const bool fe = feasible(v);
  bool better = !stage_.have;
  if (!better) {
    const bool fs = feasible(stage_.v);
    if (fe != fs) better = fe;
    else if (fe) better = v.f < stage_.v.f;
    else better = v.MaxViolation() < stage_.v.MaxViolation();
  }
  if (!better) return;
  stage_.have = true;
  stage_.x = x;
  stage_.v = v;
}

void Tracker::BeginStage() {
  stage_ = StageMark{};
  stage_.evaluations = evaluations_;
  stage_.exact_gradients = exact_gradients_;
  stage_.wall_s = elapsed();
  stage_.cpu_s = StageCpuNow();
}

double Tracker::StageCpuNow() const {
  if (!thread_cpu_) return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Tracker Tracker::Fork(const ProgressFn& progress) const {
  Tracker b(*this);
  b.progress_ = progress;
  b.thread_cpu_ = true;
  b.evaluations_ = b.exact_gradients_ = b.exact_ok_ = b.fd_gradients_ = b.fd_fallbacks_ = 0;
  b.fallback_reason_.clear();
  b.recent_.clear();
  b.history_.clear();
  b.stage_ = StageMark{};
  b.exact_only_ = false;
  b.last_gradient_reason_.clear();
  // The run's best so far (a basin's own best is its stage's): its history's best-feasible
  // column then reads as the sequential run's would.
  b.have_least_ = false;
  b.least_x_.clear();
  return b;
}

void Tracker::Absorb(const Tracker& b) {
  for (HistoryRow r : b.history_) {
    r.evaluations += evaluations_;
    r.exact_gradients += exact_gradients_;
    r.fd_fallbacks += fd_fallbacks_;
    if (have_best_ && !(r.best_feasible <= best_.f)) r.best_feasible = best_.f;
    history_.push_back(r);
  }
  evaluations_ += b.evaluations_;
  exact_gradients_ += b.exact_gradients_;
  exact_ok_ += b.exact_ok_;
  fd_gradients_ += b.fd_gradients_;
  fd_fallbacks_ += b.fd_fallbacks_;
  if (fallback_reason_.empty()) fallback_reason_ = b.fallback_reason_;
  exact_ = exact_ && b.exact_;  // the problem refused gradients in that basin
  const StageMark keep = stage_;  // Consider() also feeds this tracker's stage: not here
  if (b.have_best_) Consider(b.best_x_, b.best_);
  if (b.have_least_) Consider(b.least_x_, b.least_);
  stage_ = keep;
}

StageResult Tracker::EndStage(const std::string& name, std::size_t start,
                              const std::string& method, const std::string& status) const {
  StageResult s;
  s.name = name;
  s.start = start;
  s.method = method;
  s.status = status;
  s.evaluations = evaluations_ - stage_.evaluations;
  s.exact_gradients = exact_gradients_ - stage_.exact_gradients;
  s.wall_time_s = elapsed() - stage_.wall_s;
  s.cpu_time_s = StageCpuNow() - stage_.cpu_s;
  if (stage_.have) {
    s.x = stage_.x;
    s.value = stage_.v;
    s.feasible = feasible(stage_.v);
  }
  return s;
}

bool Tracker::best_feasible(std::vector<double>* x, PointValue* v) const {
  if (!have_best_) return false;
  *x = best_x_;
  *v = best_;
  return true;
}

void Tracker::Consider(const std::vector<double>& x, const PointValue& v) {
  ConsiderForStage(x, v);
  if (feasible(v)) {
    if (!have_best_ || v.f < best_.f) {
      have_best_ = true;
      best_x_ = x;
      best_ = v;
    }
    return;
  }
  const double viol = v.MaxViolation();
  if (!have_least_ || viol < least_.MaxViolation() ||
      (viol == least_.MaxViolation() && v.ok && v.f < least_.f)) {
    have_least_ = true;
    least_x_ = x;
    least_ = v;
  }
}

const PointValue* Tracker::Recent(const double* y) const {
  for (const auto& r : recent_)
    if (std::equal(r.first.begin(), r.first.end(), y)) return &r.second;
  return nullptr;
}

void Tracker::Remember(const double* y, const PointValue& v) {
  if (recent_.size() >= 8) recent_.erase(recent_.begin());
  recent_.emplace_back(std::vector<double>(y, y + n_), v);
}

const PointValue& Tracker::Value(const double* y) {
  if (const PointValue* r = Recent(y)) return *r;
  const std::vector<double> x = ToX(y);
  const PointValue v = p_->EvaluateMany({x}).front();
  Record(x, v);
  Remember(y, v);
  return recent_.back().second;
}

std::vector<PointValue> Tracker::ValueMany(const std::vector<std::vector<double>>& ys) {
  std::vector<std::vector<double>> xs;
  for (const auto& y : ys) xs.push_back(ToX(y.data()));
  std::vector<PointValue> vs = p_->EvaluateMany(xs);
  for (std::size_t k = 0; k < xs.size(); ++k) Record(xs[k], vs[k]);
  return vs;
}

bool Tracker::Gradients(const double* y, std::vector<double>* df, std::vector<double>* dg) {
  if (exact_only_) {
    // No differences here: where the metrics are not differentiable (or the sensitivity run
    // followed another event path) the caller stops and hands over.
    if (!exact_ || !p_->HasGradients()) {
      last_gradient_reason_ = "the problem has no exact gradients";
      return false;
    }
    const std::string first = fallback_reason_;  // the run's first reason stays the first
    fallback_reason_.clear();
    const int r = ExactGradients(y, df, dg);
    if (r <= 0) last_gradient_reason_ = r < 0 ? "the point failed" : fallback_reason_;
    if (!first.empty()) fallback_reason_ = first;
    return r == 1;
  }
  if (exact_) {
    const int r = ExactGradients(y, df, dg);
    if (r != 0) return r > 0;
    ++fd_fallbacks_;
    // A problem that found it cannot differentiate at all (optim/nlp.h) is not asked again.
    if (!p_->HasGradients()) exact_ = false;
  }
  return FiniteDifferences(y, df, dg);
}

int Tracker::ExactGradients(const double* y, std::vector<double>* df, std::vector<double>* dg) {
  // The plain evaluation is the point's value (what a plain re-simulation of the answer
  // reproduces bit for bit); the sensitivity run integrates with other steps, so near an event
  // that changes the path (two events swapping order) it can take the other branch: 1e-5 .. 1e-4
  // relative off on the 1->2 shift where both follow one path, 1.5 % where they do not.
  const PointValue v0 = Value(y);  // copy: Value() may evict it
  if (!v0.ok) return -1;           // no gradient at a failed point
  const std::vector<double> x = ToX(y);
  const PointGradient pg = p_->GradientMany({x}).front();
  ++exact_gradients_;  // one sensitivity run (per operating point), counted against the budget
  const auto fall_back = [&](const std::string& why) {
    if (fallback_reason_.empty()) fallback_reason_ = why.empty() ? "no exact gradient" : why;
    return 0;  // central differences at this point
  };
  if (!pg.exact || !pg.value.ok || pg.df.size() != n_ || pg.dg.size() != m_ * n_ ||
      pg.value.g.size() != m_)
    return fall_back(pg.reason);
  // A gradient of another path is not the gradient of this point's value.
  constexpr double kSamePath = 1e-3;  // relative on f, absolute on the scaled g_j
  bool same = std::abs(pg.value.f - v0.f) <= kSamePath * std::max(1.0, std::abs(v0.f));
  for (std::size_t j = 0; j < m_; ++j) same = same && std::abs(pg.value.g[j] - v0.g[j]) <= kSamePath;
  if (!same)
    return fall_back("the sensitivity run took another path than the plain run (objective " +
                     FormatRounded(pg.value.f) + " against " + FormatRounded(v0.f) + ")");
  // The solvers see y = x / scale: d/dy = d/dx * scale.
  df->assign(n_, 0.0);
  dg->assign(m_ * n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    (*df)[i] = pg.df[i] * scale_[i];
    for (std::size_t j = 0; j < m_; ++j) (*dg)[j * n_ + i] = pg.dg[j * n_ + i] * scale_[i];
  }
  ++exact_ok_;
  return 1;
}

bool Tracker::FiniteDifferences(const double* y, std::vector<double>* df,
                                std::vector<double>* dg) {
  const PointValue v0 = Value(y);  // copy: Value() may evict it below
  if (!v0.ok) return false;
  ++fd_gradients_;
  // Stencil: y ± h_i e_i, h_i a fraction of the variable's range; one-sided at a bound.
  std::vector<std::vector<double>> pts;
  std::vector<double> yp(n_), ym(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const double h = o_.fd_step * (yhi_[i] - ylo_[i]);
    yp[i] = std::min(yhi_[i], y[i] + h);
    ym[i] = std::max(ylo_[i], y[i] - h);
    std::vector<double> a(y, y + n_), b(y, y + n_);
    a[i] = yp[i];
    b[i] = ym[i];
    pts.push_back(a);
    pts.push_back(b);
  }
  const std::vector<PointValue> vs = ValueMany(pts);
  df->assign(n_, 0.0);
  dg->assign(m_ * n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    const PointValue& a = vs[2 * i];
    const PointValue& b = vs[2 * i + 1];
    // Central where both sides evaluated, else one-sided against the centre.
    const PointValue* hi = a.ok && yp[i] > y[i] ? &a : &v0;
    const PointValue* lo = b.ok && ym[i] < y[i] ? &b : &v0;
    const double yh = hi == &v0 ? y[i] : yp[i], yl = lo == &v0 ? y[i] : ym[i];
    if (!(yh > yl)) return false;
    (*df)[i] = (hi->f - lo->f) / (yh - yl);
    for (std::size_t j = 0; j < m_; ++j) (*dg)[j * n_ + i] = (hi->g[j] - lo->g[j]) / (yh - yl);
  }
  return true;
}

void Tracker::Iterate(const double* y, std::size_t iteration) {
  HistoryRow r;
  r.iteration = iteration;
  r.evaluations = evaluations_;
  r.exact_gradients = exact_gradients_;
  r.fd_fallbacks = fd_fallbacks_;
  r.start = start_;
  const PointValue* v = nullptr;
  for (const auto& rc : recent_)
    if (std::equal(rc.first.begin(), rc.first.end(), y)) v = &rc.second;
  r.objective = v && v->ok ? v->f : std::nan("");
  r.max_violation = v ? v->MaxViolation() : std::nan("");
  r.best_feasible = have_best_ ? best_.f : std::nan("");
  r.wall_time_s = elapsed();
  history_.push_back(r);
  if (progress_) progress_(r);
}

void Tracker::FillResult(OptimResult* r) const {
  r->evaluations = evaluations_;
  r->exact_gradients = exact_gradients_;
  r->fd_gradients = fd_gradients_;
  r->fd_fallbacks = fd_fallbacks_;
  r->fallback_reason = fallback_reason_;
  r->gradients = exact_ok_ > 0                                  ? "exact"
                 : exact_gradients_ + fd_gradients_ + fd_fallbacks_ > 0 ? "finite_difference"
                                                                        : "none";
  r->wall_time_s = elapsed();
  r->cpu_time_s = static_cast<double>(std::clock() - cpu0_) / CLOCKS_PER_SEC;
  r->history = history_;
  r->feasible = have_best_;
  if (have_best_) {
    r->x = best_x_;
    r->value = best_;
    r->infeasible_reason.clear();
    return;
  }
  if (!have_least_) return;
  r->x = least_x_;
  r->value = least_;
  if (!least_.ok) {
    r->infeasible_reason = "no point could be evaluated: " + least_.reason;
    return;
  }
  const std::vector<std::string> names = p_->constraint_names();
  std::string why;
  for (std::size_t j = 0; j < m_; ++j)
    if (least_.g[j] > ctol_)
      why += (why.empty() ? "" : "; ") + names[j] + " violated by " + FormatRounded(least_.g[j]);
  r->infeasible_reason = "no feasible point: at the least violation, " + why;
}

}  // namespace optim_internal
}  // namespace wedgeshift
