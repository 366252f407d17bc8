// Scenario, Parameter and Result: load a scenario with overrides (the strings of --set), set
// parameters by resolved reference (core/common/parameter_path.h), simulate with the GIL
// released, and read the trajectory as NumPy arrays and the metrics as a dict.
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "io/overrides.h"
#include "io/scenario_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace wedgeshift::python {

namespace {

// A scenario as loaded from its file (kept for messages, as the CLI names it).
struct LoadedScenario {
  std::string file;
  Scenario scenario;
};

// `set` as a list of "path=value" strings (exactly --set) or a dict {path: value}; numbers
// are written exactly (%.17g), booleans as true/false, anything else as its str().
Overrides ToOverrides(const py::object& set) {
  Overrides o;
  if (set.is_none()) return o;
  if (py::isinstance<py::dict>(set)) {
    for (const auto& kv : set.cast<py::dict>()) {
      const std::string path = py::str(kv.first);
      const py::handle v = kv.second;
      if (py::isinstance<py::bool_>(v))
        o.Set(path, v.cast<bool>() ? std::string("true") : std::string("false"));
      else if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))
        o.Set(path, v.cast<double>());
      else
        o.Set(path, std::string(py::str(v)));
    }
    return o;
  }
  if (py::isinstance<py::str>(set))
    throw InputError("set: expected a list of 'path=value' strings or a dict, not one string");
  return Overrides::Parse(set.cast<std::vector<std::string>>());
}

LoadedScenario Load(const std::string& file, const py::object& set) {
  LoadedScenario s;
  s.file = file;
  const Overrides overrides = ToOverrides(set);
  py::gil_scoped_release free;  // YAML parsing and checks need no Python
  LoadScenarioFile(file, &s.scenario, overrides);
  return s;
}

// What Python sees of a SimulateOutcome: plain Python objects, built once.
struct PyResult {
  bool ok = true;
  std::string error;
  std::string scenario;
  double wall_time_s = 0.0;
  py::list columns;
  py::dict trajectory;  // column name -> 1-D float64 array
  py::dict metrics;     // dotted key -> float
  py::dict stats;       // solver counters
  py::list events;      // dicts {time_s, actuator, what, value}
};

PyResult ToPython(const SimulateOutcome& out) {
  const SimResult& r = out.result;
  PyResult p;
  p.ok = out.ok();
  p.error = out.error;
  p.scenario = r.scenario;
  p.wall_time_s = r.wall_time_s;
  const Trajectory& t = r.trajectory;
  const py::ssize_t n = static_cast<py::ssize_t>(t.rows.size());
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    py::array_t<double> a(n);
    double* d = a.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) d[i] = t.rows[i][c];
    p.columns.append(t.columns[c]);
    p.trajectory[py::str(t.columns[c])] = std::move(a);
  }
  for (const Metric& m : r.metrics) p.metrics[py::str(m.key)] = m.value;
  const SolverStats& s = r.stats;
  for (const auto& [key, v] : std::vector<std::pair<const char*, long>>{
           {"steps", s.steps}, {"rhs_evals", s.rhs_evals}, {"jac_evals", s.jac_evals},
           {"root_evals", s.root_evals}, {"nonlinear_iters", s.nonlinear_iters},
           {"error_test_failures", s.error_test_failures},
           {"convergence_failures", s.convergence_failures}, {"events", s.events},
           {"restarts", s.restarts}})
    p.stats[key] = v;
  for (const ModelEvent& e : r.events) {
    py::dict d;
    d["time_s"] = e.time_s;
    d["actuator"] = e.actuator;
    d["what"] = e.what;
    d["value"] = e.value;
    p.events.append(std::move(d));
  }
  return p;
}

PyResult Run(const LoadedScenario& s, bool keep_rows, bool check) {
  SimulateOutcome out;
  {
    py::gil_scoped_release free;  // other Python threads run while the core integrates
    SimulateOptions options;
    options.keep_rows = keep_rows;
    try {
      out = Simulate(s.scenario, options);
    } catch (const InputError& e) {
      throw InputError(s.file + ": " + e.what());  // as `wedgeshift simulate` says it
    }
  }
  if (check && !out.ok()) throw SimulationError(out.error);
  return ToPython(out);
}

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<ParameterRef>(m, "Parameter",
                           "One real parameter of a scenario, resolved once (Scenario.parameter); "
                           "setting `value` is cheap and range-checked. Valid while its "
                           "Scenario lives.")
      .def_readonly("path", &ParameterRef::path)
      .def_property(
          "value", &ParameterRef::GetInKeyUnits,
          [](const ParameterRef& p, double v) { p.SetInKeyUnits(v); },
          "value in the key's units (deg for alpha_deg); InputError outside [min, max]")
      .def_property_readonly("si_value", [](const ParameterRef& p) { return *p.value; },
                             "value in SI units, as the model uses it")
      .def_readonly("min", &ParameterRef::min)
      .def_readonly("max", &ParameterRef::max)
      .def_readonly("unit", &ParameterRef::unit)
      .def_readonly("doc", &ParameterRef::doc)
      .def("__repr__", [](const ParameterRef& p) {
        return "<wedgeshift.Parameter " + p.path + " = " + FormatNumber(p.GetInKeyUnits()) +
               (p.unit.empty() ? "" : " " + p.unit) + ">";
      });

  py::class_<PyResult>(m, "Result", "A simulation: trajectory, metrics, solver counters, events.")
      .def_readonly("ok", &PyResult::ok, "False when the run failed part-way (check=False)")
      .def_readonly("error", &PyResult::error, "why the run failed; '' when ok")
      .def_readonly("scenario", &PyResult::scenario)
      .def_readonly("wall_time_s", &PyResult::wall_time_s)
      .def_readonly("columns", &PyResult::columns, "column names, time_s first")
      .def_readonly("trajectory", &PyResult::trajectory,
                    "dict: column name -> numpy array (one element per sample)")
      .def_readonly("metrics", &PyResult::metrics,
                    "dict: dotted key (as in metrics.json) -> float")
      .def_readonly("stats", &PyResult::stats, "dict of solver counters (steps, rhs_evals, ...)")
      .def_readonly("events", &PyResult::events, "list of dicts: time_s, actuator, what, value")
      .def("__repr__", [](const PyResult& r) {
        return "<wedgeshift.Result " + r.scenario + (r.ok ? " ok" : " FAILED") + ", " +
               std::to_string(py::len(r.columns)) + " columns, " +
               std::to_string(py::len(r.metrics)) + " metrics>";
      });

  py::class_<LoadedScenario>(m, "Scenario",
                             "A scenario loaded from its YAML file with overrides. Simulate it, "
                             "or change parameters first.")
      .def(py::init(&Load), py::arg("file"), py::arg("set") = py::none(),
           "Loads FILE (derived files too); `set`: ['path=value', ...] as with --set, or a "
           "dict {path: value}")
      .def_readonly("file", &LoadedScenario::file)
      .def_property_readonly("name", [](const LoadedScenario& s) { return s.scenario.name; })
      .def_property_readonly("kind", [](const LoadedScenario& s) { return s.scenario.kind; })
      .def_property_readonly("t_end_s", [](const LoadedScenario& s) { return s.scenario.t_end; })
      .def(
          "parameters",
          [](LoadedScenario& s, bool all) {
            return all ? ListAllParameters(&s.scenario) : ListParameters(&s.scenario);
          },
          py::arg("all") = true,
          "every real parameter path `set` and parameter() accept (Series elements, grid cells, "
          "profile knots, named elements), as `wedgeshift params` lists them; all=False: the "
          "scalar keys only")
      .def(
          "parameter",
          [](LoadedScenario& s, const std::string& path) {
            return ResolveParameter(&s.scenario, path);
          },
          py::arg("path"), py::keep_alive<0, 1>(),
          "resolves PATH once; set .value many times (InputError naming the nearest paths "
          "for an unknown one)")
      .def(
          "get",
          [](LoadedScenario& s, const std::string& path) {
            return ResolveParameter(&s.scenario, path).GetInKeyUnits();
          },
          py::arg("path"), "value of PATH in key units")
      .def(
          "set",
          [](LoadedScenario& s, const std::string& path, double v) {
            ResolveParameter(&s.scenario, path).SetInKeyUnits(v);
          },
          py::arg("path"), py::arg("value"), "sets PATH (key units, range-checked)")
      .def("copy", [](const LoadedScenario& s) { return s; },
           "an independent copy (e.g. one per thread)")
      .def("simulate", &Run, py::arg("keep_rows") = true, py::arg("check") = true,
           "runs the scenario with the GIL released. keep_rows=False: metrics only. "
           "check=True raises SimulationError when the run fails; check=False returns the "
           "partial Result with ok False")
      .def("__repr__", [](const LoadedScenario& s) {
        return "<wedgeshift.Scenario " + s.scenario.name + " from " + s.file + ">";
      });

  m.def("load", &Load, py::arg("file"), py::arg("set") = py::none(),
        "wedgeshift.Scenario(file, set)");
  m.def(
      "simulate",
      [](const std::string& file, const py::object& set, bool keep_rows, bool check) {
        return Run(Load(file, set), keep_rows, check);
      },
      py::arg("file"), py::arg("set") = py::none(), py::arg("keep_rows") = true,
      py::arg("check") = true, "load(file, set).simulate(keep_rows, check)");
}

}  // namespace wedgeshift::python
