#pragma once
// One study point = one set of variable values evaluated on every base scenario. Each worker
// (thread or MPI rank) owns an EvalContext: its own copies of the base scenarios with the
// variables' parameter paths resolved once (core/common/parameter_path.h), then set per point.
// The evaluation is a pure function of the point's values, so threads and ranks agree bit for
// bit.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "core/sim/sim_result.h"
#include "core/sim/simulate.h"
#include "core/common/parameter_path.h"
#include "studies/study_spec.h"

namespace wedgeshift {

enum class EvalStatus { kOk, kFailed, kInfeasible };
const char* StatusName(EvalStatus s);  // "ok", "failed", "infeasible"

struct EvalResult {
  long point = -1;
  EvalStatus status = EvalStatus::kOk;
  std::string reason;            // empty when ok
  std::vector<double> outputs;   // StudySpec::OutputColumns() order; NaN = not available
  double wall_time_s = 0;
  int rank = 0;
};

// Per-point calibration (optim/, bound in studies/nested/): called on the point's scenario copy
// after the variables are set and before the simulation; leaves the best calibration in the
// scenario. `error` (a failure) or `infeasible` (no feasible calibration: the violated
// constraint) make the point failed / infeasible; `values` fill the
// StudyCalibration::OutputNames() columns. Not set: a study with `calibration:` is refused.
struct CalibrationOutcome {
  std::string error;
  std::string infeasible;
  std::vector<double> values;
};
using CalibrationHook = std::function<CalibrationOutcome(const StudyCalibration& calibration,
                                                         const std::string& scenario_label,
                                                         Scenario* scenario)>;
// Makes the hook once the base scenarios are loaded (checks the problem against them; throws
// InputError naming the study file and key).
using CalibrationBinder =
    std::function<CalibrationHook(const StudySpec& spec, const std::vector<Scenario>& scenarios)>;

// Per-point run folders, on request (`study --run-folders`): called after each scenario run
// with the point, the scenario label, the resolved scenario and the outcome. The CLI binds it
// to io/run_output.h's WriteRunFolder (DIR/runs/<point>/<label>/).
using RunFolderHook = std::function<void(long point, const std::string& scenario_label,
                                         const Scenario& scenario, const SimulateOutcome& outcome)>;

class StudyEvaluator;

class EvalContext {
 public:
  explicit EvalContext(const StudyEvaluator& ev);
  EvalContext(const EvalContext&) = delete;  // the refs point into scenarios_
  EvalContext& operator=(const EvalContext&) = delete;
  EvalResult Evaluate(long point, const std::vector<double>& values);

 private:
  struct Slot {
    std::vector<ParameterRef> refs;  // real paths
    std::vector<double> base;        // base values in key units (apply: factor)
    std::vector<CountRef> counts;    // integer paths
  };
  const StudyEvaluator& ev_;
  std::vector<Scenario> scenarios_;
  std::vector<std::vector<Slot>> slots_;  // [scenario][variable]
};

class StudyEvaluator {
 public:
  // Loads the base scenarios (relative to the study file) and checks every variable path and
  // every output against them; `check_outputs` runs each base scenario once for the metric
  // names. Throws InputError "<study file>: <key>: ...".
  StudyEvaluator(const StudySpec& spec, bool check_outputs, CalibrationBinder calibration = {},
                 RunFolderHook run_folder = {});

  const StudySpec& spec() const { return spec_; }
  const std::vector<Scenario>& scenarios() const { return scenarios_; }
  // The base scenarios as YAML (component files inlined), for the study hash; with a
  // calibration, the problem file's bytes too.
  std::string CanonicalText() const;

  // Outputs of one scenario run, in spec.outputs order (NaN when absent).
  std::vector<double> Outputs(const Scenario& sc, const SimResult& r) const;

 private:
  friend class EvalContext;
  StudySpec spec_;
  std::vector<Scenario> scenarios_;
  CalibrationHook calibration_;
  std::string calibration_text_;  // the problem file's bytes (hash)
  RunFolderHook run_folder_;
};

// Derived statics of a scenario's dual-wedge actuators (core/actuator/wedge_statics.h):
// "statics.<clutch>.<name>" (bench scenarios: "statics.bench.<name>"), names:
// self_locking_margin_rel, self_locking_margin_m (at mu_s * mu_factor), critical_alpha_deg,
// reinforced_N_per_A, weakened_N_per_A, slope_A_slip_positive_N_per_A, ..._negative_...,
// slope_B_slip_positive_N_per_A, slope_B_slip_negative_N_per_A (at mu_k; inf when the
// reinforced force is unbounded, i.e. self-locking).
std::vector<Metric> StaticsOutputs(const Scenario& sc, double mu_factor);

}  // namespace wedgeshift
