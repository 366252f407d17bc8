#include "design/design_engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>


#include "core/common/error.h"
#include "core/common/batch_runner.h"
#include "core/common/parallel_for.h"
#include "core/common/parameter_path.h"
#include "core/common/pareto.h"
#include "design/design_store.h"
#include "optim/nlopt_solver.h"
#include "core/common/sampler_registry.h"

namespace wedgeshift {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFailedViolation = 1e3;
constexpr double kFailedObjective = 1e6;  // what a solver sees for a design that failed

std::size_t MetricIndex(const std::string& name) {
  const auto& m = DesignMetricNames();
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i] == name) return i;
  return m.size();
}

}  // namespace

DesignSettings DesignSettings::From(const DesignProblemFile& pf) {
  DesignSettings s;
  s.objective = pf.objective;
  s.margin_min = pf.constraints.self_locking_margin_min;
  s.peak_current = pf.constraints.peak_current;
  s.reaction_held = pf.constraints.reaction_held;
  s.constraint_tol = pf.solver.constraint_tol;
  s.penalty = pf.solver.penalty;
  s.global = pf.solver.global;
  s.local = pf.solver.local;
  s.sampler = pf.solver.sampler;
  s.sampler_seed = static_cast<std::uint64_t>(pf.solver.sampler_seed);
  s.global_evaluations = static_cast<std::size_t>(pf.solver.global_evaluations);
  s.local_evaluations = static_cast<std::size_t>(pf.solver.local_evaluations);
  s.pareto = pf.pareto;
  return s;
}

double DesignRecord::MaxViolation() const {
  if (!ok) return std::numeric_limits<double>::infinity();
  double v = 0;
  for (double x : g) v = std::max(v, x);
  return v;
}

double DesignRecord::Metric(const std::string& name) const {
  const std::size_t i = MetricIndex(name);
  return i < metrics.size() ? metrics[i] : kNaN;
}

DesignEvaluator::DesignEvaluator(const DesignModel* model, const DesignSettings& settings,
                                 DesignStore* store, std::size_t jobs)
    : model_(model), s_(settings), store_(store), jobs_(std::max<std::size_t>(1, jobs)),
      vars_(model->variables()) {
  if (store_ == nullptr) return;
  for (auto& [key, rec] : store_->All()) {
    // The stored seq, not the position in the store: a run killed inside a batch on several
    // threads may have stored a later design of the batch before an earlier one, and the
    // resumed batch gives the missing one its own seq (EvaluateBatch).
    auto r = std::make_unique<DesignRecord>(rec);
    Finish(r.get());
    order_.push_back(r.get());
    stored_.insert(key);
    unasked_.insert(r.get());
    records_[key] = std::move(r);
  }
}

DesignEvaluator::~DesignEvaluator() = default;

void DesignEvaluator::set_progress(DesignProgressFn f, std::string stage) {
  progress_ = std::move(f);
  stage_ = std::move(stage);
}

std::vector<double> DesignEvaluator::Round(const std::vector<double>& x) const {
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    double v = std::clamp(x[i], vars_[i].lower, vars_[i].upper);
    if (vars_[i].integer) v = std::round(v);
    r[i] = v;
  }
  return r;
}

std::string DesignEvaluator::Key(const std::vector<double>& x) const {
  std::string k;
  char buf[20];
  for (double v : x) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(bits));
    k += buf;
  }
  return k;
}

std::vector<std::vector<double>> DesignEvaluator::WarmStarts(
    const std::vector<double>& x, const std::vector<const DesignRecord*>* from) const {
  // Per task: the calibration of the nearest evaluated design whose calibration of that task
  // ran (distance in coordinates normalised by the bounds; ties: the earlier design).
  const std::size_t nt = model_->task_names().size();
  std::vector<std::vector<double>> warm(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    double best = std::numeric_limits<double>::infinity();
    for (const DesignRecord* r : from != nullptr ? *from : Asked()) {
      if (t >= r->tasks.size() || !r->tasks[t].ok || r->tasks[t].calibration.empty()) continue;
      double d = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double u = (x[i] - r->x[i]) / (vars_[i].upper - vars_[i].lower);
        d += u * u;
      }
      if (d < best) {
        best = d;
        warm[t] = r->tasks[t].calibration;
      }
    }
    if (warm[t].empty()) warm[t] = model_->initial_calibration(t);
  }
  return warm;
}

void DesignEvaluator::Finish(DesignRecord* r) const {
  const std::vector<std::string> tn = model_->task_names();
  double time = 0, energy = 0, cal = 0;
  r->ok = r->tasks.size() == tn.size();
  for (const TaskOutcome& t : r->tasks) {
    r->ok = r->ok && t.ok;
    time += t.shift_time_s;
    energy += t.electrical_energy_J;
    cal += t.calibration_objective;
  }
  const double m = r->statics.self_locking_margin_rel;
  if (r->ok) r->metrics = {time, energy, cal, -m, m};
  else r->metrics = {kNaN, kNaN, kNaN, -m, m};
  r->constraint_names.clear();
  r->g.clear();
  r->constraint_names.push_back("self-locking margin >= " + FormatNumber(s_.margin_min));
  r->g.push_back((s_.margin_min - m) / std::max(std::fabs(s_.margin_min), 0.05));
  for (std::size_t t = 0; t < r->tasks.size(); ++t) {
    const TaskOutcome& o = r->tasks[t];
    r->constraint_names.push_back(tn[t] + ": calibration constraints in every case");
    r->g.push_back(o.ok ? o.calibration_violation : kFailedViolation);
    if (s_.peak_current) {
      r->constraint_names.push_back(tn[t] + ": peak current <= I_max");
      r->g.push_back(o.ok ? (o.peak_current_A - o.current_limit_A) / o.current_limit_A
                          : kFailedViolation);
    }
    if (s_.reaction_held) {
      r->constraint_names.push_back(tn[t] + ": new gear held on its rule slope");
      r->g.push_back(o.ok ? o.hold_violation : kFailedViolation);
    }
  }
}

const DesignRecord& DesignEvaluator::Evaluate(const std::vector<double>& x_in) {
  const std::vector<double> x = Round(x_in);
  const std::string key = Key(x);
  auto it = records_.find(key);
  if (it != records_.end()) {
    if (stored_.erase(key) > 0) ++from_store_;
    unasked_.erase(it->second.get());
    return *it->second;
  }
  DesignJob job{x, WarmStarts(x)};
  const std::size_t nt = job.warm.size();
  auto r = std::make_unique<DesignRecord>(RunDesignJob(*model_, job, jobs_));
  r->seq = order_.size();
  Finish(r.get());
  task_runs_ += nt;
  if (store_ != nullptr) store_->Put(key, *r);
  ++evaluated_;
  const DesignRecord* out = r.get();
  order_.push_back(out);
  records_[key] = std::move(r);
  if (progress_) progress_(order_.size(), from_store_, stage_);
  return *out;
}

DesignRecord RunDesignJob(const DesignModel& model, const DesignJob& job, std::size_t threads) {
  DesignRecord r;
  r.x = job.x;
  const std::size_t nt = job.warm.size();
  r.tasks.resize(nt);
  // Every task (shift) on the worker threads; each is a pure function of (x, warm).
  ParallelFor(nt, threads, [&](std::size_t t, std::size_t) {
    r.tasks[t] = model.EvaluateTask(t, job.x, job.warm[t]);
  });
  r.statics = model.Statics(job.x);
  for (std::size_t t = 0; t < nt; ++t)
    if (!r.tasks[t].ok && r.reason.empty()) r.reason = model.task_names()[t] + ": " + r.tasks[t].reason;
  return r;
}

DesignBatchRunner ThreadBatchRunner(std::size_t threads) {
  threads = std::max<std::size_t>(1, threads);
  return [threads](const DesignModel& model, const std::vector<DesignJob>& jobs,
                   const std::function<void(std::size_t, DesignRecord)>& done) {
    // The (design, task) pairs, design-major, on `threads` workers (core/common/batch_runner.h);
    // the worker finishing a design's last task adds the statics and emits the record, which
    // `done` receives (and stores) on this thread before that worker takes another pair.
    const std::size_t nt = model.task_names().size();
    std::vector<DesignRecord> recs(jobs.size());
    std::vector<std::atomic<std::size_t>> left(jobs.size());
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      recs[i].x = jobs[i].x;
      recs[i].tasks.resize(nt);
      left[i] = nt;
    }
    auto finish = [&](std::size_t i) {
      DesignRecord& r = recs[i];
      r.statics = model.Statics(r.x);
      for (std::size_t t = 0; t < nt; ++t)
        if (!r.tasks[t].ok && r.reason.empty()) r.reason = model.task_names()[t] + ": " + r.tasks[t].reason;
    };
    if (nt == 0) {
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        finish(i);
        done(i, std::move(recs[i]));
      }
      return;
    }
    RunInBatches<std::size_t>(
        jobs.size() * nt, threads,
        [&](std::size_t k, std::size_t, const std::function<void(std::size_t)>& emit) {
          const std::size_t i = k / nt, t = k % nt;
          recs[i].tasks[t] = model.EvaluateTask(t, jobs[i].x, jobs[i].warm[t]);
          if (--left[i] == 0) {
            finish(i);
            emit(i);
          }
        },
        [&](std::vector<std::size_t>& finished) {
          for (std::size_t i : finished) done(i, std::move(recs[i]));
        },
        /*wait_for_delivery=*/true);  // stored before its worker goes on (design_store.h)
  };
}

std::vector<const DesignRecord*> DesignEvaluator::EvaluateBatch(
    const std::vector<std::vector<double>>& xs) {
  // The batch's distinct keys in input order; the records before the batch (every record
  // whose key is not in it) set the warm starts and the batch's first seq, so a run resumed
  // mid-batch evaluates the rest exactly as the uninterrupted run did.
  std::vector<std::vector<double>> ux;
  std::vector<std::string> keys;
  std::map<std::string, std::size_t> index;
  for (const auto& xin : xs) {
    std::vector<double> x = Round(xin);
    std::string k = Key(x);
    if (index.emplace(k, keys.size()).second) {
      keys.push_back(k);
      ux.push_back(std::move(x));
    }
  }
  std::set<const DesignRecord*> in_batch;
  for (const std::string& k : keys) {
    auto it = records_.find(k);
    if (it != records_.end()) in_batch.insert(it->second.get());
  }
  std::vector<const DesignRecord*> before;
  for (const DesignRecord* r : Asked())
    if (in_batch.count(r) == 0) before.push_back(r);
  std::vector<DesignJob> jobs;
  std::vector<std::size_t> job_of;  // unique index of each job
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (records_.count(keys[i]) > 0) {
      if (stored_.erase(keys[i]) > 0) ++from_store_;
      unasked_.erase(records_.at(keys[i]).get());
      continue;
    }
    jobs.push_back({ux[i], WarmStarts(ux[i], &before)});
    job_of.push_back(i);
  }
  if (!jobs.empty()) {
    const DesignBatchRunner runner = runner_ ? runner_ : ThreadBatchRunner(jobs_);
    std::vector<std::unique_ptr<DesignRecord>> fresh(jobs.size());
    std::size_t arrived = 0;
    runner(*model_, jobs, [&](std::size_t j, DesignRecord rec) {
      auto r = std::make_unique<DesignRecord>(std::move(rec));
      r->seq = before.size() + job_of[j];
      Finish(r.get());
      if (store_ != nullptr) store_->Put(keys[job_of[j]], *r);
      task_runs_ += r->tasks.size();
      ++evaluated_;
      fresh[j] = std::move(r);
      ++arrived;
      if (progress_) progress_(order_.size() + arrived, from_store_, stage_);
    });
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (!fresh[j]) throw InputError("design batch: design " + std::to_string(j) + " was not evaluated");
      order_.push_back(fresh[j].get());
      records_[keys[job_of[j]]] = std::move(fresh[j]);
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [](const DesignRecord* a, const DesignRecord* b) { return a->seq < b->seq; });
  }
  std::vector<const DesignRecord*> out;
  for (const auto& xin : xs) out.push_back(records_.at(Key(Round(xin))).get());
  return out;
}

double DesignEvaluator::Objective(const DesignRecord& r) const {
  double f = 0;
  for (const DesignObjectiveTerm& t : s_.objective) f += t.weight * r.Metric(t.metric) / t.reference;
  return f;
}

bool DesignEvaluator::Feasible(const DesignRecord& r) const {
  return r.ok && r.MaxViolation() <= s_.constraint_tol && std::isfinite(Objective(r));
}

const DesignRecord* DesignEvaluator::Best() const {
  const DesignRecord* best = nullptr;
  for (const DesignRecord* r : Asked())
    if (Feasible(*r) && (best == nullptr || Objective(*r) < Objective(*best))) best = r;
  return best;
}

std::vector<const DesignRecord*> DesignEvaluator::Records() const { return order_; }

std::vector<const DesignRecord*> DesignEvaluator::Asked() const {
  if (unasked_.empty()) return order_;
  std::vector<const DesignRecord*> out;
  for (const DesignRecord* r : order_)
    if (unasked_.count(r) == 0) out.push_back(r);
  return out;
}

namespace {

// One NLopt stage over the design variables in coordinates u = (x − lower)/(upper − lower),
// the free subset only (the others held at `fixed`). `objective` and `extra` (constraints
// beyond the record's) define the stage; algorithms without constraint support see
// f + penalty · Σ max(0, g).
struct Stage {
  DesignEvaluator* ev;
  std::vector<std::size_t> free;
  std::vector<double> fixed;
  std::function<double(const DesignRecord&)> objective;
  std::function<std::vector<double>(const DesignRecord&)> constraints;
  bool native_constraints = false;
  double penalty = 100;
  std::size_t calls = 0;

  std::vector<double> ToX(const double* u) const {
    std::vector<double> x = fixed;
    const auto vars = ev->model().variables();
    for (std::size_t j = 0; j < free.size(); ++j) {
      const DesignVariableInfo& v = vars[free[j]];
      x[free[j]] = v.lower + std::clamp(u[j], 0.0, 1.0) * (v.upper - v.lower);
    }
    return x;
  }
};

// f of the stage at u; f + penalty · Σ max(0, g) for an algorithm without constraints.
double StageObjective(Stage* s, const double* u) {
  ++s->calls;
  const DesignRecord& r = s->ev->Evaluate(s->ToX(u));
  const double f = r.ok ? s->objective(r) : kNaN;
  if (!std::isfinite(f)) return kFailedObjective;
  if (s->native_constraints) return f;
  double pen = 0;
  for (double g : s->constraints(r)) pen += std::max(0.0, g);
  return f + s->penalty * pen;
}

// design solver: the outer algorithms (design/design_problem.h).
void CheckOuterAlgorithm(const std::string& name) {
  std::vector<std::string> names = DesignGlobalAlgorithms();
  names.insert(names.end(), DesignLocalAlgorithms().begin(), DesignLocalAlgorithms().end());
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  throw InputError("design solver: '" + name + "' is not an outer algorithm; allowed: " +
                   JoinList(names) + ", none");
}

// One stage on optim's NLopt back end (optim/nlopt_solver.h), in the unit box: xtol_rel 1e-4,
// a first step of 0.15 for COBYLA and BOBYQA, the constraints NLopt's own (tolerance 0) where
// the algorithm takes them and the penalty of StageObjective where not, and one seed (12345)
// for CRS2 and ISRES, so that a resumed design replays the same path.
std::string RunStage(Stage* s, const std::string& algorithm, std::size_t max_calls,
                     const std::vector<double>& u0, std::size_t num_constraints) {
  if (algorithm == "none" || max_calls == 0 || s->free.empty()) return "skipped";
  CheckOuterAlgorithm(algorithm);
  const std::size_t n = s->free.size();
  s->native_constraints = NloptHandlesInequalities(algorithm);
  NloptProblem p;
  p.lower.assign(n, 0.0);
  p.upper.assign(n, 1.0);
  p.num_constraints = num_constraints;
  p.objective = [s](const double* u, double*) { return StageObjective(s, u); };
  p.constraints = [s, num_constraints](const double* u, double* g, double*) {
    const DesignRecord& r = s->ev->Evaluate(s->ToX(u));
    const std::vector<double> v = s->constraints(r);
    for (std::size_t j = 0; j < num_constraints; ++j)
      g[j] = j < v.size() && std::isfinite(v[j]) ? v[j] : kFailedViolation;
  };
  NloptSettings o;
  o.algorithm = algorithm;
  o.max_evaluations = max_calls;
  o.xtol_rel = 1e-4;
  if (algorithm == "LN_COBYLA" || algorithm == "LN_BOBYQA") o.initial_step.assign(n, 0.15);
  o.seed = 12345;
  o.auglag_for_constraints = false;
  std::vector<double> u = u0;
  return RunNloptBackend(p, o, &u).status;
}

std::vector<double> ToU(const std::vector<DesignVariableInfo>& vars, const std::vector<std::size_t>& free,
                        const std::vector<double>& x) {
  std::vector<double> u;
  for (std::size_t i : free) u.push_back((x[i] - vars[i].lower) / (vars[i].upper - vars[i].lower));
  return u;
}

}  // namespace

void MarkNonDominated(std::vector<ParetoPoint>* points) {
  // Objectives: shift time and energy minimised, the self-locking margin maximised; the sweep
  // points without a design are not on the front (core/common/pareto.h).
  std::vector<std::vector<double>> objs;
  std::vector<std::size_t> row_of;  // objs row -> point
  for (std::size_t i = 0; i < points->size(); ++i) {
    ParetoPoint& p = (*points)[i];
    p.non_dominated = false;
    if (p.record == nullptr) continue;
    objs.push_back({p.record->Metric("shift_time_s"), p.record->Metric("electrical_energy_J"),
                    p.record->Metric("self_locking_margin_rel")});
    row_of.push_back(i);
  }
  for (std::size_t r : ParetoFront(objs, {true, true, false})) (*points)[row_of[r]].non_dominated = true;
}

DesignResult SolveDesign(DesignEvaluator* ev) {
  const auto t0 = std::chrono::steady_clock::now();
  const DesignSettings& s = ev->settings();
  const DesignModel& model = ev->model();
  const auto vars = model.variables();
  // Unknown algorithms fail before any evaluation.
  for (const std::string& a : {s.global, s.local})
    if (a != "none" && a != "sampled") CheckOuterAlgorithm(a);
  DesignResult res;
  ev->set_stage("paper design");
  res.paper = &ev->Evaluate(model.paper_design());

  std::vector<std::size_t> all(vars.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::size_t m = res.paper->g.size();
  auto base_g = [](const DesignRecord& r) { return r.g; };
  auto objective = [ev](const DesignRecord& r) { return ev->Objective(r); };

  // Global stage over every variable (integers rounded by the evaluator).
  ev->set_stage("global " + s.global);
  if (s.global == "sampled") {
    // One batch of space-filling designs over the bounds, evaluated in parallel.
    const int d = static_cast<int>(vars.size());
    const long n = static_cast<long>(s.global_evaluations);
    const SamplerKind* kind = FindSamplerKind(s.sampler);
    if (kind != nullptr && kind->max_dims > 0 && d > kind->max_dims)
      throw InputError("design solver: sampler " + s.sampler + " takes at most " +
                       std::to_string(kind->max_dims) + " design variables (this problem has " +
                       std::to_string(d) + "); use lhs");
    const UnitPoints u =
        n == 0 ? UnitPoints{} : SpaceFillingBatch(s.sampler, d, n, s.sampler_seed);
    std::vector<std::vector<double>> xs;
    for (const auto& p : u) {
      std::vector<double> x(vars.size());
      for (std::size_t i = 0; i < vars.size(); ++i)
        x[i] = vars[i].lower + p[i] * (vars[i].upper - vars[i].lower);
      xs.push_back(x);
    }
    ev->EvaluateBatch(xs);
    res.global_status = "SAMPLED " + s.sampler;
    res.global_evaluations = xs.size();
  } else {
    Stage global{ev, all, model.paper_design(), objective, base_g, false, s.penalty};
    res.global_status = RunStage(&global, s.global, s.global_evaluations,
                                 ToU(vars, all, model.paper_design()), m);
    res.global_evaluations = global.calls;
  }

  // Local polish from the best feasible design, integer variables held.
  const DesignRecord* start = ev->Best();
  if (start == nullptr) start = res.paper;
  std::vector<std::size_t> cont;
  for (std::size_t i = 0; i < vars.size(); ++i)
    if (!vars[i].integer) cont.push_back(i);
  Stage local{ev, cont, start->x, objective, base_g, false, s.penalty};
  ev->set_stage("local " + s.local);
  res.local_status = RunStage(&local, s.local, s.local_evaluations, ToU(vars, cont, start->x), m);
  res.local_evaluations = local.calls;
  res.best = ev->Best();

  // Pareto front by ε-constraint: min Σ shift time s.t. energy <= ε_E, margin >= ε_m.
  std::vector<const DesignRecord*> feas;
  for (const DesignRecord* r : ev->Asked())
    if (ev->Feasible(*r)) feas.push_back(r);
  ev->set_stage("pareto sweep");
  if (!feas.empty()) {
    double e_lo = std::numeric_limits<double>::infinity(), e_hi = -e_lo, m_hi = -e_lo;
    for (const DesignRecord* r : feas) {
      e_lo = std::min(e_lo, r->Metric("electrical_energy_J"));
      e_hi = std::max(e_hi, r->Metric("electrical_energy_J"));
      m_hi = std::max(m_hi, r->Metric("self_locking_margin_rel"));
    }
    const int ne = std::max(1, s.pareto.energy_levels), nm = std::max(1, s.pareto.margin_levels);
    for (int j = 0; j < nm; ++j) {
      const double eps_m = s.margin_min + (m_hi - s.margin_min) * j / nm;
      for (int k = 0; k < ne; ++k) {
        // From the least energy seen to the most (one level: no energy bound below the most).
        const double eps_e = ne == 1 ? e_hi : e_lo + (e_hi - e_lo) * k / (ne - 1);
        auto g = [eps_e, eps_m](const DesignRecord& r) {
          std::vector<double> out = r.g;
          out.push_back((r.Metric("electrical_energy_J") - eps_e) / std::max(std::fabs(eps_e), 1e-9));
          out.push_back((eps_m - r.Metric("self_locking_margin_rel")) / std::max(std::fabs(eps_m), 0.05));
          return out;
        };
        auto meets = [&](const DesignRecord& r) {
          if (!ev->Feasible(r)) return false;
          for (double v : g(r))
            if (!(v <= s.constraint_tol)) return false;
          return true;
        };
        auto best_meeting = [&]() {
          const DesignRecord* b = nullptr;
          for (const DesignRecord* r : ev->Asked())
            if (meets(*r) && (b == nullptr || r->Metric("shift_time_s") < b->Metric("shift_time_s")))
              b = r;
          return b;
        };
        const DesignRecord* from = best_meeting();
        if (from != nullptr && s.pareto.polish_evaluations > 0) {
          Stage p{ev, cont, from->x,
                  [](const DesignRecord& r) { return r.Metric("shift_time_s"); }, g, false,
                  s.penalty};
          RunStage(&p, "LN_COBYLA", static_cast<std::size_t>(s.pareto.polish_evaluations),
                   ToU(vars, cont, from->x), m + 2);
          res.pareto_evaluations += p.calls;
        }
        ParetoPoint pp;
        pp.energy_level = eps_e;
        pp.margin_level = eps_m;
        pp.record = best_meeting();
        res.pareto.push_back(pp);
      }
    }
    MarkNonDominated(&res.pareto);
  }
  res.best = ev->Best();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace wedgeshift
