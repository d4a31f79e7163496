#pragma once
// The parts of icetraj._core, one function per part of the embedding layer (api/engine.hpp).
#include <pybind11/pybind11.h>

namespace icetraj::python {

/// Case, run, Result: cases, their key overrides, campaigns and their results.
void bindCases(pybind11::module_& m);
/// Field and the from-arrays builder: flowfields and sampling.
void bindFields(pybind11::module_& m);
/// Batch: fragments stepped to the host's times.
void bindBatches(pybind11::module_& m);

}  // namespace icetraj::python
