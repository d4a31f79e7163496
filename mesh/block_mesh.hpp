#pragma once
// Programmatic meshes for tests, benchmarks and examples: a structured block of hexahedra cut
// into conforming tetrahedra, pyramids, wedges and hexahedra (mixed by x-slab), and a 2D block of
// triangles and quadrilaterals, with optional random node jitter and a boundary-layer grading.
#include <cstdint>
#include <string>

#include "kernel/types.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::mesh {

using kernel::Vec3;

/// How the hexahedra of a block are cut.
enum class BlockMix : std::uint8_t {
  Hexahedra,   // as they are
  Pyramids,    // six pyramids around a centre node each
  Wedges,      // two wedges each (split by the vertical diagonal plane)
  Tetrahedra,  // twelve tetrahedra each (the six pyramids halved)
  Mixed,       // x-slabs of slab_width cells cycling hexahedra, pyramids, wedges, tetrahedra; the
               // tetrahedral slabs keep pyramids against the other slabs, so every face conforms
};

struct BlockSpec {
  int nx = 8, ny = 8, nz = 8;  // hexahedra per direction
  Vec3 lower{0, 0, 0}, upper{1, 1, 1};
  BlockMix mix = BlockMix::Mixed;
  int slab_width = 1;  // Mixed: hexahedra per slab along x
  /// Random displacement of interior nodes, as a fraction of the local spacing (0 .. ~0.2).
  double jitter = 0;
  /// > 0: z spacing grows geometrically from this first-layer thickness at z = lower (a boundary
  /// layer; aspect ratio ~ dx / first_layer), with the ratio that makes the nz layers fill the block.
  double first_layer = 0;
  std::uint64_t seed = 1;
};

/**
 * A 3D block mesh. Boundary sets: "wall" (the face z = lower) and "farfield" (the other five).
 * Node order is lexicographic over the (nx+1)(ny+1)(nz+1) grid, then the hexahedron centres.
 */
RawMesh blockMesh(const BlockSpec& spec);

/// A 2D block of nx x ny quads in the x-y plane, about half of them (at random) cut into two
/// triangles. Boundary sets "wall" (y = lower) and "farfield".
RawMesh planarMesh(int nx, int ny, const Vec3& lower, const Vec3& upper, double jitter, std::uint64_t seed);

/// Adds node (cell = false) or cell-centroid (cell = true) values of the linear field
/// f(x) = a + G x, components rows of G (1 or 3), to raw.point_data / raw.cell_data.
void addLinearField(RawMesh& raw, const std::string& name, int components, const double* a, const double (*G)[3],
                    bool cell);

}  // namespace icetraj::mesh
