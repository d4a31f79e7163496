#include "io/flowfield_factory.hpp"

#include "kernel/error.hpp"

namespace icetraj::io {

std::unique_ptr<kernel::FlowField> makeFlow(const Case& c) {
  const FlowfieldSpec& f = c.flowfield;
  switch (f.type) {
    case FlowfieldType::Uniform: return std::make_unique<kernel::UniformFlow>(f.velocity);
    case FlowfieldType::Analytic:
      if (f.analytic_kind == AnalyticKind::Cylinder)
        return std::make_unique<kernel::CylinderFlow>(f.velocity, f.radius, f.center);
      return std::make_unique<kernel::SphereFlow>(f.velocity, f.radius, f.center);
    case FlowfieldType::Mesh:
      throw InputError("flowfield.type: mesh flowfields are not available in this build yet (" + c.loc.str() + ")");
  }
  throw InputError("flowfield.type: unknown");
}

}  // namespace icetraj::io
