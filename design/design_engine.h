#pragma once
// The outer design search over a DesignModel (design_model.h):
// - DesignEvaluator: one design = every task (shift calibration) in parallel on `jobs` threads,
//   warm-started from the calibrations of the nearest design already evaluated (normalised
//   distance over the bounds), plus the statics; the record is stored in SQLite
//   (design_store.h) before it is returned, and a design already in the store is never
//   evaluated again (a killed run, rerun, replays the solvers' path from the store).
// - EvaluateBatch: many designs at once (the `sampled` global stage): every design of the
//   batch warm-starts from the designs evaluated before the batch only, so the records do not
//   depend on the order the designs finish in; they run through a DesignBatchRunner (threads
//   here; MPI ranks in design/design_mpi.h), each stored as it arrives.
// - SolveDesign: the paper design first, then a global stage (`sampled`: a scrambled Sobol' or
//   Latin hypercube batch of designs from core/common/samplers.h, evaluated in parallel; or NLopt,
//   one design at a time: GN_DIRECT_L, GN_CRS2_LM with a penalty; GN_ISRES with the
//   constraints), then a local polish (LN_COBYLA with the
//   constraints; LN_BOBYQA with the penalty) from the best feasible design, the integer
//   variables held at that design's values (they are rounded to the nearest integer in the
//   global stage: the store's key is the rounded design, so rounding twins cost nothing).
//   The answer is the best feasible design evaluated, never a solver's claim.
// - Pareto: an ε-constraint sweep (min shift time s.t. energy <= ε_E, margin >= ε_m) over a
//   grid of levels spanning the feasible designs seen (ε_E from the least energy to the most,
//   ε_m from the margin constraint up), each started from the best stored
//   design meeting it and polished by LN_COBYLA; the non-dominated set is marked.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "design/design_model.h"
#include "design/design_problem.h"

namespace wedgeshift {

class DesignStore;

// One evaluated design.
struct DesignRecord {
  std::size_t seq = 0;               // evaluation order
  std::vector<double> x;             // rounded design
  bool ok = false;                   // every task ran
  std::string reason;
  std::vector<TaskOutcome> tasks;
  DesignStaticsValue statics;
  // Design metrics (DesignMetricNames order): shift_time_s, electrical_energy_J,
  // calibration_objective, negative_margin_rel, self_locking_margin_rel.
  std::vector<double> metrics;
  std::vector<std::string> constraint_names;
  std::vector<double> g;             // scaled, <= 0 feasible
  double MaxViolation() const;
  double Metric(const std::string& name) const;  // NaN when unknown
};

// The objective, constraint and tolerance settings of a search.
struct DesignSettings {
  std::vector<DesignObjectiveTerm> objective;
  double margin_min = 0.05;
  bool peak_current = true, reaction_held = true;
  double constraint_tol = 1e-6;
  double penalty = 100;
  std::string global = "GN_DIRECT_L", local = "LN_COBYLA";
  std::string sampler = "sobol";  // global: sampled: sobol (scrambled) or lhs
  std::uint64_t sampler_seed = 1;
  std::size_t global_evaluations = 24, local_evaluations = 12;
  ParetoSection pareto;
  static DesignSettings From(const DesignProblemFile& pf);
};

using DesignProgressFn = std::function<void(std::size_t evaluated, std::size_t from_store,
                                            const std::string& stage)>;

// One design to evaluate in a batch: the rounded design and each task's warm start.
struct DesignJob {
  std::vector<double> x;
  std::vector<std::vector<double>> warm;
};

// The tasks (on `threads` threads) and the statics of one design; metrics and constraints are
// left to the evaluator. A pure function of the job: what ranks and threads compute alike.
DesignRecord RunDesignJob(const DesignModel& model, const DesignJob& job, std::size_t threads);

// Evaluates jobs[i] for every i (in any order, on any threads or ranks) and calls done(i, record)
// for each, from the runner's calling thread or under its own serialisation (one at a time).
using DesignBatchRunner = std::function<void(
    const DesignModel& model, const std::vector<DesignJob>& jobs,
    const std::function<void(std::size_t, DesignRecord)>& done)>;

// The threaded runner: `threads` workers over the (design, task) pairs of the batch.
DesignBatchRunner ThreadBatchRunner(std::size_t threads);

class DesignEvaluator {
 public:
  // `store` may be null (in memory only). Loads what the store holds.
  DesignEvaluator(const DesignModel* model, const DesignSettings& settings, DesignStore* store,
                  std::size_t jobs);
  ~DesignEvaluator();
  // The record of a design (rounded first); evaluated unless the store or memory has it.
  const DesignRecord& Evaluate(const std::vector<double>& x);
  // Many designs at once (rounded, duplicates once); returns their records in the input order.
  // Designs in the store or memory are not evaluated again.
  std::vector<const DesignRecord*> EvaluateBatch(const std::vector<std::vector<double>>& xs);
  void set_batch_runner(DesignBatchRunner r) { runner_ = std::move(r); }
  double Objective(const DesignRecord& r) const;  // Σ weight · metric / reference (NaN: failed)
  bool Feasible(const DesignRecord& r) const;
  std::vector<double> Round(const std::vector<double>& x) const;
  const DesignRecord* Best() const;  // least objective among feasible asked records (null: none)
  std::vector<const DesignRecord*> Records() const;  // in evaluation order
  // The records the search has asked for so far (a resumed run also holds the store's designs
  // its path has not reached yet: choices made from those would change the path).
  std::vector<const DesignRecord*> Asked() const;
  std::size_t evaluated() const { return evaluated_; }   // this session
  std::size_t from_store() const { return from_store_; }  // answered by the store
  std::size_t task_runs() const { return task_runs_; }
  const DesignModel& model() const { return *model_; }
  const DesignSettings& settings() const { return s_; }
  void set_progress(DesignProgressFn f, std::string stage);
  void set_stage(std::string stage) { stage_ = std::move(stage); }  // named in progress lines

 private:
  // From the records in `from` (all of them when null).
  std::vector<std::vector<double>> WarmStarts(const std::vector<double>& x,
                                              const std::vector<const DesignRecord*>* from = nullptr) const;
  void Finish(DesignRecord* r) const;  // metrics and constraints from tasks and statics
  std::string Key(const std::vector<double>& x) const;

  const DesignModel* model_;
  DesignSettings s_;
  DesignStore* store_;
  std::size_t jobs_;
  std::vector<DesignVariableInfo> vars_;
  std::map<std::string, std::unique_ptr<DesignRecord>> records_;
  std::vector<const DesignRecord*> order_;
  std::set<std::string> stored_;  // keys loaded from the store, not yet asked for
  std::set<const DesignRecord*> unasked_;  // their records
  std::size_t evaluated_ = 0, from_store_ = 0, task_runs_ = 0;
  DesignProgressFn progress_;
  std::string stage_;
  DesignBatchRunner runner_;  // null: ThreadBatchRunner(jobs)
};

struct ParetoPoint {
  double energy_level = 0, margin_level = 0;  // the ε bounds (NaN: the unconstrained point)
  const DesignRecord* record = nullptr;       // best design meeting them (null: none)
  bool non_dominated = false;
};

struct DesignResult {
  const DesignRecord* paper = nullptr;
  const DesignRecord* best = nullptr;   // null: no feasible design
  std::string global_status, local_status;
  std::size_t global_evaluations = 0, local_evaluations = 0, pareto_evaluations = 0;
  std::vector<ParetoPoint> pareto;
  double wall_time_s = 0;
};

// The whole search (see the top of this file). Throws InputError for unknown algorithms.
DesignResult SolveDesign(DesignEvaluator* ev);

// Marks the non-dominated points (minimise shift time and energy, maximise margin).
void MarkNonDominated(std::vector<ParetoPoint>* points);

}  // namespace wedgeshift
