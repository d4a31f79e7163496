#include "flowgen/detail/potential_wake.hpp"

#include <algorithm>
#include <deque>
#include <unordered_map>

#include "kernel/error.hpp"

namespace icetraj::flowgen::detail {
namespace {

struct CellView {
  const std::int64_t* node;
  int count;
};

CellView cellView(const mesh::RawMesh& m, std::int64_t c) {
  return {m.connectivity.data() + m.offsets[c], static_cast<int>(m.offsets[c + 1] - m.offsets[c])};
}

int localIndex(CellView v, std::int64_t p) {
  for (int k = 0; k < v.count; ++k)
    if (v.node[k] == p) return k;
  return -1;
}

// 2D cells list their nodes around the boundary (VTK triangle and quad), so the edges at a node
// join it to its two cyclic neighbours (a quad's diagonal is not an edge).
bool hasEdge(CellView v, std::int64_t a, std::int64_t b) {
  const int k = localIndex(v, a);
  if (k < 0) return false;
  return v.node[(k + 1) % v.count] == b || v.node[(k + v.count - 1) % v.count] == b;
}

std::vector<std::int64_t> cellsWithEdge(const mesh::RawMesh& m, const NodeCells& around, std::int64_t a,
                                        std::int64_t b) {
  std::vector<std::int64_t> found;
  for (std::int64_t k = around.offsets[a]; k < around.offsets[a + 1]; ++k)
    if (hasEdge(cellView(m, around.cells[k]), a, b)) found.push_back(around.cells[k]);
  return found;
}

/// > 0 when the centroid of cell c lies left of the directed edge a -> b.
double leftOf(const mesh::RawMesh& m, std::int64_t a, std::int64_t b, std::int64_t c) {
  const CellView v = cellView(m, c);
  double cx = 0, cy = 0;
  for (int k = 0; k < v.count; ++k) cx += m.points[3 * v.node[k]], cy += m.points[3 * v.node[k] + 1];
  cx /= v.count, cy /= v.count;
  const double ex = m.points[3 * b] - m.points[3 * a], ey = m.points[3 * b + 1] - m.points[3 * a + 1];
  return ex * (cy - m.points[3 * a + 1]) - ey * (cx - m.points[3 * a]);
}

[[noreturn]] void fail(const mesh::RawMesh& m, const std::string& wake, const std::string& what) {
  throw InputError(m.source + ": wake cut '" + wake + "': " + what);
}

/// The wake's edges as one chain from its wall end (the trailing edge) to its far-field end.
std::vector<std::int64_t> chainOf(const mesh::RawMesh& m, const mesh::BoundarySet& wake,
                                  const std::vector<char>& on_wall, const std::vector<char>& on_farfield) {
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> next;
  const std::size_t faces = wake.types.size();
  for (std::size_t f = 0; f < faces; ++f) {
    if (wake.types[f] != mesh::CellType::Line || wake.offsets[f + 1] - wake.offsets[f] != 2)
      fail(m, wake.name, "face " + std::to_string(f) + " is not a line (2D wakes are chains of mesh edges)");
    const std::int64_t a = wake.connectivity[wake.offsets[f]], b = wake.connectivity[wake.offsets[f] + 1];
    if (a < 0 || b < 0 || a == b || a >= static_cast<std::int64_t>(on_wall.size()) ||
        b >= static_cast<std::int64_t>(on_wall.size()))
      fail(m, wake.name, "face " + std::to_string(f) + " has bad node ids");
    next[a].push_back(b);
    next[b].push_back(a);
  }
  std::int64_t te = -1;
  int ends = 0;
  for (const auto& [node, nb] : next) {
    if (nb.size() > 2) fail(m, wake.name, "node " + std::to_string(node) + " joins more than two wake edges");
    if (nb.size() == 1) {
      ++ends;
      if (on_wall[node] && !on_farfield[node]) te = node;
    }
  }
  if (ends != 2 || te < 0)
    fail(m, wake.name, "must be one open chain of edges from a wall node (the trailing edge) to the far field");
  std::vector<std::int64_t> chain{te};
  std::int64_t prev = -1, cur = te;
  while (true) {
    const auto& nb = next[cur];
    std::int64_t step = -1;
    for (std::int64_t q : nb)
      if (q != prev) step = q;
    if (step < 0) break;
    prev = cur, cur = step;
    chain.push_back(cur);
    if (chain.size() > next.size()) fail(m, wake.name, "the chain is closed");
  }
  if (chain.size() != next.size()) fail(m, wake.name, "the edges do not form one chain");
  if (!on_farfield[chain.back()]) fail(m, wake.name, "does not end on the far field");
  return chain;
}

/// The upper-side cell of the cut edge a -> b (the edge must be interior: two cells).
std::int64_t upperCellOfEdge(const mesh::RawMesh& m, const NodeCells& around, const std::string& wake, std::int64_t a,
                             std::int64_t b) {
  const std::vector<std::int64_t> two = cellsWithEdge(m, around, a, b);
  if (two.size() != 2)
    fail(m, wake, "edge " + std::to_string(a) + "-" + std::to_string(b) + " is not an interior edge of two cells");
  const double l0 = leftOf(m, a, b, two[0]), l1 = leftOf(m, a, b, two[1]);
  if (!((l0 > 0) != (l1 > 0)))
    fail(m, wake, "the cells at edge " + std::to_string(a) + "-" + std::to_string(b) + " are not on opposite sides");
  return l0 > 0 ? two[0] : two[1];
}

}  // namespace

std::vector<double> CutJumps::nodalJump(const double* gamma) const {
  std::vector<double> j(cut_index.size(), 0.0);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::int32_t c = cut_index[i];
    if (c < 0) continue;
    for (int s = 0; s < 2; ++s)
      if (station[c][s] >= 0) j[i] += gamma[station[c][s]] * weight[c][s];
  }
  return j;
}

std::vector<double> CutJumps::unitNodalJump(int k) const {
  std::vector<double> j(cut_index.size(), 0.0);
  for (std::size_t i = 0; i < j.size(); ++i) j[i] = unitJump(static_cast<std::int64_t>(i), k);
  return j;
}

NodeCells nodeCells(const mesh::RawMesh& m) {
  NodeCells nc;
  const std::size_t nodes = m.nodeCountTotal();
  nc.offsets.assign(nodes + 1, 0);
  for (std::int64_t id : m.connectivity) ++nc.offsets[id + 1];
  for (std::size_t i = 0; i < nodes; ++i) nc.offsets[i + 1] += nc.offsets[i];
  nc.cells.resize(m.connectivity.size());
  std::vector<std::int64_t> fill(nc.offsets.begin(), nc.offsets.end() - 1);
  for (std::size_t c = 0; c < m.cellCount(); ++c)
    for (std::int64_t k = m.offsets[c]; k < m.offsets[c + 1]; ++k) nc.cells[fill[m.connectivity[k]]++] = c;
  return nc;
}

WakeCut buildWakeCut(const mesh::RawMesh& m, const mesh::BoundarySet& wake, const NodeCells& around,
                     const std::vector<char>& on_wall, const std::vector<char>& on_farfield) {
  WakeCut cut;
  cut.chain = chainOf(m, wake, on_wall, on_farfield);
  const std::size_t len = cut.chain.size();
  CutJumps& jumps = cut.jumps;
  jumps.stations = 1;
  jumps.cut_index.assign(m.nodeCountTotal(), -1);
  for (std::int64_t p : cut.chain) {
    jumps.cut_index[p] = static_cast<std::int32_t>(jumps.station.size());
    jumps.station.push_back({0, -1});
    jumps.weight.push_back({1.0, 0.0});
  }
  std::vector<std::int64_t> upper_of_edge(len - 1);
  for (std::size_t k = 0; k + 1 < len; ++k)
    upper_of_edge[k] = upperCellOfEdge(m, around, wake.name, cut.chain[k], cut.chain[k + 1]);

  // side: 0 untouched, 1 upper, 2 lower; a cell must get the same side from every cut node it has.
  std::vector<char> side(m.cellCount(), 0);
  std::vector<char> reached;
  std::deque<std::int64_t> queue;
  for (std::size_t k = 0; k < len; ++k) {
    const std::int64_t p = cut.chain[k];
    const std::int64_t cut_prev = k > 0 ? cut.chain[k - 1] : -1, cut_next = k + 1 < len ? cut.chain[k + 1] : -1;
    const std::int64_t first = around.offsets[p], count = around.offsets[p + 1] - first;
    reached.assign(count, 0);
    auto fanIndex = [&](std::int64_t c) {
      for (std::int64_t i = 0; i < count; ++i)
        if (around.cells[first + i] == c) return i;
      return std::int64_t{-1};
    };
    if (k > 0) queue.push_back(upper_of_edge[k - 1]);
    if (k + 1 < len) queue.push_back(upper_of_edge[k]);
    for (std::int64_t c : queue) reached[fanIndex(c)] = 1;
    // Flood fill around p across the edges (p, q) that are not cut edges.
    while (!queue.empty()) {
      const CellView v = cellView(m, queue.front());
      queue.pop_front();
      const int i = localIndex(v, p);
      for (std::int64_t q : {v.node[(i + 1) % v.count], v.node[(i + v.count - 1) % v.count]}) {
        if (q == cut_prev || q == cut_next) continue;
        for (std::int64_t j = 0; j < count; ++j)
          if (!reached[j] && hasEdge(cellView(m, around.cells[first + j]), p, q)) {
            reached[j] = 1;
            queue.push_back(around.cells[first + j]);
          }
      }
    }
    for (std::int64_t j = 0; j < count; ++j) {
      const std::int64_t c = around.cells[first + j];
      const char s = reached[j] ? 1 : 2;
      if (side[c] != 0 && side[c] != s)
        fail(m, wake.name, "cell " + std::to_string(c) + " lies above the cut at one node and below it at another");
      side[c] = s;
    }
  }
  jumps.upper_cell.assign(m.cellCount(), 0);
  for (std::size_t c = 0; c < side.size(); ++c) jumps.upper_cell[c] = side[c] == 1;

  // The wall cells at the trailing edge: the cells of the TE's two wall edges (boundary edges).
  const std::int64_t te = cut.chain.front();
  std::int64_t upper_wall_cell = -1, lower_wall_cell = -1;
  for (std::int64_t k = around.offsets[te]; k < around.offsets[te + 1]; ++k) {
    const std::int64_t c = around.cells[k];
    const CellView v = cellView(m, c);
    const int i = localIndex(v, te);
    for (std::int64_t q : {v.node[(i + 1) % v.count], v.node[(i + v.count - 1) % v.count]}) {
      if (!on_wall[q] || cellsWithEdge(m, around, te, q).size() != 1) continue;
      std::int64_t& slot = side[c] == 1 ? upper_wall_cell : lower_wall_cell;
      if (slot >= 0 && slot != c) fail(m, wake.name, "the trailing edge has more than one wall edge on one side");
      slot = c;
    }
  }
  if (upper_wall_cell < 0 || lower_wall_cell < 0)
    fail(m, wake.name, "the trailing-edge node " + std::to_string(te) + " needs a wall edge on each side of the cut");
  jumps.upper_wall = {{upper_wall_cell}};
  jumps.lower_wall = {{lower_wall_cell}};
  return cut;
}

}  // namespace icetraj::flowgen::detail
