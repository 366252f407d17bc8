#pragma once
// A design trade study read from a YAML file (data/studies/*.yaml): base scenarios, design or
// uncertain variables by dotted parameter path, a sampler, the outputs to record, objectives
// for the Pareto front, constraints that mark a point infeasible, and the hook for a per-point
// calibration optimisation (optim/). The whole schema is documented in data/studies/README.md.
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/sampler_registry.h"

namespace wedgeshift {

// One base scenario; every point is evaluated on each of them.
struct StudyScenario {
  std::string label;               // column prefix, e.g. "up12_A"
  std::string file;                // scenario YAML, resolved against the study file's folder
  std::vector<std::string> sets;   // "path=value" overrides applied on load (as --set)
};

// How a variable's unit coordinate u in [0, 1) becomes a value.
struct StudyVariable {
  std::string name;                 // column name, e.g. "alpha_deg"
  std::vector<std::string> paths;   // parameter paths (`wedgeshift params`) set to the value
  std::string apply = "value";      // "value": the path takes the value; "factor": base * value
  // Exactly one of: range, levels, distribution.
  std::string kind;                 // "range" | "levels" | "distribution"
  double min = 0, max = 0;          // range bounds; truncation bounds of a distribution
  std::string scale = "linear";     // range: "linear" | "log"
  std::vector<double> levels;       // levels
  std::string distribution;         // "uniform" | "normal" | "truncated_normal"
  double mean = 0, sd = 0;          // normal, truncated_normal
  bool integer = false;             // levels only: the paths are integer counts
};

// Bound checked when the study file is read (issue 21 §3): the design's points (a grid's
// product of levels; Morris' r (d + 1); Saltelli's N (d + 2); SamplerKind::size). The points
// of a maximin Latin hypercube: kMaxMaximinPoints (core/common/sampler_registry.h).
constexpr long kMaxStudyPoints = 1000000;

// The `sampler:` section: a kind of the sampler registry and its settings
// (core/common/sampler_registry.h, where the kinds and their options are described once).
using StudySampler = SamplerSettings;

struct StudyObjective {
  std::string output;  // a column: "<label>.<output>"
  std::string sense;   // "min" | "max"
};

struct StudyConstraint {
  std::string output;           // a column
  bool has_min = false, has_max = false;
  double min = 0, max = 0;
};

// Per-point calibration (optim/): each design judged with its own best calibration.
struct StudyCalibration {
  bool enabled = false;
  std::string problem;  // optim problem file, resolved against the study file's folder
  std::string solver;   // "" = the problem file's solver.name (prefer nlopt:*: Ipopt is serialised)
  int max_evaluations = 0;  // 0 = the problem file's solver.max_evaluations
  // Extra output columns per scenario, "<label>.<name>", after the outputs' columns.
  static std::vector<std::string> OutputNames();
};

struct StudySpec {
  std::string file;   // as given (messages)
  std::string dir;    // folder of the file
  std::string text;   // the file's bytes (hashed, stored in results.sqlite)
  std::string name;
  std::vector<StudyScenario> scenarios;
  std::vector<StudyVariable> variables;
  StudySampler sampler;
  std::vector<std::string> outputs;  // per-scenario output names (metrics, statics.*, sum.*)
  double statics_mu_factor = 1.0;    // statics.* margins at mu_s * this factor
  std::vector<StudyObjective> objectives;
  std::vector<StudyConstraint> constraints;
  StudyCalibration calibration;

  // "<label>.<output>" for each scenario and output, in that order.
  std::vector<std::string> OutputColumns() const;
  std::vector<std::string> InputColumns() const;
};

// Parses and checks a study file. Throws InputError "<file>: <key>: <problem>" on one line.
// Scenario files are not opened here (the evaluator does that).
StudySpec LoadStudyFile(const std::string& path);
// Same, from text held in memory (the copy kept in results.sqlite); `file` names it.
StudySpec ParseStudyText(const std::string& text, const std::string& file);

// What the sampler sees of the variables: a `levels` variable's own count (0 for the others:
// a grid takes sampler.grid_levels), end points on a grid for a range.
SamplerGrid SamplerGridOf(const StudySpec& spec);

}  // namespace wedgeshift
