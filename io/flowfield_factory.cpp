#include "io/flowfield_factory.hpp"

#include <cstdio>
#include <filesystem>

#include "io/mesh_readers.hpp"
#include "kernel/error.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::io {

std::unique_ptr<kernel::FlowField> makeFlow(const Case& c) {
  const FlowfieldSpec& f = c.flowfield;
  switch (f.type) {
    case FlowfieldType::Uniform: return std::make_unique<kernel::UniformFlow>(f.velocity);
    case FlowfieldType::Analytic:
      if (f.analytic_kind == AnalyticKind::Cylinder)
        return std::make_unique<kernel::CylinderFlow>(f.velocity, f.radius, f.center);
      return std::make_unique<kernel::SphereFlow>(f.velocity, f.radius, f.center);
    case FlowfieldType::Mesh: {
      const MeshFlowSpec& m = f.mesh;
      mesh::MeshOptions mo;
      mo.velocity = m.velocity;
      mo.density = m.density;
      mo.length_scale = m.length_scale;
      mo.velocity_scale = m.velocity_scale;
      mo.transform.scale = m.transform_scale;
      mo.transform.rotate_deg = m.rotate_deg;
      mo.transform.translate = m.translate;
      mo.walls = m.walls;
      std::error_code ec;
      if (m.generate.enabled && !std::filesystem::is_regular_file(m.file, ec))
        throw InputError("flowfield.file: " + m.file +
                         " does not exist yet: flowfield.generate makes it on first use in icetraj-batch, or run "
                         "icetraj-flowgen on the case (this program or library was built without flowgen)");
      mesh::UnstructuredMesh um = mesh::buildMesh(readMeshFile(m.file), mo);
      for (const auto& w : um.warnings()) std::fprintf(stderr, "icetraj: warning: %s: %s\n", m.file.c_str(), w.c_str());
      mesh::MeshFlowOptions fo;
      fo.outside = m.outside == "freestream" ? mesh::OutsidePolicy::Freestream : mesh::OutsidePolicy::Stop;
      fo.freestream = m.freestream;
      return std::make_unique<mesh::MeshFlowField>(std::move(um), fo);
    }
  }
  throw InputError("flowfield.type: unknown");
}

}  // namespace icetraj::io
