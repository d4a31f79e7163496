#pragma once
// Wall-impact tallies of a campaign in a mesh flowfield (issue 5): which wall faces the fragments
// strike. Each impact sample's point (located on the wall by the kernel) is mapped to its hull
// face; counts per face go to `impacts.vtu` (every wall face, with its count and probability,
// for ParaView) and counts per boundary name to summary.json.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/results.hpp"

namespace icetraj::mesh {
class MeshFlowField;
}

namespace icetraj::io {

struct ImpactTally {
  struct Boundary {
    std::string name;
    std::int64_t impacts = 0;
  };
  std::vector<Boundary> boundaries;  // every wall boundary of the mesh, in mesh order
  /// (cell, local face) -> impacts, in mesh numbering.
  std::map<std::pair<std::int32_t, int>, std::int64_t> faces;
  std::int64_t unassigned = 0;  // impacts whose face could not be found (reported, not hidden)
  std::int64_t samples = 0;     // the denominator of the probabilities
};

/// Tallies the impact samples of `samples` on the walls of `flow`'s mesh.
ImpactTally tallyImpacts(const mesh::MeshFlowField& flow, const std::vector<SampleResult>& samples);

/// Writes every wall face of the mesh as a surface .vtu (lines in 2D, triangles and quads in 3D;
/// m, airplane axes) with cell data impacts (count), probability (count / samples) and
/// boundary (index into ImpactTally::boundaries), atomically.
void writeImpactsVtu(const std::string& path, const mesh::MeshFlowField& flow, const ImpactTally& tally);

/// The summary.json member: "impacts": {"samples": N, "unassigned": k, "boundaries": [{"name",
/// "impacts", "probability"}]} (without the key).
std::string impactsJson(const ImpactTally& tally);

}  // namespace icetraj::io
