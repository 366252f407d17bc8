#include "studies/nested/nested_calibration.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "core/common/error.h"
#include "optim/shift_problem.h"
#include "optim/nlopt_solver.h"
#include "optim/solver.h"

namespace wedgeshift {
namespace {

struct NestedProblem {
  ProblemFile pf;
  std::string file;  // the problem file as resolved (messages)
  OptimOptions options;
};

bool Has(const std::string& s, const char* w) { return s.find(w) != std::string::npos; }

}  // namespace

double CalibrationStatusCode(const std::string& status) {
  if (Has(status, "FAILURE") || Has(status, "Error") || Has(status, "Failed") ||
      Has(status, "Infeasible") || Has(status, "Invalid"))
    return -1;
  if (Has(status, "MAXEVAL") || Has(status, "MAXTIME") || Has(status, "Maximum_")) return 0;
  return 1;
}

CalibrationHook MakeNestedCalibration(const StudySpec& spec,
                                      const std::vector<Scenario>& base_scenarios) {
  const StudyCalibration& cal = spec.calibration;
  const std::string where = spec.file + ": calibration.problem";
  auto n = std::make_shared<NestedProblem>();
  n->file = cal.problem.empty() || cal.problem[0] == '/' || spec.dir.empty()
                ? cal.problem
                : (std::filesystem::path(spec.dir) / cal.problem).lexically_normal().string();
  try {
    n->pf = LoadProblemFile(n->file);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  if (!n->pf.operating_points.empty())
    throw InputError(where + ": " + n->file +
                     ": operating_points: not allowed in a study's calibration problem (the "
                     "study's scenarios are its operating points); remove them");
  OptimOptions& o = n->options;
  o = OptimOptionsOf(n->pf.solver);
  if (!cal.solver.empty()) o.solver = cal.solver;
  if (cal.max_evaluations > 0) o.max_evaluations = static_cast<std::size_t>(cal.max_evaluations);
  CheckSolverNameAt(spec.file + ": calibration" +
                        (cal.solver.empty() ? ".problem: " + n->file + ": solver.name"
                                            : std::string(".solver")),
                    o.solver);
  // Every base scenario must carry the free variables and produce the metrics.
  for (std::size_t j = 0; j < base_scenarios.size(); ++j) {
    try {
      ShiftProblem p(n->pf, n->file, base_scenarios[j], spec.scenarios[j].label, 1);
      p.CheckMetricNames();
    } catch (const InputError& e) {
      throw InputError(where + ": scenario " + spec.scenarios[j].label + ": " + n->file + ": " +
                       e.what());
    }
  }
  return [n](const StudyCalibration&, const std::string& label, Scenario* sc) {
    CalibrationOutcome out;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.values.assign(StudyCalibration::OutputNames().size(), nan);
    try {
      // jobs = 1: no threads inside the study worker.
      ShiftProblem problem(n->pf, n->file, *sc, label, 1);
      const OptimResult r = Optimise(&problem, n->options);
      out.values[0] = r.value.ok ? r.value.f : nan;
      out.values[1] = r.value0.ok ? r.value0.f : nan;
      out.values[2] = static_cast<double>(r.evaluations);
      out.values[3] = r.feasible ? 1.0 : 0.0;
      out.values[4] = CalibrationStatusCode(r.status);
      if (r.x.size() == problem.num_variables()) *sc = problem.ScenarioAt(r.x, 0);
      if (!r.feasible)
        out.infeasible = (r.infeasible_reason.empty() ? std::string("no feasible calibration")
                                                      : r.infeasible_reason) +
                         " (" + r.status + ", " + std::to_string(r.evaluations) + " evaluations)";
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    return out;
  };
}

}  // namespace wedgeshift
