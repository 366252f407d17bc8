// wedgeshift.optimise(problem, out, ...): a shift-calibration optimisation as `wedgeshift
// optimise` runs it (optim/optimise_job.h: RunShiftOptimisation), with the GIL released while
// the solver and the simulations run; returns the job's summary as a dict.
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <pybind11/pybind11.h>

#include "optim/optimise_job.h"
#include "core/common/error.h"
#include "optim/shift_problem.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace wedgeshift::python {

void BindOptim(py::module_& m) {
  m.def(
      "optimise",
      [](const std::string& problem, const std::string& out, const std::string& solver,
         int max_evaluations, int starts, int jobs, bool fresh, const std::string& gradients) {
        for (const auto& [name, v] : {std::pair<const char*, int>{"max_evaluations", max_evaluations},
                                      {"starts", starts}, {"jobs", jobs}})
          if (v < 0) throw InputError(std::string("optimise: ") + name + " " + std::to_string(v) + " is below 0");
        ShiftOptimisationOptions a;
        a.problem = problem;
        a.out_dir = out;
        a.solver = solver;
        a.max_evaluations = max_evaluations;
        a.starts = starts;
        a.jobs = jobs;
        a.fresh = fresh;
        a.gradients = gradients;  // checked by Optimise (InputError naming the allowed ones)
        std::string summary, dir;
        {
          py::gil_scoped_release free;
          TuneAllocatorForManyRuns();
          const ShiftOptimisationSummary oc = RunShiftOptimisation(a);
          dir = oc.dir;
          summary = oc.summary_json;
        }
        py::dict d = py::module_::import("json").attr("loads")(summary);
        d["out_dir"] = dir;
        return d;
      },
      py::arg("problem"), py::arg("out") = "", py::arg("solver") = "",
      py::arg("max_evaluations") = 0, py::arg("starts") = 0, py::arg("jobs") = 0,
      py::arg("fresh") = false, py::arg("gradients") = "",
      "Optimises the shift calibration of the problem file PROBLEM (data/optim/*.yaml), as "
      "`wedgeshift optimise`, and writes calibration.yaml, scenario.yaml, calibration.dcm, "
      "history.csv, summary.json, report.html and evaluations.csv to OUT (default "
      "runs/optim/<name>; a rerun resumes from OUT.evaluations.csv unless fresh=True). solver "
      "('ipopt' or 'nlopt:ALGORITHM'), max_evaluations, starts and jobs override the file "
      "(0 / '': the file's; jobs 0: every core); gradients 'exact' or 'finite_difference' "
      "overrides solver.gradients. Returns summary.json as a dict (status, "
      "feasible, objective before/after, variables, constraints, operating points) plus out_dir.");
}

}  // namespace wedgeshift::python
