// The `wedgeshift` Python module (pybind11): scenarios, parameters and simulations from Python
// scripts and notebooks. See README.md "Python" and examples/python_sweep.py.
//
//   import wedgeshift as ws
//   sc = ws.load("data/scenarios/a_shift_only_1_2.yaml", set=["powertrain.throttle=40"])
//   r = sc.simulate()
//   r.trajectory["time_s"], r.metrics["shift.shift_time_s"]
//   ws.optimise("data/optim/upshift_1_2_slope_a.yaml", out="runs/o")["status"]
//   ws.fit("data/fits/bench_fit.yaml", out="runs/f")["parameters"]
//   ws.study("data/studies/....yaml", out="runs/s", jobs=2)["evaluated"]
#include <pybind11/pybind11.h>

#include "python/bindings.h"

PYBIND11_MODULE(wedgeshift, m) {
  m.doc() = "wedgeshift: dual-wedge clutch actuator and automatic-transmission simulator";
  wedgeshift::python::BindErrors(m);
  wedgeshift::python::BindSimulation(m);
#ifdef WEDGESHIFT_HAVE_STUDIES
  wedgeshift::python::BindStudies(m);  // python/bind_studies.cc
#endif
#ifdef WEDGESHIFT_HAVE_CALIB
  wedgeshift::python::BindCalib(m);  // python/bind_calib.cc: fit()
#endif
#ifdef WEDGESHIFT_HAVE_OPTIM
  wedgeshift::python::BindOptim(m);  // python/bind_optim.cc: optimise()
#endif
}
