#pragma once
// The 2D wake cut of the potential solver (potential.cpp). The potential jumps by the circulation
// Gamma across the cut, phi_upper - phi_lower = Gamma, the same at every cut node (2D: the jump is
// constant along the wake), the trailing-edge node included: the circulation around the airfoil
// is exactly phi_upper(TE) - phi_lower(TE), so the TE node has an upper and a lower value as well.
//
// Rather than duplicating the cut nodes into two unknowns tied by phi_u = phi_l + Gamma, the
// solver keeps one continuous unknown psi per node and writes the potential in a cell as
//   phi_e = psi_e + Gamma j_e,   j_e[i] = 1 if the cell lies on the upper side and node i is a cut node,
// which is the same space (eliminate phi_u). The matrix is then the plain Laplacian of the mesh
// and Gamma only enters the right-hand side: one factorisation serves phi0 (Gamma = 0) and
// phi1 (unit jump).
//
// "Upper" is the left of the cut walked from the trailing edge to the far field. Every cell that
// touches a cut node is classified by a flood fill around that node that never crosses a cut edge.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen::detail {

/// Cells around each node (CSR).
struct NodeCells {
  std::vector<std::int64_t> offsets;  // nodes + 1
  std::vector<std::int64_t> cells;
};
NodeCells nodeCells(const mesh::RawMesh& mesh);

/// The potential's jump at the cut nodes: Gamma_k times the weight of station k, summed over the
/// (at most two) stations of the node. 2D: one station, weight 1 at every cut node.
struct CutJumps {
  int stations = 0;
  std::vector<char> upper_cell;             // per cell: on the upper side and touching a cut node
  std::vector<std::int32_t> cut_index;      // per node: index into station/weight, -1 off the cut
  std::vector<std::array<int, 2>> station;  // per cut node (-1: none)
  std::vector<std::array<double, 2>> weight;
  /// Kutta sampling: per station, the cells at its trailing-edge node on the upper and lower wall.
  std::vector<std::vector<std::int64_t>> upper_wall, lower_wall;

  /// 3D: the trailing-edge nodes along the span (coordinate, station or -1 for a zero anchor).
  std::vector<double> anchor_span;
  std::vector<int> anchor_station;
  /// 3D: the span coordinate of each station.
  std::vector<double> station_span;

  /// int Gamma ds along the span (piecewise linear between the anchors, 0 at zero anchors).
  double integrateSpan(const double* gamma) const;
  double spanExtent() const { return anchor_span.empty() ? 0.0 : anchor_span.back() - anchor_span.front(); }
  /// The jump at `node` of the unit circulation of station k.
  double unitJump(std::int64_t node, int k) const {
    const std::int32_t c = cut_index[node];
    if (c < 0) return 0;
    return (station[c][0] == k ? weight[c][0] : 0.0) + (station[c][1] == k ? weight[c][1] : 0.0);
  }
  /// Per node: the jump of the circulations gamma (stations values).
  std::vector<double> nodalJump(const double* gamma) const;
  /// Per node: the jump of station k's unit circulation.
  std::vector<double> unitNodalJump(int k) const;
};

struct WakeCut {
  CutJumps jumps;
  std::vector<std::int64_t> chain;  // cut nodes, trailing edge first, far-field node last
};

/**
 * The cut from the wake set `wake` (Line faces): one chain of mesh edges from a wall node (the
 * trailing edge) to a far-field node, each edge interior (two cells).
 * @warning throws icetraj::InputError naming mesh.source when the set is not such a chain.
 */
WakeCut buildWakeCut(const mesh::RawMesh& mesh, const mesh::BoundarySet& wake, const NodeCells& around,
                     const std::vector<char>& on_wall, const std::vector<char>& on_farfield);

/**
 * The 3D wake sheet (triangle and quad faces) behind a wing. "Upper" is the side its normal points
 * to when turned to +y. The jump varies along the span (the axis of the trailing edge's largest
 * extent): piecewise linear between the trailing-edge nodes (the stations), constant along the
 * sheet downstream of them. A sheet node whose cells cannot be split in two (the sheet's free
 * edge, behind a wing tip) takes no jump, and a trailing-edge node there is a zero station.
 * Trailing-edge nodes: sheet nodes on a `body` boundary face (walls that are not symmetry planes).
 * max_stations > 0: at most that many stations, at trailing-edge nodes picked along the span
 * (PotentialOptions::max_wake_stations); the others are interpolated and only add their wall
 * cells to the Kutta sampling of the nearest station.
 * @warning throws icetraj::InputError naming mesh.source for a sheet it cannot use.
 */
CutJumps buildWakeSheet(const mesh::RawMesh& mesh, const mesh::BoundarySet& wake, const NodeCells& around,
                        const std::vector<const mesh::BoundarySet*>& body, int max_stations = 0);

}  // namespace icetraj::flowgen::detail
