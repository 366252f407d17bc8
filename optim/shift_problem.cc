#include "optim/shift_problem.h"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "io/input_file.h"
#include "io/overrides.h"
#include "io/scenario_file.h"
#include "io/yaml_archive.h"
#include "core/common/config_check.h"
#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/parallel_for.h"
#include "core/sim/gradient.h"
#include "core/sim/model_factory.h"
#include "optim/launch_snapshot.h"
#include "optim/nlopt_solver.h"
#include "optim/solver.h"

namespace wedgeshift {

// ---- Problem file checks ----------------------------------------------------------------------

void FreeVariable::Validate(const std::string& where) const {
  if (!(lower < upper))
    throw InputError(FieldWhere(where, "upper") + ": " + FormatNumber(upper) +
                     " must be above lower (" + FormatNumber(lower) + ")");
  if (!std::isnan(initial) && !(initial >= lower && initial <= upper))
    throw InputError(FieldWhere(where, "initial") + ": " + FormatNumber(initial) +
                     " is outside [lower, upper] = " + RangeText(lower, upper, ""));
}

void MetricConstraint::Validate(const std::string& where) const {
  if (std::isnan(max) && std::isnan(min))
    throw InputError(FieldWhere(where, "max") + ": missing; a constraint needs max, min or both");
  if (!std::isnan(max) && !std::isnan(min) && !(min <= max))
    throw InputError(FieldWhere(where, "min") + ": " + FormatNumber(min) + " is above max (" +
                     FormatNumber(max) + ")");
}

void ProblemFile::Validate(const std::string& where) const {
  if (variables.empty())
    throw InputError(FieldWhere(where, "variables") + ": empty; name at least one free variable");
  if (objective.empty())
    throw InputError(FieldWhere(where, "objective") + ": empty; name at least one metric");
  for (std::size_t i = 0; i < variables.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (variables[i].parameter == variables[j].parameter)
        throw InputError(FieldWhere(where, IndexKey("variables", i) + ".parameter") + ": '" +
                         variables[i].parameter + "' is already variables[" + std::to_string(j) +
                         "]");
  for (std::size_t i = 0; i < operating_points.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (operating_points[i].name == operating_points[j].name)
        throw InputError(FieldWhere(where, IndexKey("operating_points", i) + ".name") + ": '" +
                         operating_points[i].name + "' is already operating_points[" +
                         std::to_string(j) + "]");
  // The algorithm too, here: the solver would blame a --solver flag that was never given.
  CheckSolverNameAt(FieldWhere(where, "solver.name"), solver.name);
  if (!solver.local.empty()) {
    const std::vector<std::string> names = NloptAlgorithmNames();
    if (std::find(names.begin(), names.end(), solver.local) == names.end())
      throw InputError(FieldWhere(where, "solver.local") + ": '" + solver.local +
                       "' is not an NLopt algorithm" + DidYouMean(solver.local, names) +
                       "; allowed: " + JoinList(names));
  }
}

namespace {

std::string BaseScenarioPath(const ProblemFile& pf, const std::string& file) {
  return (std::filesystem::path(file).parent_path() / pf.scenario).lexically_normal().string();
}

// Points of the problem: the operating points, or the scenario as is.
std::vector<OperatingPoint> PointsOf(const ProblemFile& pf) {
  if (!pf.operating_points.empty()) return pf.operating_points;
  return {OperatingPoint{"base", {}}};
}

const Metric* FindMetric(const std::vector<Metric>& ms, const std::string& key) {
  for (const Metric& m : ms)
    if (m.key == key) return &m;
  return nullptr;
}

std::string LimitText(const MetricConstraint& c) {
  std::string s;
  if (!std::isnan(c.min)) s += FormatNumber(c.min) + " <= ";
  s += c.metric;
  if (!std::isnan(c.max)) s += " <= " + FormatNumber(c.max);
  return s;
}

}  // namespace

ProblemFile LoadProblemFile(const std::string& path) {
  ProblemFile pf;
  LoadYamlFile(path, &pf);
  const std::string base = BaseScenarioPath(pf, path);
  if (const std::string why = InputFileProblem(base, "a scenario file", kMaxConfigFileBytes);
      !why.empty())
    throw InputError(path + ": scenario: '" + base + "': " + why + " (relative to " + path + ")");
  Scenario sc;
  const std::vector<OperatingPoint> pts = PointsOf(pf);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    Scenario s;
    try {
      LoadScenarioFile(base, &s, Overrides::Parse(pts[k].set));
    } catch (const InputError& e) {
      throw InputError(path + ": " +
                       (pf.operating_points.empty() ? std::string("scenario")
                                                    : IndexKey("operating_points", k) + ".set") +
                       ": " + e.what());
    }
    if (k == 0) sc = s;
  }
  for (std::size_t i = 0; i < pf.variables.size(); ++i) {
    const FreeVariable& v = pf.variables[i];
    const std::string key = path + ": " + IndexKey("variables", i);
    ParameterRef r;
    try {
      r = ResolveParameter(&sc, v.parameter);
    } catch (const InputError& e) {
      throw InputError(key + ".parameter: " + e.what());
    }
    if (v.lower < r.min || v.upper > r.max)
      throw InputError(key + (v.lower < r.min ? ".lower" : ".upper") + ": [" +
                       FormatNumber(v.lower) + ", " + FormatNumber(v.upper) +
                       "] leaves the range of " + v.parameter + ", " +
                       RangeText(r.min, r.max, r.unit));
    const double x0 = std::isnan(v.initial) ? r.GetInKeyUnits() : v.initial;
    if (!(x0 >= v.lower && x0 <= v.upper))
      throw InputError(key + ".lower: the scenario's value " + FormatNumber(x0) + " of " +
                       v.parameter + " is outside [lower, upper]; widen them or give initial");
  }
  return pf;
}

OptimOptions OptimOptionsOf(const SolverSection& s) {
  OptimOptions o;
  o.solver = s.name;
  o.max_evaluations = static_cast<std::size_t>(s.max_evaluations);
  o.samples = static_cast<std::size_t>(s.samples);
  o.auto_local = s.local;
  o.max_iterations = static_cast<std::size_t>(s.max_iterations);
  o.tol = s.tol;
  o.constraint_tol = s.constraint_tol;
  o.fd_step = s.fd_step;
  o.gradients = s.gradients;
  o.starts = static_cast<std::size_t>(s.starts);
  o.seed = static_cast<unsigned>(s.seed);
  return o;
}

void TuneAllocatorForManyRuns() {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TOP_PAD, 16 * 1024 * 1024);
}

// ---- ShiftProblem -----------------------------------------------------------------------------

struct ShiftProblem::Slot {
  std::vector<Scenario> scenarios;              // one per operating point
  std::vector<std::vector<ParameterRef>> refs;  // [point][variable], into `scenarios`
};

ShiftProblem::ShiftProblem(const ProblemFile& pf, const std::string& file, std::size_t jobs)
    : pf_(pf), file_(file) {
  const std::string base = BaseScenarioPath(pf, file);
  for (const OperatingPoint& p : PointsOf(pf)) {
    points_.emplace_back();
    LoadScenarioFile(base, &points_.back(), Overrides::Parse(p.set));
    point_names_.push_back(p.name);
  }
  Init(jobs);
}

ShiftProblem::ShiftProblem(const ProblemFile& pf, const std::string& file, const Scenario& base,
                           const std::string& base_name, std::size_t jobs)
    : pf_(pf), file_(file) {
  points_.push_back(base);
  point_names_.push_back(base_name);
  Init(jobs);
}

void ShiftProblem::Init(std::size_t jobs) {
  const ProblemFile& pf = pf_;
  for (const FreeVariable& v : pf.variables) {
    vars_.push_back(ResolveParameter(&points_[0], v.parameter));
    initial_.push_back(std::isnan(v.initial) ? vars_.back().GetInKeyUnits() : v.initial);
  }
  // Metric constraints per point, then the order of free knot times.
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (const MetricConstraint& c : pf.constraints)
      constraint_names_.push_back(LimitText(c) +
                                  (points_.size() > 1 ? " @ " + point_names_[k] : ""));
  for (std::size_t i = 0; i < vars_.size(); ++i) {
    const ParameterRef& r = vars_[i];
    if (!r.knot_time) continue;
    const std::string stem = r.path.substr(0, r.path.rfind('['));
    for (std::size_t k : {r.knot_index, r.knot_index + 1}) {
      if (k == 0 || k >= r.profile->time.size()) continue;  // pair (k-1, k)
      OrderPair op;
      op.ta = r.profile->time[k - 1];
      op.tb = r.profile->time[k];
      for (std::size_t j = 0; j < vars_.size(); ++j)
        if (vars_[j].knot_time && vars_[j].profile == r.profile) {
          if (vars_[j].knot_index == k - 1) op.a = static_cast<int>(j);
          if (vars_[j].knot_index == k) op.b = static_cast<int>(j);
        }
      op.name = stem + "[" + std::to_string(k - 1) + "] + " + FormatNumber(pf.solver.min_knot_gap) +
                " s <= " + stem + "[" + std::to_string(k) + "]";
      bool dup = false;
      for (const OrderPair& q : order_) dup = dup || q.name == op.name;
      if (!dup) order_.push_back(op);
    }
  }
  for (const OrderPair& op : order_) constraint_names_.push_back(op.name);
  for (const FreeVariable& v : pf.variables) changed_.push_back(SplitParameterPath(v.parameter));
  const auto add_metric = [&](const std::string& m) {
    for (const std::string& q : gradient_metrics_)
      if (q == m) return;
    gradient_metrics_.push_back(m);
  };
  for (const ObjectiveTerm& t : pf.objective) add_metric(t.metric);
  for (const MetricConstraint& c : pf.constraints) add_metric(c.metric);
  // A scenario kind without sensitivities (a driveline): no exact gradients from the start,
  // said once here rather than found by the first gradient request.
  const std::vector<std::string> with_sens = ModelKinds(/*with_sensitivities=*/true);
  if (std::find(with_sens.begin(), with_sens.end(), points_[0].kind) == with_sens.end()) {
    gradients_off_reason_ = "kind '" + points_[0].kind +
                            "' has no sensitivities (exact gradients: " + JoinList(with_sens) +
                            ")";
    gradients_off_ = true;
  }
  if (jobs < 1) jobs = 1;
  for (std::size_t t = 0; t < jobs; ++t) {
    auto s = std::make_unique<Slot>();
    s->scenarios = points_;
    for (Scenario& sc : s->scenarios) {
      s->refs.emplace_back();
      for (const FreeVariable& v : pf.variables)
        s->refs.back().push_back(ResolveParameter(&sc, v.parameter));
    }
    slots_.push_back(std::move(s));
  }
  slot_busy_.assign(slots_.size(), false);
}

void ShiftProblem::ShareLaunch() const {
  std::call_once(launch_once_, [this] { ShareLaunchOnce(); });
}

void ShiftProblem::ShareLaunchOnce() const {
  launch_not_shared_ = LaunchNotSharedReason(variable_names());
  if (!launch_not_shared_.empty()) return;
  // One run of each point's base scenario, saved at its shift command: the free variables
  // do not act before it, so their values there do not matter.
  for (std::size_t k = 0; k < points_.size() && launch_not_shared_.empty(); ++k) {
    const std::string at = points_.size() > 1 ? " at " + point_names_[k] : "";
    std::shared_ptr<const RunSnapshot> snap;
    SimulateOptions so;
    so.keep_rows = false;
    so.save_snapshot = &snap;
    try {
      Simulate(points_[k], so);
    } catch (const std::exception& e) {
      launch_not_shared_ = "the launch run" + at + " failed: " + e.what();
    }
    if (launch_not_shared_.empty() && !snap)
      launch_not_shared_ = "the run" + at + " has no point to share it at (no shift command "
                           "before t_end_s, a model or actuator that saves no run state, or "
                           "solver.restart_at_kinks = false)";
    launch_.push_back(std::move(snap));
  }
  if (!launch_not_shared_.empty()) launch_.clear();
}

void ShiftProblem::ShareLaunchWithGradients(const GradientRequest& req) {
  std::call_once(gradient_launch_once_, [&] {
    if (!launch_shared()) return;
    // One sensitivity run of each point's base, saved at its shift command: before it the
    // sensitivities to the (shift-phase) variables are zero whatever their values.
    std::vector<std::shared_ptr<const GradientSnapshot>> snaps;
    for (const Scenario& base : points_) {
      std::shared_ptr<const GradientSnapshot> snap;
      GradientRequest save = req;
      save.save_snapshot = &snap;
      try {
        ComputeGradient(base, save);
      } catch (const std::exception&) {
        return;  // full sensitivity runs (the point's own run reports any error)
      }
      if (!snap) return;
      snaps.push_back(std::move(snap));
    }
    gradient_launch_ = std::move(snaps);
    gradient_launch_ready_ = true;
  });
}

double ShiftProblem::launch_time_s() const {
  ShareLaunch();
  return launch_.empty() ? 0.0 : launch_[0]->time_s();
}

ShiftProblem::~ShiftProblem() = default;

std::vector<std::string> ShiftProblem::variable_names() const {
  std::vector<std::string> n;
  for (const FreeVariable& v : pf_.variables) n.push_back(v.parameter);
  return n;
}
std::vector<double> ShiftProblem::lower() const {
  std::vector<double> b;
  for (const FreeVariable& v : pf_.variables) b.push_back(v.lower);
  return b;
}
std::vector<double> ShiftProblem::upper() const {
  std::vector<double> b;
  for (const FreeVariable& v : pf_.variables) b.push_back(v.upper);
  return b;
}
std::vector<double> ShiftProblem::initial() const { return initial_; }
std::vector<double> ShiftProblem::scale() const {
  std::vector<double> s;
  for (const FreeVariable& v : pf_.variables) s.push_back(v.scale > 0 ? v.scale : v.upper - v.lower);
  return s;
}

std::vector<double> ShiftProblem::Repair(const std::vector<double>& x) const {
  // Alternating projections: each violated pair t_a + gap > t_b is moved to the nearest
  // point of its half-space (both ends by half the shortfall, or the free end by all of it
  // when the other knot is fixed), then the bounds are applied again; a few sweeps settle the
  // chains of a profile. What is left (bounds that leave no room) the solvers see as a
  // violated order constraint.
  std::vector<double> y = NlpProblem::Repair(x);
  const double gap = pf_.solver.min_knot_gap;
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool moved = false;
    for (const OrderPair& op : order_) {
      const double ta = op.a >= 0 ? y[op.a] : op.ta, tb = op.b >= 0 ? y[op.b] : op.tb;
      const double short_s = ta + gap - tb;
      if (!(short_s > 1e-12)) continue;
      moved = true;
      if (op.a >= 0 && op.b >= 0) {
        y[op.a] -= 0.5 * short_s;
        y[op.b] += 0.5 * short_s;
      } else if (op.a >= 0) {
        y[op.a] -= short_s;
      } else if (op.b >= 0) {
        y[op.b] += short_s;
      }
    }
    y = NlpProblem::Repair(y);
    if (!moved) break;
  }
  return y;
}

PointValue ShiftProblem::EvaluateIn(Slot* slot, const std::vector<double>& x) const {
  PointValue pv;
  const std::size_t nc = pf_.constraints.size();
  pv.g.assign(constraint_names_.size(), 0.0);
  // Knot order first: it needs no simulation and holds even where the simulation fails.
  for (std::size_t j = 0; j < order_.size(); ++j) {
    const OrderPair& op = order_[j];
    const double ta = op.a >= 0 ? x[op.a] : op.ta, tb = op.b >= 0 ? x[op.b] : op.tb;
    pv.g[points_.size() * nc + j] = (ta + pf_.solver.min_knot_gap - tb) / 0.01;  // per 10 ms
  }
  double f = 0.0;
  for (std::size_t k = 0; k < slot->scenarios.size(); ++k) {
    Scenario& sc = slot->scenarios[k];
    const std::string at = points_.size() > 1 ? " at " + point_names_[k] : "";
    SimulateOutcome out;
    try {
      for (std::size_t i = 0; i < x.size(); ++i) slot->refs[k][i].SetInKeyUnits(x[i]);
      // A set is checked like a loaded file (issue 11 §4), along the free parameters' paths.
      CheckConfigAlong(&sc, "point", changed_);
      // Metrics only: the rows are not kept (the metrics are accumulated row by row and do not
      // depend on it, core/sim/simulate.h).
      SimulateOptions so;
      so.keep_rows = false;
      // From the shared launch (optim/launch_snapshot.h): bit-identical to the full run.
      if (!launch_.empty()) so.resume = launch_[k].get();
      out = Simulate(sc, so);
    } catch (const InputError& e) {
      pv.reason = std::string("rejected") + at + ": " + e.what();
      return pv;
    } catch (const std::exception& e) {
      pv.reason = std::string("simulation error") + at + ": " + e.what();
      return pv;
    }
    if (!out.ok()) {
      pv.reason = "simulation failed" + at + ": " + out.error;
      return pv;
    }
    const std::vector<Metric>& ms = out.result.metrics;
    const auto get = [&](const std::string& key, double* v) {
      const Metric* m = FindMetric(ms, key);
      if (m != nullptr) {
        *v = m->value;
        return true;
      }
      const Metric* done = FindMetric(ms, "shift.completed");
      pv.reason = done != nullptr && done->value == 0.0
                      ? "the shift did not complete" + at + " (no lock within time_limit_s), so " +
                            key + " is undefined"
                      : "metric " + key + " absent" + at;
      return false;
    };
    for (const ObjectiveTerm& t : pf_.objective) {
      double v = 0.0;
      if (!get(t.metric, &v)) return pv;
      f += t.weight * v / t.reference;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const MetricConstraint& mc = pf_.constraints[c];
      double v = 0.0;
      if (!get(mc.metric, &v)) return pv;
      double g = -HUGE_VAL;
      if (!std::isnan(mc.max)) {
        const double s = mc.scale > 0 ? mc.scale : (mc.max != 0 ? std::abs(mc.max) : 1.0);
        g = std::max(g, (v - mc.max) / s);
      }
      if (!std::isnan(mc.min)) {
        const double s = mc.scale > 0 ? mc.scale : (mc.min != 0 ? std::abs(mc.min) : 1.0);
        g = std::max(g, (mc.min - v) / s);
      }
      pv.g[k * nc + c] = g;
    }
    if (!std::isfinite(f)) {
      pv.reason = "objective is not finite" + at;
      return pv;
    }
  }
  pv.ok = true;
  pv.f = f;
  return pv;
}

void ShiftProblem::ForEachOnSlots(std::size_t count,
                                  const std::function<void(Slot*, std::size_t)>& f) const {
  // Items 0..count-1 on one worker per leased slot (each slot owns its scenario copies), the
  // calling thread being the first. Several callers at once (auto's basins polished in
  // parallel, concurrency()) each lease the slots free when they come, at least one (waiting
  // for it), at most one per item: a slot is never used by two threads at once. Which slot
  // runs a point does not change its value (every free variable is set before each run).
  if (count == 0) return;
  std::vector<std::size_t> leased;
  {
    std::unique_lock<std::mutex> lock(slots_mutex_);
    slots_free_cv_.wait(lock, [&] {
      for (bool busy : slot_busy_)
        if (!busy) return true;
      return false;
    });
    for (std::size_t s = 0; s < slots_.size() && leased.size() < count; ++s)
      if (!slot_busy_[s]) {
        slot_busy_[s] = true;
        leased.push_back(s);
      }
  }
  const auto release = [&] {
    {
      std::lock_guard<std::mutex> lock(slots_mutex_);
      for (std::size_t s : leased) slot_busy_[s] = false;
    }
    slots_free_cv_.notify_all();
  };
  try {
    ParallelFor(count, leased.size(), [&](std::size_t w, std::size_t worker) {
      f(slots_[leased[worker]].get(), w);
    });
  } catch (...) {
    release();
    throw;
  }
  release();
}

std::string ShiftProblem::CacheKey(const std::vector<double>& x) const {
  std::string k;
  char buf[24];
  for (double v : x) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(b));
    k += (k.empty() ? "" : ":") + std::string(buf);
  }
  return k;
}

std::vector<PointValue> ShiftProblem::EvaluateMany(const std::vector<std::vector<double>>& xs) {
  std::vector<PointValue> out(xs.size());
  std::vector<std::size_t> todo;
  std::vector<std::string> keys(xs.size());
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      keys[i] = CacheKey(xs[i]);
      const auto it = cache_.find(keys[i]);
      if (it != cache_.end()) {
        out[i] = it->second;
        ++cache_hits_;
      } else {
        bool dup = false;  // the same point twice in one batch: simulate it once
        for (std::size_t j : todo) dup = dup || keys[j] == keys[i];
        if (!dup) todo.push_back(i);
      }
    }
  }
  if (!todo.empty()) ShareLaunch();  // before the slots' threads read it
  ForEachOnSlots(todo.size(), [&](Slot* slot, std::size_t w) {
    out[todo[w]] = EvaluateIn(slot, xs[todo[w]]);
  });
  std::lock_guard<std::mutex> lock(cache_mutex_);
  std::vector<std::pair<std::string, PointValue>> rows;
  for (std::size_t i : todo) {
    cache_[keys[i]] = out[i];
    if (cache_file_) rows.emplace_back(keys[i], out[i]);
  }
  if (cache_file_ && !rows.empty()) {
    // A write error is fatal. The solvers swallow exceptions from their callbacks (NLopt turns
    // them into a FAILURE status), so the first message is also kept for the caller to raise
    // (cache_error()), and nothing more is appended after it.
    if (!cache_error_.empty()) throw InputError(cache_error_);
    try {
      cache_file_->Append(rows);
    } catch (const InputError& e) {
      cache_error_ = e.what();
      throw;
    }
  }
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (out[i].g.empty() && !out[i].ok) out[i] = cache_[keys[i]];  // duplicates in the batch
  return out;
}

// ---- Exact gradients --------------------------------------------------------------------------

std::string ShiftProblem::gradients_off_reason() const {
  std::lock_guard<std::mutex> lock(gradients_mutex_);
  return gradients_off_reason_;
}

PointGradient ShiftProblem::GradientIn(Slot* slot, const std::vector<double>& x) {
  PointGradient pg;
  PointValue& pv = pg.value;
  const std::size_t n = x.size(), nc = pf_.constraints.size(), m = constraint_names_.size();
  pv.g.assign(m, 0.0);
  pg.df.assign(n, 0.0);
  pg.dg.assign(m * n, 0.0);
  pg.rows_exact.assign(1 + m, true);
  const auto not_exact = [&](const std::string& why) {
    pg.exact = false;
    pg.reason = why;
    return pg;
  };
  if (gradients_off_) return not_exact(gradients_off_reason());
  // Knot order: linear, g = (t_a + gap - t_b) / 0.01 as in EvaluateIn.
  for (std::size_t j = 0; j < order_.size(); ++j) {
    const OrderPair& op = order_[j];
    const std::size_t row = points_.size() * nc + j;
    const double ta = op.a >= 0 ? x[op.a] : op.ta, tb = op.b >= 0 ? x[op.b] : op.tb;
    pv.g[row] = (ta + pf_.solver.min_knot_gap - tb) / 0.01;
    if (op.a >= 0) pg.dg[row * n + op.a] += 1.0 / 0.01;
    if (op.b >= 0) pg.dg[row * n + op.b] -= 1.0 / 0.01;
  }
  GradientRequest req;
  for (const FreeVariable& v : pf_.variables) req.wrt.push_back(v.parameter);
  req.metrics = gradient_metrics_;
  ShareLaunchWithGradients(req);
  double f = 0.0;
  for (std::size_t k = 0; k < slot->scenarios.size(); ++k) {
    Scenario& sc = slot->scenarios[k];
    const std::string at = points_.size() > 1 ? " at " + point_names_[k] : "";
    GradientResult gr;
    try {
      for (std::size_t i = 0; i < n; ++i) slot->refs[k][i].SetInKeyUnits(x[i]);
      CheckConfigAlong(&sc, "point", changed_);
    } catch (const std::exception& e) {
      pv.reason = std::string("rejected") + at + ": " + e.what();
      return not_exact(pv.reason);  // the plain evaluation says so again, with the same reason
    }
    try {
      // From the shared launch when there is one: bit-identical to the full sensitivity run.
      GradientRequest from = req;
      if (gradient_launch_ready_) from.resume = gradient_launch_[k].get();
      gr = ComputeGradient(sc, from);
    } catch (const InputError& e) {
      // The request itself (a metric, parameter or scenario kind the gradient code does not
      // take): no point will do better, so exact gradients end here for this problem.
      std::lock_guard<std::mutex> lock(gradients_mutex_);
      if (!gradients_off_) gradients_off_reason_ = std::string("exact gradients unavailable: ") + e.what();
      gradients_off_ = true;
      return not_exact(gradients_off_reason_);
    } catch (const std::exception& e) {
      return not_exact(std::string("sensitivity run failed") + at + ": " + e.what());
    }
    const auto find = [&](const std::string& name) -> const MetricGradient* {
      for (const MetricGradient& mg : gr.metrics)
        if (mg.name == name) return &mg;
      return nullptr;
    };
    // Every metric first: a value that is missing or not finite leaves the point to the plain
    // evaluation (its reason, e.g. the shift did not complete); one not differentiable here
    // leaves the gradient to differences (its rows are marked), the value stays.
    std::string not_diff;
    for (const std::string& name : gradient_metrics_) {
      const MetricGradient* mg = find(name);
      if (mg == nullptr || !std::isfinite(mg->value))
        return not_exact("metric " + name + " has no value in the sensitivity run" + at);
      if (!mg->differentiable || mg->gradient.size() != n)
        not_diff += (not_diff.empty() ? "" : "; ") + name + " is not differentiable" + at +
                    (mg->note.empty() ? "" : " (" + mg->note + ")");
    }
    const auto diff = [&](const MetricGradient& mg) {
      return mg.differentiable && mg.gradient.size() == n;
    };
    for (const ObjectiveTerm& t : pf_.objective) {
      const MetricGradient& mg = *find(t.metric);
      f += t.weight * mg.value / t.reference;
      if (!diff(mg)) {
        pg.rows_exact[0] = false;
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) pg.df[i] += t.weight * mg.gradient[i] / t.reference;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const MetricConstraint& mc = pf_.constraints[c];
      const MetricGradient& mg = *find(mc.metric);
      const std::size_t row = k * nc + c;
      // g = max((v - max) / s_max, (min - v) / s_min): the gradient of the larger branch.
      double g = -HUGE_VAL, sign = 0.0, s_active = 1.0;
      if (!std::isnan(mc.max)) {
        const double s = mc.scale > 0 ? mc.scale : (mc.max != 0 ? std::abs(mc.max) : 1.0);
        g = (mg.value - mc.max) / s;
        sign = 1.0;
        s_active = s;
      }
      if (!std::isnan(mc.min)) {
        const double s = mc.scale > 0 ? mc.scale : (mc.min != 0 ? std::abs(mc.min) : 1.0);
        if ((mc.min - mg.value) / s > g) {
          g = (mc.min - mg.value) / s;
          sign = -1.0;
          s_active = s;
        }
      }
      pv.g[row] = g;
      if (!diff(mg)) {
        pg.rows_exact[1 + row] = false;
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) pg.dg[row * n + i] = sign * mg.gradient[i] / s_active;
    }
    if (!not_diff.empty())  // keep going: the value of every operating point is still wanted
      pg.reason += (pg.reason.empty() ? "" : "; ") + not_diff;
    if (!std::isfinite(f)) return not_exact("objective is not finite" + at);
  }
  pv.ok = true;
  pv.f = f;
  if (pg.reason.empty()) pg.exact = true;
  return pg;
}

std::vector<PointGradient> ShiftProblem::GradientMany(const std::vector<std::vector<double>>& xs) {
  // One point per slot at a time, as EvaluateMany (each slot owns its scenario copies).
  std::vector<PointGradient> out(xs.size());
  ForEachOnSlots(xs.size(), [&](Slot* slot, std::size_t w) { out[w] = GradientIn(slot, xs[w]); });
  return out;
}

std::string ShiftProblem::Fingerprint() const {
  std::string s = ToYaml(pf_);
  for (const Scenario& sc : points_) s += ToYaml(sc);
  return Fnv1aHex(s);
}

std::size_t ShiftProblem::UseCacheFile(const std::string& path, const std::string& seed_path) {
  cache_file_ = std::make_unique<EvaluationCache>(path, Fingerprint(), constraint_names_.size(),
                                                  seed_path);
  std::lock_guard<std::mutex> lock(cache_mutex_);
  for (const auto& [key, v] : cache_file_->loaded()) cache_[key] = v;
  return cache_file_->loaded().size();
}

void ShiftProblem::PublishCache(const std::string& dst) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);  // no append meanwhile
  if (!cache_file_) throw InputError(dst + ": the problem has no evaluation cache to publish");
  cache_file_->Publish(dst);
}

void ShiftProblem::CheckMetricNames() {
  // Run the initial point (not counted: it is cached for the solver).
  Slot* slot = slots_[0].get();
  for (std::size_t k = 0; k < points_.size(); ++k) {
    Scenario& sc = slot->scenarios[k];
    for (std::size_t i = 0; i < vars_.size(); ++i) slot->refs[k][i].SetInKeyUnits(initial_[i]);
    CheckConfig(&sc, file_ + ": initial point");
    const SimulateOutcome out = Simulate(sc);
    if (!out.ok()) return;  // the solver will report it as an infeasible start
    std::vector<std::string> names;
    for (const Metric& m : out.result.metrics) names.push_back(m.key);
    // Present only when the shift locked / released / rose: not typos.
    for (const char* c : {"shift.shift_time_s", "shift.offgoing_release_s",
                          "shift.end_phase.rise_time_90_s"})
      names.push_back(c);
    const auto check = [&](const std::string& metric, const std::string& key) {
      for (const std::string& n : names)
        if (n == metric) return;
      throw InputError(file_ + ": " + key + ": '" + metric + "' is not a metric of " +
                       sc.name + DidYouMean(metric, names) +
                       " (metrics.json of `wedgeshift simulate` lists them, dots for nesting)");
    };
    for (std::size_t i = 0; i < pf_.objective.size(); ++i)
      check(pf_.objective[i].metric, IndexKey("objective", i) + ".metric");
    for (std::size_t i = 0; i < pf_.constraints.size(); ++i)
      check(pf_.constraints[i].metric, IndexKey("constraints", i) + ".metric");
  }
}

Scenario ShiftProblem::ScenarioAt(const std::vector<double>& x, std::size_t k) const {
  Scenario sc = points_[k];
  for (std::size_t i = 0; i < x.size(); ++i)
    ResolveParameter(&sc, pf_.variables[i].parameter).SetInKeyUnits(x[i]);
  return sc;
}

ShiftProblem::Detail ShiftProblem::DetailAt(const std::vector<double>& x, std::size_t k) const {
  Detail d;
  try {
    d.scenario = ScenarioAt(x, k);
    CheckConfig(&d.scenario, "point");
    d.outcome = Simulate(d.scenario);
    d.metrics = d.outcome.result.metrics;
    d.error = d.outcome.error;
  } catch (const std::exception& e) {
    d.error = e.what();
  }
  return d;
}

}  // namespace wedgeshift
