#include "io/case/release_region.hpp"

#include <array>
#include <cmath>

#include "kernel/vec3.hpp"

namespace icetraj::io {

using kernel::cross;
using kernel::norm;
using kernel::sub;

std::string_view toString(RegionKind k) {
  switch (k) {
    case RegionKind::Segment: return "segment";
    case RegionKind::Polyline: return "polyline";
    case RegionKind::Rectangle: return "rectangle";
    case RegionKind::Disk: return "disk";
    case RegionKind::Boundary: return "boundary";
  }
  return "?";
}

std::size_t regionDimensions(const ReleaseRegion& r) {
  return r.kind == RegionKind::Segment || r.kind == RegionKind::Polyline ? 1 : 2;
}

bool regionHasNormal(const ReleaseRegion& r, bool planar) {
  if (r.kind == RegionKind::Segment || r.kind == RegionKind::Polyline) return r.normal.has_value() || planar;
  return true;
}

std::string regionGeometryProblem(const ReleaseRegion& r) {
  const std::string key = "release.region." + std::string(toString(r.kind));
  switch (r.kind) {
    case RegionKind::Segment:
    case RegionKind::Polyline: {
      double length = 0;
      for (std::size_t k = 1; k < r.points.size(); ++k) length += norm(sub(r.points[k], r.points[k - 1]));
      if (!(length > 0)) return key + ": the region has zero length (its points coincide)";
      if (r.normal && !(norm(*r.normal) > 0)) return "release.region.normal: must not be zero";
      return {};
    }
    case RegionKind::Rectangle:
      if (!(norm(cross(r.u, r.v)) > 0)) return key + ": the region has zero area (u and v are zero or parallel)";
      return {};
    case RegionKind::Disk:
      if (!(r.radius > 0)) return key + ".radius: the region has zero area (radius 0)";
      if (!r.normal || !(norm(*r.normal) > 0)) return key + ".normal: must not be zero";
      return {};
    case RegionKind::Boundary: {
      if (r.box)
        for (int i = 0; i < 3; ++i)
          if (!((*r.box)[0][i] <= (*r.box)[1][i]))
            return "release.region.box: min must not exceed max (component " + std::to_string(i) + ")";
      return {};
    }
  }
  return {};
}

std::vector<std::string> regionColumnNames(const std::optional<ReleaseRegion>& r) {
  if (!r) return {};
  std::vector<std::string> c{"x0", "y0", "z0"};
  if (r->kind == RegionKind::Boundary) c.emplace_back("face");
  return c;
}

}  // namespace icetraj::io
