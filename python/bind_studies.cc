// wedgeshift.study(file, out, jobs, restart): a design trade study as `wedgeshift study` runs it
// on threads (studies/study_runner.h), with the GIL released; returns the summary as a dict.
#include <iostream>
#include <string>

#include <pybind11/pybind11.h>

#include "core/common/error.h"
#include "python/bindings.h"
#include "io/progress.h"
#include "studies/study_runner.h"

namespace py = pybind11;

namespace wedgeshift::python {

void BindStudies(py::module_& m) {
  m.def(
      "study",
      [](const std::string& file, const std::string& out, int jobs, bool restart, bool verbose) {
        if (jobs < 1) throw InputError("study: jobs " + std::to_string(jobs) + " is below 1");
        StudyOptions opt;
        opt.study_file = file;
        opt.out_dir = out;
        opt.jobs = jobs;
        opt.restart = restart;
        // The CLI's progress and summary lines on stderr, when asked.
        if (verbose) opt.observer = TerminalObserver("study", "points", &std::cerr, 5.0);
        StudySummary s;
        std::string name;
        {
          py::gil_scoped_release free;
          s = RunStudy(opt);
          name = s.name;
        }
        py::dict d;
        d["name"] = name;
        d["out_dir"] = out;
        d["total"] = s.total;
        d["done_before"] = s.done_before;
        d["evaluated"] = s.evaluated;
        d["failed"] = s.failed;
        d["infeasible"] = s.infeasible;
        d["wall_s"] = s.wall_s;
        return d;
      },
      py::arg("file"), py::arg("out"), py::arg("jobs") = 1, py::arg("restart") = false,
      py::arg("verbose") = false,
      "Runs the study FILE into folder OUT (resumes what OUT/results.sqlite holds; restart=True "
      "starts again) on `jobs` threads and writes results.csv, pareto.csv, sensitivity.csv and "
      "report.html there, as `wedgeshift study`. Returns {name, out_dir, total, done_before, "
      "evaluated, failed, infeasible, wall_s}.");
}

}  // namespace wedgeshift::python
