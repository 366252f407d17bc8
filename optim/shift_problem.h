#pragma once
// A shift-calibration problem (optim/problem_file.h) as an NlpProblem: the base scenario at
// each operating point, the free variables resolved once per thread-local scenario copy, then
// x -> set -> re-check -> simulate -> metrics without YAML. Free knot times keep their order by
// linear constraints t[k-1] + gap <= t[k] (the solvers see them like the metric constraints).
//
// A point whose set breaks the config (CheckConfig), whose simulation fails, or that lacks a
// metric (a shift that did not lock has no shift time) comes back ok = false with the reason.
// Every evaluation is cached by the exact bits of x and, with a cache file, appended to it as
// one checksummed CSV line (optim/evaluation_cache.h): a killed run, rerun with the same problem, replays the same solver path from
// the cache without simulating again (the solvers are deterministic given the values).
//
// Exact gradients (issue 7): per operating point one run with CVODES forward sensitivities
// (ComputeGradient of core/sim/gradient.h) with respect to the free variables' dotted paths,
// of the objective's and constraints' metrics; the knot-order constraints are linear (constant
// gradients). A point where a metric is not differentiable (or the sensitivity run fails) comes
// back not exact and the solvers difference it; a request the gradient code rejects as a whole
// (a metric or parameter it does not know) switches exact gradients off for the problem
// (HasGradients() false from then on, the reason kept); a scenario kind without
// sensitivities (kind: driveline) has them off from the start, with the reason. Gradient
// runs are not written to the evaluation cache (a resumed run recomputes them, deterministic).
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/parameter_path.h"
#include "core/sim/gradient.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"
#include "optim/evaluation_cache.h"
#include "optim/nlp.h"
#include "optim/problem_file.h"
#include "optim/solver.h"

namespace wedgeshift {

// Reads and checks a problem file: the strict reader, then every parameter resolved in the
// base scenario (bounds inside the parameter's own range) and every operating point loaded.
// Throws InputError "<file>: <key>: ...".
ProblemFile LoadProblemFile(const std::string& path);

// The optimiser's options from a problem file's solver section, every key of it: the one copy
// of solver: (optimise, a study's nested calibration, a design's calibrations per shift), each
// caller then overriding what its own flags or file say (--solver, solver.inner, ...).
OptimOptions OptimOptionsOf(const SolverSection& s);

// glibc keeps freed trajectory rows for reuse instead of returning them to the system after each
// run (raises M_TRIM_THRESHOLD and M_MMAP_THRESHOLD): issue 6 measured 3.9 -> 1.5 µs per 1 kHz
// row. Process-wide, so the caller (the optimise command, a benchmark) decides; idempotent.
void TuneAllocatorForManyRuns();

class ShiftProblem : public NlpProblem {
 public:
  // `problem_file` for messages and relative paths; `jobs` threads for EvaluateMany.
  ShiftProblem(const ProblemFile& problem, const std::string& problem_file, std::size_t jobs);
  // The same problem on one given base scenario instead of the file's scenario and operating
  // points (a study point's scenario, studies/nested/): the free variables must resolve in it.
  ShiftProblem(const ProblemFile& problem, const std::string& problem_file, const Scenario& base,
               const std::string& base_name, std::size_t jobs);
  ~ShiftProblem() override;

  std::size_t num_variables() const override { return vars_.size(); }
  std::vector<std::string> variable_names() const override;
  std::vector<std::string> constraint_names() const override { return constraint_names_; }
  std::vector<double> lower() const override;
  std::vector<double> upper() const override;
  std::vector<double> initial() const override;
  std::vector<double> scale() const override;
  std::vector<PointValue> EvaluateMany(const std::vector<std::vector<double>>& xs) override;
  // Clamped to the bounds, then every knot pair t[k-1] + gap <= t[k] restored (see .cc).
  std::vector<double> Repair(const std::vector<double>& x) const override;
  // One caller per slot (`jobs`) at once: each leases its own scenario copies.
  std::size_t concurrency() const override { return slots_.size(); }
  bool HasGradients() const override { return !gradients_off_; }
  std::vector<PointGradient> GradientMany(const std::vector<std::vector<double>>& xs) override;
  // Why HasGradients() turned false (empty while it is true).
  std::string gradients_off_reason() const;

  // Checks every objective and constraint metric against a run of the initial point (a name
  // no run produces is an InputError naming the problem file and key).
  void CheckMetricNames();
  // Persists evaluations to `path` (optim/evaluation_cache.h: one checksummed CSV row each);
  // loads the verified ones already there (or, when `path` is missing, in `seed_path`) if the
  // file belongs to this problem (same variables, objective and constraints). Returns how many
  // were loaded; cache_rows_dropped() says how many failed the check (recomputed when needed).
  // A write error later is an InputError out of EvaluateMany.
  std::size_t UseCacheFile(const std::string& path, const std::string& seed_path = "");
  std::size_t cache_rows_dropped() const { return cache_file_ ? cache_file_->dropped() : 0; }
  // The cache file's published copy (EvaluationCache::Publish: rows sorted, the same for any
  // thread count); InputError without a cache file.
  void PublishCache(const std::string& dst) const;
  // The cache's first write error ("" if none): the caller raises it after the solver returns,
  // whatever the solver made of the exception.
  std::string cache_error() const {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    return cache_error_;
  }

  // The scenario of operating point `k` with x set, and its full simulation (report, summary).
  Scenario ScenarioAt(const std::vector<double>& x, std::size_t k) const;
  std::size_t num_points() const { return points_.size(); }
  const std::string& point_name(std::size_t k) const { return point_names_[k]; }
  // The metric values of the objective and constraints at x (for the summary): per point.
  struct Detail {
    Scenario scenario;             // the point's scenario
    SimulateOutcome outcome;       // its full run (trajectory included)
    std::vector<Metric> metrics;   // every metric of the run
    std::string error;
  };
  Detail DetailAt(const std::vector<double>& x, std::size_t k) const;
  const ProblemFile& problem() const { return pf_; }
  // The base scenario's kind ("bench", "powertrain", "driveline").
  const std::string& scenario_kind() const { return points_[0].kind; }
  std::size_t cache_hits() const { return cache_hits_; }
  // The launch shared (optim/launch_snapshot.h): every operating point's launch simulated once,
  // and every plain evaluation going on from the shift command (the sensitivity runs of the
  // exact gradients too, from their own snapshot: launch_shared_by_gradients).
  // launch_time_s: the first point's command time.
  // Decided (and the launches run) once, by the first evaluation or the first of these calls;
  // safe from any number of threads.
  bool launch_shared() const {
    ShareLaunch();
    return launch_not_shared_.empty();
  }
  double launch_time_s() const;
  // The sensitivity runs share it too (their own snapshot per point, saved by one sensitivity
  // run of the base at the first gradient request; false before that or where it failed).
  bool launch_shared_by_gradients() const { return gradient_launch_ready_.load(); }
  const std::string& launch_not_shared_reason() const {
    ShareLaunch();
    return launch_not_shared_;
  }

 private:
  struct Slot;
  struct OrderPair {
    int a = -1, b = -1;          // variable indices (-1: fixed knot)
    double ta = 0.0, tb = 0.0;   // the fixed times
    std::string name;
  };
  void Init(std::size_t jobs);
  void ShareLaunch() const;  // fills launch_ (or launch_not_shared_), once
  void ShareLaunchOnce() const;
  PointValue EvaluateIn(Slot* slot, const std::vector<double>& x) const;
  PointGradient GradientIn(Slot* slot, const std::vector<double>& x);

  std::string CacheKey(const std::vector<double>& x) const;
  // Runs f(slot, i) for i in [0, count) over the slots' threads (EvaluateMany, GradientMany).
  void ForEachOnSlots(std::size_t count, const std::function<void(Slot*, std::size_t)>& f) const;
  std::string Fingerprint() const;

  ProblemFile pf_;
  std::string file_;
  std::vector<Scenario> points_;  // base scenario per operating point
  std::vector<std::string> point_names_;
  std::vector<ParameterRef> vars_;  // resolved in points_[0] (names, ranges, initial values)
  std::vector<double> initial_;
  std::vector<OrderPair> order_;
  std::vector<std::string> constraint_names_;
  std::vector<std::vector<std::string>> changed_;  // the free parameters' split paths
  std::vector<std::unique_ptr<Slot>> slots_;
  // Which slots a running ForEachOnSlots holds (concurrent callers lease disjoint slots).
  mutable std::mutex slots_mutex_;
  mutable std::condition_variable slots_free_cv_;
  mutable std::vector<bool> slot_busy_;
  mutable std::mutex cache_mutex_;
  std::map<std::string, PointValue> cache_;
  std::unique_ptr<EvaluationCache> cache_file_;
  std::string cache_error_;
  std::size_t cache_hits_ = 0;
  // Per operating point, the run saved at its shift command (read only: every slot's thread
  // goes on from it at once); empty when the launch is not shared, and why.
  // The same for the sensitivity runs (GradientIn), with the request they all make.
  void ShareLaunchWithGradients(const GradientRequest& req);
  std::once_flag gradient_launch_once_;
  std::vector<std::shared_ptr<const GradientSnapshot>> gradient_launch_;
  std::atomic<bool> gradient_launch_ready_{false};
  mutable std::once_flag launch_once_;
  mutable std::vector<std::shared_ptr<const RunSnapshot>> launch_;
  mutable std::string launch_not_shared_;
  std::vector<std::string> gradient_metrics_;  // objective and constraint metrics, once each
  std::atomic<bool> gradients_off_{false};
  mutable std::mutex gradients_mutex_;
  std::string gradients_off_reason_;
};

}  // namespace wedgeshift
