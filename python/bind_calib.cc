// wedgeshift.fit(problem, out, ...): a parameter fit to logs as `wedgeshift fit` runs it
// (calib/fit_job.h: RunFit), with the GIL released while Ceres and the simulations run;
// returns the summary (summary.json's content, from memory) as a dict.
#include <string>

#include <pybind11/pybind11.h>

#include "calib/fit_job.h"
#include "calib/fit_problem.h"
#include "core/common/error.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace wedgeshift::python {

void BindCalib(py::module_& m) {
  m.def(
      "fit",
      [](const std::string& problem, const std::string& out, int threads, int max_iterations) {
        FitOptions o;
        o.out_dir = out;
        o.threads = threads;
        o.max_iterations = max_iterations;
        o.progress = false;
        FitSummary s;
        {
          py::gil_scoped_release free;
          s = RunFit(o, LoadFitProblem(problem));
        }
        py::dict d = py::module_::import("json").attr("loads")(s.summary_json);
        d["out_dir"] = s.dir;
        return d;
      },
      py::arg("problem"), py::arg("out") = "", py::arg("threads") = 0,
      py::arg("max_iterations") = 0,
      "Fits the parameters of the fit problem file PROBLEM (data/fits/*.yaml) to its logs, as "
      "`wedgeshift fit`, and writes fitted.yaml, summary.json, residuals.csv and report.html to "
      "OUT (default runs/fit_<name>). threads / max_iterations > 0 override the file's solver "
      "settings. Returns summary.json as a dict (values, sigmas, 95 % intervals, correlations, "
      "costs, status) plus out_dir.");
}

}  // namespace wedgeshift::python
