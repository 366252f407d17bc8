#pragma once
// The per-point calibration of a study (issue 9: "each design judged with its own best
// calibration"): binds the study evaluator's CalibrationHook (studies/evaluator.h) to an
// optim/ problem file. Per study point and scenario, the point's scenario (the design
// variables already set) becomes the problem's base scenario, the solver runs single-threaded
// inside the study worker (jobs 1: the result depends on the point alone, so --jobs and MPI
// ranks agree bit for bit), and the best calibration is left in the scenario for the study's
// own simulation. Its own library (wedgeshift_studies_nested) so that wedgeshift_studies stays
// free of Ipopt/MUMPS, whose libmpiseq must come after the studies' MPI in the link line.
#include "studies/evaluator.h"
#include "studies/study_spec.h"

namespace wedgeshift {

// Loads and checks spec.calibration.problem (relative to the study file) against every base
// scenario of the study: the free variables resolve, the metrics exist, the solver is known.
// Throws InputError "<study file>: calibration.problem: <problem file>: <key>: ...".
// Not for problems with operating_points (the study's scenarios are the operating points).
CalibrationHook MakeNestedCalibration(const StudySpec& spec,
                                      const std::vector<Scenario>& base_scenarios);

// 1 converged, 0 stopped at the evaluation cap (or iteration/time limit), -1 failed.
double CalibrationStatusCode(const std::string& status);

}  // namespace wedgeshift
