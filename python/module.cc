// The `wedgeshift` Python module (pybind11): scenarios, parameters and simulations from Python
// scripts and notebooks. See README.md "Python" and examples/python_sweep.py.
//
//   import wedgeshift as ws
//   sc = ws.load("data/scenarios/a_shift_only_1_2.yaml", set=["powertrain.throttle=40"])
//   r = sc.simulate()
//   r.trajectory["time_s"], r.metrics["shift.shift_time_s"]
#include <pybind11/pybind11.h>

#include "python/bindings.h"

PYBIND11_MODULE(wedgeshift, m) {
  m.doc() = "wedgeshift: dual-wedge clutch actuator and automatic-transmission simulator";
  wedgeshift::python::BindErrors(m);
  wedgeshift::python::BindSimulation(m);
#ifdef WEDGESHIFT_HAVE_STUDIES
  wedgeshift::python::BindStudies(m);  // python/bind_studies.cc
#endif
  // ---- Where optimise / fit join -----------------------------------------------------------
  // Each is a thin wrapper in its own file (python/bind_optim.cc, bind_calib.cc) declared in
  // bindings.h and called here like BindStudies, e.g.
  //
  //   void BindOptimise(py::module_& m) {
  //     m.def("optimise", [](const std::string& problem_file, ...) {
  //       nlohmann::json summary;
  //       { py::gil_scoped_release free; summary = RunOptimisation(problem_file, ...); }
  //       return py::module_::import("json").attr("loads")(summary.dump());  // a dict
  //     }, py::arg("problem"), "...");
  //   }
  //
  // with the library's entry point (problem file in, summary JSON out, the same as the CLI
  // writes) run with the GIL released, and python/CMakeLists.txt adding the source and the
  // library behind `if(TARGET wedgeshift_optim)` (see the list there). Errors need nothing:
  // InputError/SimulationError are translated by BindErrors.
}
