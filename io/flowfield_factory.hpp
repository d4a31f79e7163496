#pragma once
// Builds the flowfield a case names (uniform, analytic, or a CFD mesh).
#include <memory>

#include "io/case.hpp"
#include "kernel/flowfield.hpp"

namespace icetraj::io {

/// The case's flowfield, SI, airplane axes. Throws InputError for bad input.
std::unique_ptr<kernel::FlowField> makeFlow(const Case& c);

}  // namespace icetraj::io
