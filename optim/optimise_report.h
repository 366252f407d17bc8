#pragma once
// report.html of `wedgeshift optimise`: the run folders of the initial and the optimised
// calibration (DIR/runs/before*, DIR/runs/after*), overlaid in the paper's panels by the HTML
// report of io/html_report.h, plus the convergence history and the objective/constraint
// table.
#include <string>
#include <vector>

#include "optim/shift_problem.h"
#include "optim/solver.h"

namespace wedgeshift {

void WriteOptimiseReport(const std::string& dir, const ShiftProblem& problem,
                         const std::vector<ShiftProblem::Detail>& before,
                         const std::vector<ShiftProblem::Detail>& after, const OptimResult& r);

}  // namespace wedgeshift
