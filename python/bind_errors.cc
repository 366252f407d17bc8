// C++ errors as Python exceptions with the same one-line message the CLI prints after
// "wedgeshift: error: ".
#include "core/common/error.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace wedgeshift::python {

void BindErrors(py::module_& m) {
  // ValueError/RuntimeError bases: `except ValueError` in user code catches bad input.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
}

}  // namespace wedgeshift::python
