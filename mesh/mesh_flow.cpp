#include "mesh/mesh_flow.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "kernel/error.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

namespace {
/// Signed distance of p outside the plane of local face f of cell c (outward normal from the
/// face's first three nodes; 2D: the edge's outward normal in the x-y plane), and that unit normal.
double outsideDistance(const UnstructuredMesh& m, std::int32_t c, int f, const Vec3& p, Vec3* unit_normal) {
  std::int32_t nodes[4];
  const int k = m.faceNodes(c, f, nodes);
  const Vec3 a = m.node(nodes[0]), b = m.node(nodes[1]);
  Vec3 n;
  if (k == 2) {
    n = {b[1] - a[1], -(b[0] - a[0]), 0};  // counterclockwise cell: the edge's right-hand side is out
  } else {
    const Vec3 cc = m.node(nodes[2]);
    const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
    n = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  }
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len == 0) return -std::numeric_limits<double>::infinity();
  *unit_normal = {n[0] / len, n[1] / len, n[2] / len};
  return ((p[0] - a[0]) * n[0] + (p[1] - a[1]) * n[1] + (p[2] - a[2]) * n[2]) / len;
}
}  // namespace


using kernel::FlowQuery;

MeshFlowField::MeshFlowField(UnstructuredMesh mesh, const MeshFlowOptions& options)
    : mesh_(std::make_shared<const UnstructuredMesh>(std::move(mesh))), opt_(options) {
  init();
}

MeshFlowField::MeshFlowField(std::shared_ptr<const UnstructuredMesh> mesh, const MeshFlowOptions& options)
    : mesh_(std::move(mesh)), opt_(options) {
  ICETRAJ_CHECK(mesh_ != nullptr, "MeshFlowField: no mesh");
  init();
}

MeshFlowField::~MeshFlowField() = default;

void MeshFlowField::init() {
  locator_ = std::make_unique<CellLocator>(*mesh_, opt_.locator);
  free_rho_ = opt_.freestream_density;
  if (mesh_->hasDensity() && !(free_rho_ > 0)) {
    // Mean over the nodes of the non-wall hull faces (the far field, where freestream applies).
    const UnstructuredMesh& m = *mesh_;
    std::vector<std::uint8_t> seen(std::size_t(m.nodeCount()), 0);
    double sum = 0;
    std::int64_t count = 0;
    std::int32_t fn[4];
    for (std::int32_t c = 0; c < m.cellCount(); ++c)
      for (int f = 0; f < m.faceCount(c); ++f) {
        const std::int32_t nb = m.neighbour(c, f);
        if (!UnstructuredMesh::isBoundary(nb) || m.isWall(UnstructuredMesh::boundaryIndex(nb))) continue;
        const int k = m.faceNodes(c, f, fn);
        for (int i = 0; i < k; ++i)
          if (!seen[std::size_t(fn[i])]) {
            seen[std::size_t(fn[i])] = 1;
            sum += m.rho()[fn[i]];
            ++count;
          }
      }
    if (count == 0)
      for (std::int32_t n = 0; n < m.nodeCount(); ++n) sum += m.rho()[n], ++count;
    free_rho_ = sum / double(count);
  }
}

void MeshFlowField::sample(const FlowQuery& q) const {
  // Lanes are located kChunk at a time (CellLocator::findBatch tests their hint cells together);
  // each lane's answer is the one it would get on its own, whatever the batch.
  constexpr std::size_t kChunk = 64;
  Location loc[kChunk];
  std::int32_t no_hint[kChunk];
  std::fill(no_hint, no_hint + kChunk, -1);
  const bool warm = q.cell && q.xi[0] && q.xi[1] && q.xi[2];  // Newton starts in and out
  for (std::size_t i0 = 0; i0 < q.n; i0 += kChunk) {
    const std::size_t nn = std::min(kChunk, q.n - i0);
    const std::uint8_t* act = q.active ? q.active + i0 : nullptr;
    const double* start[3];
    if (warm)
      for (int a = 0; a < 3; ++a) start[a] = q.xi[a] + i0;
    locator_->findBatch(nn, q.x + i0, q.y + i0, q.z + i0, act, q.cell ? q.cell + i0 : no_hint, warm ? start : nullptr,
                        loc);
    for (std::size_t j = 0; j < nn; ++j)
      if (!act || act[j]) store(q, i0 + j, loc[j], warm);
  }
}

void MeshFlowField::store(const FlowQuery& q, std::size_t i, const Location& L, bool keep_xi) const {
  const UnstructuredMesh& m = *mesh_;
  std::uint8_t flag = kernel::kFlowOk;
  double u = 0, v = 0, w = 0, rho = free_rho_;
  if (L.status == LocateStatus::Inside) {
    // from the node records, whose lines the locator has just read
    const std::int32_t* nd = m.cellNodeSlots(L.cell);
    const double* rec = m.nodeRecords();
    // u, v, w, rho sit side by side in a record: one 4-wide multiply-add per node, over all 8 node
    // slots (the weights past L.nodes are 0, the unused slots repeat node 0): a fixed count the
    // compiler unrolls, whatever the cell type
    using V4 = double __attribute__((vector_size(32)));
    V4 f = {0, 0, 0, 0};
    for (int k = 0; k < UnstructuredMesh::kMaxCellNodes; ++k) {
      V4 r;
      std::memcpy(&r, rec + UnstructuredMesh::kRecord * std::ptrdiff_t(nd[k]) + 3, sizeof r);
      f += L.weights[k] * r;
    }
    u = f[0], v = f[1], w = f[2], rho = f[3];
  } else if (L.status == LocateStatus::Outside) {
    if (L.boundary >= 0 && m.isWall(L.boundary)) {
      flag = kernel::kFlowWall;
    } else if (opt_.outside == OutsidePolicy::Freestream) {
      u = opt_.freestream[0];
      v = opt_.freestream[1];
      w = opt_.freestream[2];
    } else {
      flag = kernel::kFlowOutside;
    }
  } else {
    flag = kernel::kFlowFailed;
  }
  q.u[i] = u;
  q.v[i] = v;
  q.w[i] = w;
  if (q.rho && m.hasDensity()) q.rho[i] = rho;
  if (q.flag) q.flag[i] = flag;
  if (q.cell) q.cell[i] = L.cell;
  if (keep_xi)
    for (int a = 0; a < 3; ++a) q.xi[a][i] = L.status == LocateStatus::Inside ? L.xi[a] : std::nan("");
}

Vec3 MeshFlowField::velocityAt(const Vec3& p, std::int32_t hint, std::uint8_t* flag, std::int32_t* cell) const {
  std::int32_t c = hint;
  const kernel::PointSample r = kernel::samplePoint(*this, p, &c);
  if (flag) *flag = r.flag;
  if (cell) *cell = c;
  return r.velocity;
}

int MeshFlowField::boundaryAt(const Vec3& p, std::int32_t hint) const { return hullFaceAt(p, hint).boundary; }

MeshFlowField::HullFace MeshFlowField::hullFaceAt(const Vec3& p, std::int32_t hint) const {
  const UnstructuredMesh& m = *mesh_;
  Location L = locator_->find(p, hint);
  HullFace h;
  if (L.status == LocateStatus::Outside) {
    h.boundary = L.boundary;
    if (L.boundary < 0 || L.cell < 0) return h;
    // Of the hull cell's faces on that boundary, the one whose plane p is farthest outside of...
    double best = -std::numeric_limits<double>::infinity();
    Vec3 normal{0, 0, 0};
    for (int f = 0; f < m.faceCount(L.cell); ++f) {
      const std::int32_t nb = m.neighbour(L.cell, f);
      if (!UnstructuredMesh::isBoundary(nb) || UnstructuredMesh::boundaryIndex(nb) != L.boundary) continue;
      Vec3 n{0, 0, 0};  // (left unset for a degenerate face, whose distance is -inf)
      const double d = outsideDistance(m, L.cell, f, p, &n);
      if (h.face < 0 || d > best) best = d, h.cell = L.cell, h.face = f, normal = n;
    }
    if (h.face < 0 || !(best > 0)) return h;
    // ... but the walk may have left through a face next to the one under p (p near an edge):
    // p moved back onto the wall along that face's normal, just inside, is in the cell under p.
    const double back = best * (1 + 1e-9);
    const Vec3 q{p[0] - back * normal[0], p[1] - back * normal[1], p[2] - back * normal[2]};
    const Location Q = locator_->find(q, L.cell);
    if (Q.status != LocateStatus::Inside) return h;
    L = Q;
  } else if (L.status != LocateStatus::Inside) {
    return h;
  }
  // On the hull (an impact point located to round-off lies on the wall, inside its cell): the
  // hull face of the cell that p is closest to, if within kOnHull of it (parametric).
  constexpr double kOnHull = 1e-6;
  double v[elements::kMaxFaces];
  elements::faceViolations(m.cellType(L.cell), L.xi, v);
  double best_v = -kOnHull;
  for (int f = 0; f < m.faceCount(L.cell); ++f) {
    const std::int32_t nb = m.neighbour(L.cell, f);
    if (UnstructuredMesh::isBoundary(nb) && v[f] >= best_v)
      best_v = v[f], h.boundary = UnstructuredMesh::boundaryIndex(nb), h.cell = L.cell, h.face = f;
  }
  return h;
}

}  // namespace icetraj::mesh
