// The 3D wake sheet of the potential solver (detail/potential_wake.hpp, buildWakeSheet).
#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include "flowgen/detail/potential_wake.hpp"
#include "kernel/error.hpp"
#include "mesh/elements.hpp"

namespace icetraj::flowgen::detail {
namespace {

/// A face by its sorted node ids (-1 padded for triangles).
using FaceKey = std::array<std::int64_t, 4>;

struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::int64_t v : k) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
    return h;
  }
};

FaceKey keyOf(const std::int64_t* ids, int n) {
  FaceKey k{-1, -1, -1, -1};
  for (int i = 0; i < n; ++i) {  // insertion sort of at most 4 ids
    int j = i;
    for (; j > 0 && k[j - 1] > ids[i]; --j) k[j] = k[j - 1];
    k[j] = ids[i];
  }
  return k;
}

bool contains(const FaceKey& k, std::int64_t p) { return std::find(k.begin(), k.end(), p) != k.end(); }

/// The faces of cell c that contain node p (at most 4: a pyramid's apex).
int facesAt(const mesh::RawMesh& m, std::int64_t c, std::int64_t p, FaceKey* out) {
  const mesh::elements::FaceTable& ft = mesh::elements::faces(m.types[c]);
  const std::int64_t* ids = m.connectivity.data() + m.offsets[c];
  int n = 0;
  for (int f = 0; f < ft.count; ++f) {
    std::int64_t face[4];
    for (int i = 0; i < ft.size[f]; ++i) face[i] = ids[ft.node[f][i]];
    const FaceKey k = keyOf(face, ft.size[f]);
    if (contains(k, p)) out[n++] = k;
  }
  return n;
}

std::array<double, 3> cellCentroid(const mesh::RawMesh& m, std::int64_t c) {
  std::array<double, 3> x{0, 0, 0};
  const std::int64_t n = m.offsets[c + 1] - m.offsets[c];
  for (std::int64_t k = m.offsets[c]; k < m.offsets[c + 1]; ++k)
    for (int a = 0; a < 3; ++a) x[a] += m.points[3 * m.connectivity[k] + a] / static_cast<double>(n);
  return x;
}

[[noreturn]] void fail(const mesh::RawMesh& m, const std::string& wake, const std::string& what) {
  throw InputError(m.source + ": wake sheet '" + wake + "': " + what);
}

struct SheetFace {
  std::array<double, 3> centre, normal;  // normal turned to +y
};

/// The sheet's faces by key, with their centre and upward normal (Newell's method).
std::unordered_map<FaceKey, SheetFace, FaceKeyHash> sheetFaces(const mesh::RawMesh& m, const mesh::BoundarySet& wake) {
  std::unordered_map<FaceKey, SheetFace, FaceKeyHash> faces;
  for (std::size_t f = 0; f < wake.types.size(); ++f) {
    const int n = static_cast<int>(wake.offsets[f + 1] - wake.offsets[f]);
    if (wake.types[f] != mesh::CellType::Triangle && wake.types[f] != mesh::CellType::Quad)
      fail(m, wake.name, "face " + std::to_string(f) + " is not a triangle or a quad");
    const std::int64_t* ids = wake.connectivity.data() + wake.offsets[f];
    SheetFace sf{{0, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < n; ++i) {
      const double* a = &m.points[3 * ids[i]];
      const double* b = &m.points[3 * ids[(i + 1) % n]];
      sf.normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
      sf.normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
      sf.normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
      for (int k = 0; k < 3; ++k) sf.centre[k] += a[k] / n;
    }
    if (sf.normal[1] < 0)
      for (double& v : sf.normal) v = -v;
    faces.emplace(keyOf(ids, n), sf);
  }
  return faces;
}

/// Sides of the fan of cells around sheet node p: 1 upper, 2 lower; all 0 when the sheet does not
/// split the fan (a free edge of the sheet).
std::vector<char> splitFan(const mesh::RawMesh& m, const NodeCells& around, std::int64_t p,
                           const std::unordered_map<FaceKey, SheetFace, FaceKeyHash>& sheet, const std::string& wake) {
  const std::int64_t first = around.offsets[p], count = around.offsets[p + 1] - first;
  std::vector<std::array<FaceKey, 4>> keys(count);
  std::vector<int> nkeys(count);
  for (std::int64_t i = 0; i < count; ++i) nkeys[i] = facesAt(m, around.cells[first + i], p, keys[i].data());
  auto has = [&](std::int64_t i, const FaceKey& k) {
    for (int f = 0; f < nkeys[i]; ++f)
      if (keys[i][f] == k) return true;
    return false;
  };
  std::vector<char> side(count, 0), reached(count, 0);
  std::vector<std::int64_t> lower_seeds;
  std::deque<std::int64_t> queue;
  for (std::int64_t i = 0; i < count; ++i)
    for (int f = 0; f < nkeys[i]; ++f) {
      const auto it = sheet.find(keys[i][f]);
      if (it == sheet.end()) continue;
      const std::array<double, 3> x = cellCentroid(m, around.cells[first + i]);
      double d = 0;
      for (int a = 0; a < 3; ++a) d += (x[a] - it->second.centre[a]) * it->second.normal[a];
      if (d > 0 && !reached[i]) reached[i] = 1, queue.push_back(i);
      if (d <= 0) lower_seeds.push_back(i);
    }
  if (queue.empty()) fail(m, wake, "node " + std::to_string(p) + " has no cell above the sheet");
  while (!queue.empty()) {
    const std::int64_t i = queue.front();
    queue.pop_front();
    for (int f = 0; f < nkeys[i]; ++f) {
      if (sheet.count(keys[i][f])) continue;
      for (std::int64_t j = 0; j < count; ++j)
        if (!reached[j] && has(j, keys[i][f])) reached[j] = 1, queue.push_back(j);
    }
  }
  for (std::int64_t i : lower_seeds)
    if (reached[i]) return side;  // the fill went round the sheet's edge
  for (std::int64_t i = 0; i < count; ++i) side[i] = reached[i] ? 1 : 2;
  return side;
}

}  // namespace

double CutJumps::integrateSpan(const double* gamma) const {
  double sum = 0;
  auto value = [&](std::size_t k) { return anchor_station[k] >= 0 ? gamma[anchor_station[k]] : 0.0; };
  for (std::size_t k = 1; k < anchor_span.size(); ++k)
    sum += 0.5 * (value(k - 1) + value(k)) * (anchor_span[k] - anchor_span[k - 1]);
  return sum;
}

CutJumps buildWakeSheet(const mesh::RawMesh& m, const mesh::BoundarySet& wake, const NodeCells& around,
                        const std::vector<const mesh::BoundarySet*>& body, int max_stations) {
  const auto sheet = sheetFaces(m, wake);
  std::unordered_set<FaceKey, FaceKeyHash> body_faces;
  std::vector<char> on_body(m.nodeCountTotal(), 0);
  for (const mesh::BoundarySet* b : body)
    for (std::size_t f = 0; f < b->types.size(); ++f) {
      const std::int64_t* ids = b->connectivity.data() + b->offsets[f];
      const int n = static_cast<int>(b->offsets[f + 1] - b->offsets[f]);
      body_faces.insert(keyOf(ids, n));
      for (int i = 0; i < n; ++i) on_body[ids[i]] = 1;
    }
  std::vector<std::int64_t> sheet_nodes(wake.connectivity.begin(), wake.connectivity.end());
  std::sort(sheet_nodes.begin(), sheet_nodes.end());
  sheet_nodes.erase(std::unique(sheet_nodes.begin(), sheet_nodes.end()), sheet_nodes.end());

  CutJumps cut;
  cut.cut_index.assign(m.nodeCountTotal(), -1);
  std::vector<char> cell_side(m.cellCount(), 0);
  std::vector<char> separable(m.nodeCountTotal(), 0);
  for (std::int64_t p : sheet_nodes) {
    const std::vector<char> side = splitFan(m, around, p, sheet, wake.name);
    if (side.empty() || side[0] == 0) continue;
    separable[p] = 1;
    for (std::size_t i = 0; i < side.size(); ++i) {
      const std::int64_t c = around.cells[around.offsets[p] + i];
      if (cell_side[c] != 0 && cell_side[c] != side[i])
        fail(m, wake.name, "cell " + std::to_string(c) + " lies above the sheet at one node and below it at another");
      cell_side[c] = side[i];
    }
  }
  cut.upper_cell.assign(m.cellCount(), 0);
  for (std::size_t c = 0; c < cell_side.size(); ++c) cut.upper_cell[c] = cell_side[c] == 1;

  // Stations: the trailing-edge nodes, ordered along the span axis (largest extent).
  std::vector<std::int64_t> te;
  for (std::int64_t p : sheet_nodes)
    if (on_body[p]) te.push_back(p);
  if (te.size() < 2) fail(m, wake.name, "touches the body at fewer than two nodes (no trailing edge)");
  int axis = 0;
  double extent = -1;
  for (int a = 0; a < 3; ++a) {
    double lo = 1e300, hi = -1e300;
    for (std::int64_t p : te) lo = std::min(lo, m.points[3 * p + a]), hi = std::max(hi, m.points[3 * p + a]);
    if (hi - lo > extent) extent = hi - lo, axis = a;
  }
  auto spanOf = [&](std::int64_t p) { return m.points[3 * p + axis]; };
  std::sort(te.begin(), te.end(), [&](std::int64_t a, std::int64_t b) { return spanOf(a) < spanOf(b); });
  std::vector<std::size_t> sep;  // the separable trailing-edge nodes (indices into te)
  for (std::size_t k = 0; k < te.size(); ++k)
    if (separable[te[k]]) sep.push_back(k);
  if (sep.empty()) fail(m, wake.name, "no trailing-edge node has cells on both sides of the sheet");

  // Anchors: every zero (non-separable) trailing-edge node, and the separable ones picked as
  // stations: all of them, or at most max_stations nearest to targets cosine-clustered toward the
  // tip (the end beyond which zero anchors lie), the two extreme separable nodes included.
  std::vector<char> is_anchor(te.size(), 0);
  for (std::size_t k = 0; k < te.size(); ++k) is_anchor[k] = !separable[te[k]];
  if (max_stations <= 0 || sep.size() <= static_cast<std::size_t>(max_stations)) {
    for (std::size_t k : sep) is_anchor[k] = 1;
  } else {
    const double lo = spanOf(te[sep.front()]), hi = spanOf(te[sep.back()]);
    const bool tip_hi = sep.back() + 1 < te.size(), tip_lo = sep.front() > 0;
    const int n = std::max(max_stations, 2);
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(i) / (n - 1), half_pi = 1.5707963267948966;
      const double f = tip_hi && !tip_lo   ? std::sin(half_pi * u)
                       : tip_lo && !tip_hi ? 1 - std::cos(half_pi * u)
                                           : 0.5 * (1 - std::cos(2 * half_pi * u));
      const double target = lo + f * (hi - lo);
      auto it = std::lower_bound(sep.begin(), sep.end(), target,
                                 [&](std::size_t k, double t) { return spanOf(te[k]) < t; });
      if (it == sep.end()) --it;
      if (it != sep.begin() && std::fabs(spanOf(te[*(it - 1)]) - target) < std::fabs(spanOf(te[*it]) - target)) --it;
      is_anchor[*it] = 1;
    }
  }
  std::vector<std::int64_t> anchors;
  std::vector<int> anchor_station;  // -1: a zero anchor (not separable)
  std::vector<int> te_station(te.size(), -1);  // the station of each trailing-edge node that is one
  for (std::size_t k = 0; k < te.size(); ++k) {
    if (!is_anchor[k]) continue;
    anchors.push_back(te[k]);
    if (separable[te[k]]) te_station[k] = cut.stations++, cut.station_span.push_back(spanOf(te[k]));
    anchor_station.push_back(te_station[k]);
  }
  for (std::int64_t p : anchors) cut.anchor_span.push_back(spanOf(p));
  cut.anchor_station = anchor_station;

  // Jump weights: linear in the span coordinate between neighbouring anchors, clamped at the ends.
  for (std::int64_t p : sheet_nodes) {
    if (!separable[p]) continue;
    const double s = spanOf(p);
    const std::size_t hi = static_cast<std::size_t>(
        std::lower_bound(cut.anchor_span.begin(), cut.anchor_span.end(), s) - cut.anchor_span.begin());
    std::array<int, 2> st{-1, -1};
    std::array<double, 2> w{0, 0};
    if (hi == 0 || hi == anchors.size()) {
      const std::size_t k = hi == 0 ? 0 : anchors.size() - 1;
      st[0] = anchor_station[k], w[0] = 1;
    } else {
      const double s0 = cut.anchor_span[hi - 1], s1 = cut.anchor_span[hi];
      const double t = s1 > s0 ? (s - s0) / (s1 - s0) : 1.0;
      st = {anchor_station[hi - 1], anchor_station[hi]};
      w = {1 - t, t};
    }
    cut.cut_index[p] = static_cast<std::int32_t>(cut.station.size());
    cut.station.push_back(st);
    cut.weight.push_back(w);
  }

  // Kutta sampling: each separable trailing-edge node's cells with a body face there, by side,
  // go to the station nearest in span (its own when it is one).
  cut.upper_wall.resize(cut.stations);
  cut.lower_wall.resize(cut.stations);
  for (std::size_t k : sep) {
    const std::int64_t p = te[k];
    const double s = spanOf(p);
    int best = te_station[k];
    if (best < 0) {
      best = 0;
      for (int j = 1; j < cut.stations; ++j)
        if (std::fabs(cut.station_span[j] - s) < std::fabs(cut.station_span[best] - s)) best = j;
    }
    std::size_t nu = 0, nl = 0;
    for (std::int64_t i = around.offsets[p]; i < around.offsets[p + 1]; ++i) {
      const std::int64_t c = around.cells[i];
      FaceKey keys[4];
      const int n = facesAt(m, c, p, keys);
      bool at_body = false;
      for (int f = 0; f < n; ++f) at_body = at_body || body_faces.count(keys[f]) > 0;
      if (at_body) (cell_side[c] == 1 ? (++nu, cut.upper_wall) : (++nl, cut.lower_wall))[best].push_back(c);
    }
    if (is_anchor[k] && (nu == 0 || nl == 0))
      fail(m, wake.name, "trailing-edge node " + std::to_string(p) + " needs body cells on both sides of the sheet");
  }
  for (auto* side : {&cut.upper_wall, &cut.lower_wall})
    for (std::vector<std::int64_t>& cells : *side) {
      std::sort(cells.begin(), cells.end());
      cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    }
  return cut;
}

}  // namespace icetraj::flowgen::detail
