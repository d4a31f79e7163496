#pragma once
// release.region (docs/case_files.md "release.region"): fragments shed from a whole region
// instead of one point. Plain data, in SI; the case-file parser fills it (case_file.cpp) and
// checks its geometry here; io/campaign/release_region_sampling.hpp draws points on it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/types.hpp"

namespace icetraj::io {

struct SourceLoc;

enum class RegionKind : std::uint8_t { Segment, Polyline, Rectangle, Disk, Boundary };

/// A region of release points, uniform by length (segment, polyline) or by area (the others).
struct ReleaseRegion {
  RegionKind kind = RegionKind::Segment;
  std::vector<kernel::Vec3> points;     // m: segment [A, B]; polyline [A, B, C, ...]
  kernel::Vec3 center{0, 0, 0};         // m: rectangle, disk
  kernel::Vec3 u{0, 0, 0}, v{0, 0, 0};  // m: rectangle half-edge vectors (corners center +- u +- v)
  std::optional<kernel::Vec3> normal;   // unit: disk (required); segment/polyline (optional side)
  double radius = 0;                    // m: disk
  std::string boundary;                 // boundary: the mesh boundary's name
  std::optional<std::array<kernel::Vec3, 2>> box;  // m: boundary: [min, max] (absent: all its faces)
  double standoff = 0;                  // m along the local normal (out of the body, into the air)
  bool orientation_surface = false;     // orientation: surface
  bool velocity_surface = false;        // velocity_frame: surface
  int line = 0;                         // line of release.region in the case file
  int boundary_line = 0, box_line = 0;  // lines of its boundary and box keys
};

/// "segment" | "polyline" | "rectangle" | "disk" | "boundary".
std::string_view toString(RegionKind k);

/// Design dimensions (uniform deviates per sample) the region takes: 1 by length, 2 by area
/// (a boundary takes 2 whatever the mesh: the second is unused on a 2-D mesh's line faces).
std::size_t regionDimensions(const ReleaseRegion& r);

/// Whether the region has a local normal at every point: a disk, a rectangle, a boundary, and a
/// segment or polyline given `normal` (or, with `planar`, i.e. model 3dof, the in-plane normal).
bool regionHasNormal(const ReleaseRegion& r, bool planar);

/// Why the region's geometry describes no region ("" when it does): a segment or polyline of
/// zero length, a rectangle of zero area (u, v parallel or zero), a disk of zero radius or
/// normal. The message names the key ("release.region.polyline: ...").
std::string regionGeometryProblem(const ReleaseRegion& r);

/// The region's samples.csv columns (after the target columns): x0, y0, z0 (the release point,
/// standoff included), and face for a boundary; none when `r` is empty.
std::vector<std::string> regionColumnNames(const std::optional<ReleaseRegion>& r);

}  // namespace icetraj::io
