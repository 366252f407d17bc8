#pragma once
// The parts of the `wedgeshift` Python module, one Bind* function per concern; module.cc calls
// them in order. Each returns nothing and adds its classes and functions to `m`.
#include <pybind11/pybind11.h>

namespace wedgeshift::python {

// InputError -> wedgeshift.InputError (a ValueError), SimulationError ->
// wedgeshift.SimulationError (a RuntimeError); the message is the C++ what(), unchanged.
void BindErrors(pybind11::module_& m);
// Scenario (load with overrides, parameters, simulate), Parameter, Result.
void BindSimulation(pybind11::module_& m);
// study(): studies/ (wedgeshift_studies), when built (WEDGESHIFT_HAVE_STUDIES).
void BindStudies(pybind11::module_& m);
// fit(): calib/ (wedgeshift_calib), when built (WEDGESHIFT_HAVE_CALIB).
void BindCalib(pybind11::module_& m);
// optimise(): optim/ (wedgeshift_optim) and the CLI's run of one problem (WEDGESHIFT_HAVE_OPTIM).
void BindOptim(pybind11::module_& m);

}  // namespace wedgeshift::python
