// icetraj._core: the engine's embedding layer (api/engine.hpp) for Python. The package around it
// (python/icetraj/*.py) gives the API of docs/api.md; this module is its C++ half. Errors: an
// icetraj::InputError (bad input, a case file's message) is icetraj.InputError, a ValueError; any
// other icetraj::Error is icetraj.Error, a RuntimeError.
#include <pybind11/pybind11.h>

#include "api/engine.hpp"
#include "bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "icetraj's engine (the C++ half of the icetraj package)";
  // Translators are tried from the last registered: InputError before its base Error.
  py::register_exception<icetraj::Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<icetraj::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("__version__") = ICETRAJ_VERSION;
  m.def("set_threads", &icetraj::api::setThreads, py::arg("threads"),
        "The OpenMP threads that runs, sampling and batches use (0: OpenMP's own count).");
  m.def("threads", &icetraj::api::threads, "The count set_threads set (0: OpenMP's own).");
  icetraj::python::bindCases(m);
  icetraj::python::bindFields(m);
  icetraj::python::bindBatches(m);
}
