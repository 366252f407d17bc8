#pragma once
// What the outer design search works on (design/design_engine.h): a model that, for a
// design vector, runs each "task" (a shift: its own inner calibration over every friction
// case) and the design's statics. Two implementations: the actuator model here (scenarios,
// optim/ShiftProblem per friction case, Optimise) and the analytic toy of the tests.
//
// A task is a pure function of (design, warm start): the engine chooses the warm start (the
// nearest design already evaluated), so threads and a resumed run reproduce the same numbers.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/scenario.h"
#include "design/design_problem.h"

namespace wedgeshift {

struct DesignVariableInfo {
  std::string name;
  double lower = 0, upper = 0;
  bool integer = false;
};

// One shift at one design, after its robust calibration.
struct TaskOutcome {
  bool ok = false;              // the calibration ran (a failure: reason)
  std::string reason;
  std::vector<double> calibration;  // the inner variables (the problem file's order)
  double calibration_objective = 0;  // robust (aggregated) inner objective
  double calibration_violation = 0;  // max scaled inner constraint over every case (<= 0 ok)
  std::size_t inner_evaluations = 0;  // calibration points (each runs every case)
  double shift_time_s = 0;          // aggregated over the cases
  double electrical_energy_J = 0;   // aggregated; every actuator of the shift
  double peak_current_A = 0;        // worst case
  double current_limit_A = 0;       // the hardware's I_max
  double hold_violation = 0;        // reaction held (<= 0 ok), worst case
  std::vector<double> case_shift_time_s;  // per friction case, at the calibration
};

struct DesignStaticsValue {
  double self_locking_margin_rel = 0;  // least over the actuators, at mu_s * factor
};

class DesignModel {
 public:
  virtual ~DesignModel() = default;
  virtual std::vector<DesignVariableInfo> variables() const = 0;
  virtual std::vector<std::string> task_names() const = 0;
  // The inner calibration variables of a task (names), and their values to start from when no
  // design has been evaluated yet.
  virtual std::vector<std::string> calibration_names(std::size_t task) const = 0;
  virtual std::vector<double> initial_calibration(std::size_t task) const = 0;
  // Thread-safe: called for different tasks at once.
  virtual TaskOutcome EvaluateTask(std::size_t task, const std::vector<double>& design,
                                   const std::vector<double>& warm) const = 0;
  virtual DesignStaticsValue Statics(const std::vector<double>& design) const = 0;
  // The paper's design (reference), inside the bounds.
  virtual std::vector<double> paper_design() const = 0;
};

// The actuator model of a design problem file: loads every shift's problem and scenario,
// checks every design variable resolves on every wedge actuator of every shift (InputError
// naming the file and key), and evaluates shifts through optim/ (one ShiftProblem per
// friction case, single-threaded, aggregated by FrictionSection).
class ActuatorDesignModel : public DesignModel {
 public:
  ActuatorDesignModel(const DesignProblemFile& problem, const std::string& file);
  ~ActuatorDesignModel() override;
  std::vector<DesignVariableInfo> variables() const override;
  std::vector<std::string> task_names() const override;
  std::vector<std::string> calibration_names(std::size_t task) const override;
  std::vector<double> initial_calibration(std::size_t task) const override;
  TaskOutcome EvaluateTask(std::size_t task, const std::vector<double>& design,
                           const std::vector<double>& warm) const override;
  DesignStaticsValue Statics(const std::vector<double>& design) const override;
  std::vector<double> paper_design() const override;

  // The shift's scenario at a design with a calibration (nominal friction unless a case is
  // given): what DIR/design.yaml + DIR/calibrations/ describe, for re-simulation and reports.
  Scenario ShiftScenario(std::size_t task, const std::vector<double>& design,
                         const std::vector<double>& calibration, double mu_s_factor = 1.0,
                         double mu_k_factor = 1.0) const;
  // "dotted.path=value" lines of the design (the `set:` overlay of DIR/design.yaml), per
  // wedge actuator of the task's scenario.
  std::vector<std::string> DesignSets(std::size_t task, const std::vector<double>& design) const;
  const DesignProblemFile& problem() const { return pf_; }
  const std::vector<FrictionCase>& cases() const { return cases_; }

 private:
  struct Shift;
  void ApplyDesign(Scenario* sc, const std::vector<double>& design) const;
  DesignProblemFile pf_;
  std::string file_;
  std::vector<FrictionCase> cases_;
  std::vector<std::unique_ptr<Shift>> shifts_;
};

// Aggregates per-case values: worst = max, mean_sd = mean + k · (population) standard deviation.
double AggregateCases(const std::vector<double>& v, const std::string& aggregation, double k);

}  // namespace wedgeshift
