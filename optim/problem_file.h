#pragma once
// The optimisation problem file (YAML, data/optim/*.yaml), read by the strict reader of
// io/yaml_archive.h (unknown keys, types and ranges give one-line errors naming the file
// and the key):
//
//   name: upshift_1_2_slope_a
//   scenario: ../scenarios/a_shift_only_1_2.yaml    # base scenario, relative to this file
//   operating_points:                                # optional; default: the scenario as is
//     - {name: 50pct, set: {powertrain.throttle: 50}}
//   variables:                                       # free variables by dotted name (`params`)
//     - {parameter: powertrain.shift.phases.inertia.oncoming_force.F_n_N[1], lower: 800,
//        upper: 2500}                                # initial: the scenario's; scale: the range
//   objective:                                       # Σ weight · metric / reference
//     - {metric: shift.shift_time_s, reference: 0.4, weight: 1}
//   constraints:                                     # metric <= max and/or metric >= min
//     - {metric: shift.shift_time_s, max: 0.6}       # the shift completes (smooth form)
//     - {metric: shift.peak_current_A, max: 10}
//   solver: {name: auto, max_evaluations: 300}      # optional; auto is the default (global,
//                                                    # local, Ipopt: optim/auto_solver.cc)
//
// Units: `lower`, `upper`, `initial`, `scale` are in the parameter's key units (the suffix of
// its name: F_n_N -> N, time_s -> s); `reference`, `max`, `min` in the metric's unit (the
// suffix of the metric: shift_time_s -> s, jerk_rms_m_s3 -> m/s³). Each objective term is
// weight × metric / reference, so `reference` carries the unit and the terms are dimensionless
// and comparable: a term equals `weight` when its metric equals its reference (e.g. the hand
// calibration's value). Constraints are scaled the same way: (metric − max) / scale ≤ 0 with
// scale = |max| (or `scale` when given).
#include <cmath>
#include <string>
#include <vector>

#include "core/common/field.h"
#include "optim/solver.h"

namespace wedgeshift {

struct OperatingPoint {
  std::string name;
  std::vector<std::string> set;  // "dotted.key=value", applied to the base scenario

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "operating point name (used in constraint names and reports)"});
    a->Visit(OverrideMap{"set", &set,
                         "overrides of the base scenario, dotted key: value as with --set "
                         "(e.g. {powertrain.throttle: 15})", false});
  }
};

struct FreeVariable {
  std::string parameter;
  double lower = 0.0, upper = 0.0;
  double initial = std::nan("");  // NaN: the scenario's value
  double scale = 0.0;             // 0: upper - lower

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"parameter", &parameter,
                  "dotted parameter name of the scenario (see `wedgeshift params`)"});
    a->Visit(Quantity{"lower", &lower, kUnit, -1e9, 1e9, "lower bound, in the parameter's unit"});
    a->Visit(Quantity{"upper", &upper, kUnit, -1e9, 1e9, "upper bound, in the parameter's unit"});
    a->Visit(Quantity{"initial", &initial, kUnit, -1e9, 1e9,
                      "initial value (default: the scenario's)", false});
    a->Visit(Quantity{"scale", &scale, kUnit, 0.0, 1e9,
                      "typical size; the solvers work on value/scale (default: upper - lower)",
                      false});
  }
  void Validate(const std::string& where) const;
};

struct ObjectiveTerm {
  std::string metric;
  double reference = 1.0;
  double weight = 1.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"metric", &metric, "metric name as in metrics.json (e.g. shift.jerk_rms_m_s3)"});
    a->Visit(Quantity{"reference", &reference, kUnit, 1e-12, 1e12,
                      "value of the metric that counts as one unit of this term (metric's unit)"});
    a->Visit(Quantity{"weight", &weight, kUnit, 0.0, 1e6,
                      "dimensionless weight: term = weight * metric / reference", false});
  }
};

struct MetricConstraint {
  std::string metric;
  double max = std::nan(""), min = std::nan("");
  double scale = 0.0;  // 0: |limit| (1 when the limit is 0)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"metric", &metric, "metric name as in metrics.json"});
    a->Visit(Quantity{"max", &max, kUnit, -1e12, 1e12, "upper limit (metric's unit)", false});
    a->Visit(Quantity{"min", &min, kUnit, -1e12, 1e12, "lower limit (metric's unit)", false});
    a->Visit(Quantity{"scale", &scale, kUnit, 0.0, 1e12,
                      "scaling of the violation (default |limit|)", false});
  }
  void Validate(const std::string& where) const;
};

struct SolverSection {
  std::string name = "auto";
  int max_evaluations = 400;
  int samples = 0;
  std::string local;  // auto's local method; empty: the default (optim/auto_solver.cc)
  int max_iterations = 50;
  double tol = 1e-4;
  double constraint_tol = 1e-6;
  double fd_step = 1e-3;
  int starts = 0;
  int seed = 1;
  double min_knot_gap = 1e-3;
  std::string gradients = "exact";

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, SolverNamesHelp().c_str(), false});  // the registry's list
    a->Visit(Count{"max_evaluations", &max_evaluations, 1, 1000000,
                   "simulations per start (auto: per basin), finite-difference points included "
                   "(a gradient stencil begun under the cap is completed)", false});
    a->Visit(Count{"samples", &samples, 0, 1000000,
                   "auto: points of the space-filling stage (0: 12 per variable)", false});
    a->Visit(Text{"local", &local,
                  "auto: the NLopt algorithm of the local polish (default LN_BOBYQA, inside AUGLAG; "
                  "e.g. LN_COBYLA)", false});
    a->Visit(Count{"max_iterations", &max_iterations, 0, 100000, "Ipopt iterations", false});
    a->Visit(Quantity{"tol", &tol, kUnit, 1e-12, 1.0,
                      "Ipopt tol; NLopt relative tolerance on f and x", false});
    a->Visit(Quantity{"constraint_tol", &constraint_tol, kUnit, 0.0, 1.0,
                      "a point is feasible when every scaled constraint is <= this", false});
    a->Visit(Quantity{"fd_step", &fd_step, kUnit, 1e-8, 0.1,
                      "central-difference step as a fraction of (upper - lower)", false});
    a->Visit(Count{"starts", &starts, 0, 1000,
                   "multi-start: the initial point plus starts-1 seeded Latin-hypercube points "
                   "(auto: the distinct basins raced, up to 3 of them refined); 0: the solver's default (1; auto: 8)",
                   false});
    a->Visit(Count{"seed", &seed, 0, 1000000000, "seed of the multi-start points", false});
    a->Visit(Quantity{"min_knot_gap_s", &min_knot_gap, kUnit, 1e-6, 1.0,
                      "free knot times keep at least this gap to their neighbours", false});
    a->Visit(Choice{"gradients", &gradients, {"exact", "finite_difference"},
                    "gradients for ipopt and the LD_ algorithms: exact (CVODES sensitivities; "
                    "central differences where a metric is not differentiable) or "
                    "finite_difference (central, fd_step)", false});
  }
};

struct ProblemFile {
  std::string name;
  std::string scenario;
  std::vector<OperatingPoint> operating_points;
  std::vector<FreeVariable> variables;
  std::vector<ObjectiveTerm> objective;
  std::vector<MetricConstraint> constraints;
  SolverSection solver;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "problem name"});
    a->Visit(Text{"scenario", &scenario, "base scenario file, relative to this file"});
    a->Visit(NestedList<OperatingPoint>{"operating_points", &operating_points,
                                        "operating points sharing the calibration", false});
    a->Visit(NestedList<FreeVariable>{"variables", &variables, "free variables"});
    a->Visit(NestedList<ObjectiveTerm>{"objective", &objective, "weighted sum of metrics"});
    a->Visit(NestedList<MetricConstraint>{"constraints", &constraints,
                                          "limits on metrics", false});
    a->Visit(Nested<SolverSection>{"solver", &solver, "solver and stopping options", false});
  }
  void Validate(const std::string& where) const;
};

}  // namespace wedgeshift
