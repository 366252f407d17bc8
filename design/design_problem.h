#pragma once
// The actuator design problem file (YAML, data/design/*.yaml; issue 10), read by the strict
// reader of io/yaml_archive.h (unknown keys, types and ranges give one-line errors naming
// the file and the key):
//
//   name: actuator_alpha_n
//   variables:              # design variables: keys of the dual-wedge hardware (the actuator
//     - {parameter: alpha_deg, lower: 7, upper: 14}        # data file), set on every wedge
//     - {parameter: n, lower: 100, upper: 240}             # actuator of every shift
//     - {parameter: clutch.N_interfaces, lower: 6, upper: 10, integer: true}
//   paper: {alpha_deg: 10, n: 164}      # the reference design (others: the scenarios' values)
//   shifts:                 # each with its own calibration, optimised per design
//     - {name: up12_50pct, problem: ../optim/upshift_1_2_slope_a.yaml}
//     - {name: up12_15pct, problem: ../optim/upshift_1_2_15pct.yaml,
//        scenario: ../scenarios/g_shift_only_1_2_15pct.yaml}   # replaces the problem's scenario
//   friction:               # ONE calibration per shift serves every case
//     cases: [{mu_factor: 0.8}, {mu_factor: 1.0}, {mu_factor: 1.2}]   # or sampled: {...}
//     aggregation: worst    # or mean_sd (mean + k_sigma · standard deviation)
//   constraints: {self_locking_margin_min: 0.05, self_locking_mu_factor: 1.2}
//   objective:              # Σ weight · metric / reference over the design metrics
//     - {metric: shift_time_s, reference: 2.5, weight: 1}
//   solver: {global: GN_DIRECT_L, global_evaluations: 24, local: LN_COBYLA, ...}
//     (global: sampled, sampler: sobol|lhs, sampler_seed: 1 -- one parallel batch of designs)
//
// Units: bounds in the hardware key's unit (the suffix of its name, alpha_deg -> degrees);
// design metrics (DesignMetricNames) in theirs. Every number with a dimension says it in its key.
#include <cmath>
#include <string>
#include <vector>

#include "core/common/field.h"
#include "core/common/sampler_registry.h"
#include "optim/solver.h"

namespace wedgeshift {

struct DesignVariable {
  std::string parameter;       // dual-wedge hardware key (`wedgeshift params` under hardware.)
  double lower = 0.0, upper = 0.0;
  bool integer = false;        // an integer count (clutch.N_interfaces): rounded, see README
  std::vector<std::string> clutches;  // only the actuators of these clutches (default: all)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"parameter", &parameter,
                  "dual-wedge hardware key, e.g. alpha_deg, n, K_t_Nm_per_A, R_wb_m, "
                  "k_wp_N_per_m, I_max_A, clutch.N_interfaces"});
    a->Visit(Quantity{"lower", &lower, kUnit, -1e9, 1e9, "lower bound, in the key's unit"});
    a->Visit(Quantity{"upper", &upper, kUnit, -1e9, 1e9, "upper bound, in the key's unit"});
    a->Visit(Flag{"integer", &integer, "an integer count (rounded to the nearest integer)"});
    a->Visit(TextList{"clutches", &clutches,
                      "set only on the actuators of these clutches (default: every one)", false});
  }
};

// The reference design the optimum is compared with (the paper's α = 10°, n = 164).
struct PaperDesign {
  double alpha_deg = 10.0;
  double n = 164.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"alpha_deg", &alpha_deg, kUnit, 0.1, 89.0, "paper wedge angle", false});
    a->Visit(Quantity{"n", &n, kUnit, 1.0, 10000.0, "paper worm ratio", false});
  }
};

struct DesignShift {
  std::string name;
  std::string problem;   // optim/ problem file (calibration variables, objective, constraints)
  std::string scenario;  // optional: replaces the problem file's scenario
  int max_evaluations = 0;  // 0: solver.inner_evaluations

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "shift name (folder under calibrations/, column prefix)"});
    a->Visit(Text{"problem", &problem, "calibration problem file (data/optim/*.yaml), relative "
                                       "to this file"});
    a->Visit(Text{"scenario", &scenario, "scenario replacing the problem's (relative to this "
                                         "file)", false});
    a->Visit(Count{"max_evaluations", &max_evaluations, 0, 100000,
                   "inner calibration budget for this shift (0: solver.inner_evaluations)", false});
  }
};

// One friction case: μ_s and μ_k of every wedge actuator's clutch scaled.
struct FrictionCase {
  double mu_factor = 1.0;     // both, unless the two below are given
  double mu_s_factor = std::nan("");
  double mu_k_factor = std::nan("");
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"mu_factor", &mu_factor, kUnit, 0.1, 5.0, "factor on mu_s and mu_k", false});
    a->Visit(Quantity{"mu_s_factor", &mu_s_factor, kUnit, 0.1, 5.0, "factor on mu_s", false});
    a->Visit(Quantity{"mu_k_factor", &mu_k_factor, kUnit, 0.1, 5.0, "factor on mu_k", false});
  }
  double s() const { return std::isnan(mu_s_factor) ? mu_factor : mu_s_factor; }
  double k() const { return std::isnan(mu_k_factor) ? mu_factor : mu_k_factor; }
};

// Sampled cases instead of listed ones: `samples` factors 1 + spread·u, u uniform in [-1, 1]
// (seeded), the same factor on μ_s and μ_k; the nominal case is always included.
struct FrictionSampling {
  int samples = 0;
  double spread = 0.2;
  int seed = 1;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Count{"samples", &samples, 0, 100, "sampled friction factors besides nominal", false});
    a->Visit(Quantity{"spread", &spread, kUnit, 0.0, 0.9, "half-width of the factor range", false});
    a->Visit(Count{"seed", &seed, 0, 1000000000, "seed of the samples", false});
  }
};

struct FrictionSection {
  std::vector<FrictionCase> cases;
  FrictionSampling sampled;
  std::string aggregation = "worst";
  double k_sigma = 1.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(NestedList<FrictionCase>{"cases", &cases, "listed friction cases", false});
    a->Visit(Nested<FrictionSampling>{"sampled", &sampled, "sampled friction cases", false});
    a->Visit(Choice{"aggregation", &aggregation, {"worst", "mean_sd"},
                    "worst case, or mean + k_sigma * standard deviation over the cases", false});
    a->Visit(Quantity{"k_sigma", &k_sigma, kUnit, 0.0, 10.0, "k of mean + k sigma", false});
  }
  // The cases the file describes (listed, or nominal + sampled; default: 0.8, 1, 1.2).
  std::vector<FrictionCase> Cases() const;
};

struct DesignConstraints {
  double self_locking_margin_min = 0.05;  // relative margin (R_wb tanα − μ R_cp)/(μ R_cp)
  double self_locking_mu_factor = 1.2;    // ... at μ_s times this (MODEL.md §1)
  bool peak_current = true;               // every case: peak |I| <= the hardware's I_max
  bool reaction_held = true;              // every case: the new gear's brake holds on its slope
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Quantity{"self_locking_margin_min", &self_locking_margin_min, kUnit, -1.0, 10.0,
                      "least relative self-locking margin (MODEL.md §1) at the factor below",
                      false});
    a->Visit(Quantity{"self_locking_mu_factor", &self_locking_mu_factor, kUnit, 0.1, 5.0,
                      "mu_s factor of the self-locking check (1.2: mu_s + 20 %)", false});
    a->Visit(Flag{"peak_current", &peak_current, "peak current <= I_max_A in every case"});
    a->Visit(Flag{"reaction_held", &reaction_held,
                  "the new gear's dual-wedge brakes hold its reaction on their rule slope"});
  }
};

struct DesignObjectiveTerm {
  std::string metric;
  double reference = 1.0;
  double weight = 1.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"metric", &metric, "design metric: shift_time_s, electrical_energy_J, "
                                     "calibration_objective, negative_margin_rel"});
    a->Visit(Quantity{"reference", &reference, kUnit, 1e-12, 1e12,
                      "value of the metric that counts as one unit (metric's unit)"});
    a->Visit(Quantity{"weight", &weight, kUnit, 0.0, 1e6, "term = weight * metric / reference",
                      false});
  }
};

struct ParetoSection {
  int energy_levels = 3;      // ε levels on the electrical energy
  int margin_levels = 2;      // ε levels on the self-locking margin
  int polish_evaluations = 4; // local evaluations per ε point (0: the archive only)
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Count{"energy_levels", &energy_levels, 0, 50, "epsilon levels on the energy", false});
    a->Visit(Count{"margin_levels", &margin_levels, 1, 20, "epsilon levels on the margin", false});
    a->Visit(Count{"polish_evaluations", &polish_evaluations, 0, 1000,
                   "designs evaluated per epsilon point by the local solver", false});
  }
};

// The NLopt algorithms of the design's outer stages, listed once (the file's allowed values and
// SolveDesign's check): derivative-free, as a design has no gradients; each runs on optim's
// NLopt back end (optim/nlopt_solver.h), a penalty where it takes no constraints.
inline const std::vector<std::string>& DesignGlobalAlgorithms() {
  static const std::vector<std::string> names = {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"};
  return names;
}
inline const std::vector<std::string>& DesignLocalAlgorithms() {
  static const std::vector<std::string> names = {"LN_COBYLA", "LN_BOBYQA"};
  return names;
}

// solver.inner's doc: the solver registry's nestable back ends (optim/solver_backend.h).
inline const char* InnerSolverDoc() {
  static const std::string doc =
      "calibration solver per shift: " + SolverNamesHelp(/*nested_only=*/true);
  return doc.c_str();
}

// solver.sampler's doc: the sampler registry's space-filling kinds (core/common/sampler_registry.h).
inline const char* SampledDoc() {
  static const std::string doc = [] {
    std::string s = "global: sampled: a space-filling batch with the kind's defaults: ";
    for (const std::string& k : SamplerKindNames(/*batch_only=*/true))
      s += (k == SamplerKindNames(true).front() ? "" : ", ") + k + " (" +
           FindSamplerKind(k)->title + ")";
    return s;
  }();
  return doc.c_str();
}

struct DesignSolverSection {
  std::string global = "GN_DIRECT_L";
  int global_evaluations = 24;
  std::string sampler = "sobol";  // global: sampled
  int sampler_seed = 1;
  std::string local = "LN_COBYLA";
  int local_evaluations = 12;
  std::string inner = "nlopt:LN_BOBYQA";
  int inner_evaluations = 15;
  double constraint_tol = 1e-6;
  double penalty = 100.0;  // objective + penalty · Σ violations, for algorithms without constraints
  template <class Archive>
  void Serialize(Archive* a) {
    std::vector<std::string> globals = {"sampled"};
    globals.insert(globals.end(), DesignGlobalAlgorithms().begin(), DesignGlobalAlgorithms().end());
    globals.push_back("none");
    std::vector<std::string> locals = DesignLocalAlgorithms();
    locals.push_back("none");
    a->Visit(Choice{"global", &global, globals,
                    "global stage: sampled (a batch of designs evaluated in parallel, threads or "
                    "MPI ranks) or NLopt (one design at a time)", false});
    a->Visit(Count{"global_evaluations", &global_evaluations, 0, 100000,
                   "designs evaluated by the global stage (sampled: the batch size)", false});
    a->Visit(Choice{"sampler", &sampler, SamplerKindNames(/*batch_only=*/true), SampledDoc(),
                    false});
    a->Visit(Count{"sampler_seed", &sampler_seed, 0, 1000000000,
                   "global: sampled: the sampler's seed", false});
    a->Visit(Choice{"local", &local, locals,
                    "local polish (NLopt) from the best global design", false});
    a->Visit(Count{"local_evaluations", &local_evaluations, 0, 100000,
                   "designs evaluated by the local polish", false});
    a->Visit(Text{"inner", &inner, InnerSolverDoc(), false});
    a->Visit(Count{"inner_evaluations", &inner_evaluations, 1, 100000,
                   "calibration evaluations per shift and design (each runs every case)", false});
    a->Visit(Quantity{"constraint_tol", &constraint_tol, kUnit, 0.0, 1.0,
                      "a design is feasible when every scaled constraint is <= this", false});
    a->Visit(Quantity{"penalty", &penalty, kUnit, 0.0, 1e9,
                      "penalty weight for algorithms without constraints (DIRECT_L, CRS2, "
                      "BOBYQA)", false});
  }
};

struct DesignProblemFile {
  std::string name;
  std::vector<DesignVariable> variables;
  PaperDesign paper;
  std::vector<DesignShift> shifts;
  FrictionSection friction;
  DesignConstraints constraints;
  std::vector<DesignObjectiveTerm> objective;
  ParetoSection pareto;
  DesignSolverSection solver;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Text{"name", &name, "problem name"});
    a->Visit(NestedList<DesignVariable>{"variables", &variables, "design variables"});
    a->Visit(Nested<PaperDesign>{"paper", &paper, "the reference (paper) design", false});
    a->Visit(NestedList<DesignShift>{"shifts", &shifts, "shifts, each with its calibration"});
    a->Visit(Nested<FrictionSection>{"friction", &friction, "friction cases", false});
    a->Visit(Nested<DesignConstraints>{"constraints", &constraints, "design constraints", false});
    a->Visit(NestedList<DesignObjectiveTerm>{"objective", &objective, "weighted design metrics"});
    a->Visit(Nested<ParetoSection>{"pareto", &pareto, "epsilon-constraint sweep", false});
    a->Visit(Nested<DesignSolverSection>{"solver", &solver, "outer and inner solvers", false});
  }
};

// The design metrics an objective term or the Pareto front can name, with their meaning.
const std::vector<std::string>& DesignMetricNames();

// Reads and checks a design problem: the strict reader, then the cross-field rules (bounds
// ordered, integers on integer bounds, metrics known, shifts named once). Scenario and problem
// files are opened by the model (design_model.h). Throws InputError "<file>: <key>: ...".
DesignProblemFile LoadDesignProblemFile(const std::string& path);

}  // namespace wedgeshift
