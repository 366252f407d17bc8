// wedgeshift.fit(problem, out, ...): a parameter fit to logs as `wedgeshift fit` runs it
// (calib/: LoadFitProblem, PrepareFit, RunFit, WriteFitOutputs), with the GIL released while
// Ceres and the simulations run; returns summary.json as a dict.
#include <string>

#include <pybind11/pybind11.h>

#include "calib/fit.h"
#include "calib/fit_model.h"
#include "calib/fit_output.h"
#include "calib/fit_problem.h"
#include "core/common/error.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace wedgeshift::python {

void BindCalib(py::module_& m) {
  m.def(
      "fit",
      [](const std::string& problem, const std::string& out, int threads, int max_iterations) {
        if (threads < 0) throw InputError("fit: threads " + std::to_string(threads) + " is below 0");
        if (max_iterations < 0)
          throw InputError("fit: max_iterations " + std::to_string(max_iterations) + " is below 0");
        std::string summary, dir;
        {
          py::gil_scoped_release free;
          FitProblem p = LoadFitProblem(problem);
          if (threads > 0) p.solver.threads = threads;
          if (max_iterations > 0) p.solver.max_iterations = max_iterations;
          dir = out.empty() ? "runs/fit_" + p.name : out;  // as the CLI
          const PreparedFit fit = PrepareFit(p);
          const FitResult r = RunFit(fit);
          WriteFitOutputs(fit, r, dir);
          summary = SummaryJson(fit, r);
        }
        py::dict d = py::module_::import("json").attr("loads")(summary);
        d["out_dir"] = dir;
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
