#include "mesh/mesh_flow.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <vector>

#include "kernel/force_inline.hpp"
#include "kernel/error.hpp"
#include "kernel/vec3.hpp"
#include "mesh/detail/lane_cache.hpp"
#include "mesh/detail/morton.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

namespace {
/// Signed distance of p outside the plane of local face f of cell c (outward normal from the
/// face's first three nodes; 2D: the edge's outward normal in the x-y plane), and that unit normal.
double outsideDistance(const UnstructuredMesh& m, std::int32_t c, int f, const Vec3& p, Vec3* unit_normal) {
  std::int32_t nodes[4];
  const int k = m.faceNodes(c, f, nodes);
  const Vec3 a = m.node(nodes[0]), b = m.node(nodes[1]);
  // (2D: cells are counterclockwise, so the edge's right-hand side is out)
  const Vec3 n = k == 2 ? Vec3{b[1] - a[1], -(b[0] - a[0]), 0}
                        : kernel::cross(kernel::sub(b, a), kernel::sub(m.node(nodes[2]), a));
  const double len = kernel::norm(n);
  if (len == 0) return -std::numeric_limits<double>::infinity();
  *unit_normal = {n[0] / len, n[1] / len, n[2] / len};  // (divided: unit() multiplies by 1 / len)
  return kernel::dot(kernel::sub(p, a), n) / len;
}
}  // namespace


using kernel::FlowQuery;

MeshFlowField::MeshFlowField(UnstructuredMesh mesh, const MeshFlowOptions& options) : opt_(options) {
  auto own = std::make_shared<UnstructuredMesh>(std::move(mesh));
  own_mesh_ = own.get();
  mesh_ = std::move(own);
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
  setFreestreamDensity();
}

void MeshFlowField::setNodeVelocity(const double* uvw, std::size_t count) {
  if (!own_mesh_) throw Error("MeshFlowField::setNodeVelocity: the field shares its mesh");
  own_mesh_->setNodeVelocity(uvw, count);
  // A new id: FlowField's assignment gives one (lane caches keyed by the old one are not read).
  kernel::FlowField::operator=(*this);
}

void MeshFlowField::setNodeDensity(const double* rho, std::size_t count) {
  if (!own_mesh_) throw Error("MeshFlowField::setNodeDensity: the field shares its mesh");
  own_mesh_->setNodeDensity(rho, count);
  setFreestreamDensity();
  kernel::FlowField::operator=(*this);
}

void MeshFlowField::setFreestreamDensity() {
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

std::size_t MeshFlowField::laneCacheColumns() const {
  return detail::lane_cache::columns(mesh_->hasDensity() ? 4 : 3);
}

void MeshFlowField::sample(const FlowQuery& q) const {
  if (q.cache && q.cell && q.xi[0] && q.xi[1] && q.xi[2] && laneCacheColumns() > 0) {
    sampleCached(q);
    return;
  }
  // Lanes are located kChunk at a time (CellLocator::findBatch tests their hint cells together);
  // each lane's answer is the one it would get on its own, whatever the batch.
  const bool warm = q.cell && q.xi[0] && q.xi[1] && q.xi[2];  // Newton starts in and out
  auto locate = [&](Location* loc, std::int32_t* no_hint, std::size_t chunk) {
    std::fill(no_hint, no_hint + chunk, -1);
    for (std::size_t i0 = 0; i0 < q.n; i0 += chunk) {
      const std::size_t nn = std::min(chunk, q.n - i0);
      const std::uint8_t* act = q.active ? q.active + i0 : nullptr;
      const double* start[3];
      if (warm)
        for (int a = 0; a < 3; ++a) start[a] = q.xi[a] + i0;
      locator_->findBatch(nn, q.x + i0, q.y + i0, q.z + i0, act, q.cell ? q.cell + i0 : no_hint,
                          warm ? start : nullptr, loc);
      for (std::size_t j = 0; j < nn; ++j)
        if (!act || act[j]) store(q, i0 + j, loc[j], warm);
    }
  };
  // (One point, as the integrator's lane-by-lane event and switch searches ask: a chunk of 64
  // Locations to initialise took most of such a call.)
  constexpr std::size_t kChunk = 64;
  if (q.n == 1) {
    Location loc[1];
    std::int32_t no_hint[1];
    locate(loc, no_hint, 1);
  } else {
    Location loc[kChunk];
    std::int32_t no_hint[kChunk];
    locate(loc, no_hint, kChunk);
  }
}

void MeshFlowField::sampleCached(const FlowQuery& q) const {
  // (the map type once per call, not per lane: a 2D mesh holds only 2D cells)
  if (mesh_->dimension() == 2)
    sampleCachedT<detail::CachedMap2>(q);
  else
    sampleCachedT<detail::CachedMap4>(q);
}

// ---- the lane cache's pass (sampleCachedT) -------------------------------------------------------
// A hot kernel: settleBlock and the steps it calls are ICETRAJ_INLINE, so that the pass compiles to
// the one loop it was written as, its vectors in registers; only locateDeferred (the lanes the
// cache does not settle) is a call.

/// sampleCachedT's state: the query, the mesh, and the lanes deferred to the locator.
template <class Map>
struct MeshFlowField::CachedPass {
  static constexpr int D = Map::kDim;  // 2: r, s (the extrusion's t is 0)
  using B4 = detail::B4;
  using V4 = detail::V4;
  static constexpr int kPack = detail::kPack;

  const MeshFlowField& field;
  const FlowQuery& q;
  const UnstructuredMesh& m;
  const int comps;                 // 3, or 4 with density
  const std::size_t block_doubles;  // one cache block: kPack lanes' entries
  const double owner;              // lane_cache::ownerOf(this field's id)
  // The lanes the cache does not settle, located together (findBatch packs their cells by type):
  // the lane, the cell its search starts in, and whether its Newton start is its last xi.
  static constexpr int kMaxPending = 256;
  std::uint32_t pending[kMaxPending];
  std::int32_t from[kMaxPending];
  bool keep_start[kMaxPending];
  int n_pending = 0;

  CachedPass(const MeshFlowField& f, const FlowQuery& query)
      : field(f),
        q(query),
        m(*f.mesh_),
        comps(m.hasDensity() ? 4 : 3),
        block_doubles(kPack * f.laneCacheColumns()),
        owner(detail::lane_cache::ownerOf(f.id())) {}

  double* blockOf(std::size_t i) const { return q.cache + (i / kPack) * block_doubles; }

  ICETRAJ_INLINE void settleBlock(std::size_t i);
  ICETRAJ_INLINE B4 cachedLanes(std::size_t i, int lanes, const double* block) const;
  ICETRAJ_INLINE void deferMisses(std::size_t i, int lanes, B4 hit);
  ICETRAJ_INLINE V4 predict(const Map& M, const double* block, const V4* pl, V4* pred) const;
  ICETRAJ_INLINE void newtonStart(const Map& M, std::size_t i, int lanes, const V4* pred, B4 predicted, V4* start) const;
  ICETRAJ_INLINE void renewEntries(double* block, const Map& M, B4 renew, const V4* X, const V4* pl,
                                   const V4 (*Jinv)[D]) const;
  ICETRAJ_INLINE void storeBlock(std::size_t i, const V4* f, const V4* X) const;
  ICETRAJ_INLINE void settleLanes(std::size_t i, int lanes, const double* block, const Map& M, B4 hit, B4 accept,
                                  B4 converged, V4 violation, const V4* f, const V4* X);
  ICETRAJ_INLINE void defer(std::size_t i, std::int32_t c, bool start);
  void locateDeferred();
};

template <class Map>
void MeshFlowField::sampleCachedT(const FlowQuery& q) const {
  CachedPass<Map> pass(*this, q);
  for (std::size_t i = 0; i < q.n; i += detail::kPack) pass.settleBlock(i);
  if (pass.n_pending > 0) pass.locateDeferred();
}

// One block of kPack lanes: those in their cached cell are settled from the cache (Newton from a
// predicted start, the inside test, the field), the others deferred to the locator.
template <class Map>
void MeshFlowField::CachedPass<Map>::settleBlock(std::size_t i) {
  const int lanes = int(std::min<std::size_t>(kPack, q.n - i));
  double* block = blockOf(i);
  const B4 hit = cachedLanes(i, lanes, block);
  if (!(hit[0] & hit[1] & hit[2] & hit[3])) deferMisses(i, lanes, hit);
  if (!detail::any4(hit)) return;
  const Map M(block);
  // (2D: the components past D stay 0)
  const double* pos[3] = {q.x + i, q.y + i, q.z + i};
  V4 pl[3] = {}, pred[3] = {}, start[3] = {}, X[3] = {}, Jinv[D][D] = {};
  for (int a = 0; a < D; ++a) pl[a] = detail::loadLanes(pos[a], lanes) - M.X0[a];
  const V4 move = predict(M, block, pl, pred);
  // (NaN fails: no prediction. A move of half a cell or more, e.g. a lane whose point jumped while
  // it kept its cell hint, is an extrapolation, not a prediction.)
  // An affine cell's prediction is its answer (lane_cache::kAffine): such lanes skip Newton, and
  // their entries are never written back, so that the answer is J^-1 (p - X0) whatever the
  // lanes beside them do.
  const B4 affine = detail::load4(block + kPack * detail::lane_cache::kAffine) != 0;
  const B4 newton = hit & ~affine;
  B4 predicted = (move < 0.5) & (pred[0] == pred[0]) & (pred[1] == pred[1]) & (pred[2] == pred[2]);
  if constexpr (D == 3) predicted &= ~M.is_pyramid | (pred[2] < 0.9);
  predicted |= affine;
  for (int a = 0; a < D; ++a) start[a] = pred[a];
  if (!(predicted[0] & predicted[1] & predicted[2] & predicted[3])) newtonStart(M, i, lanes, pred, predicted, start);
  // An affine lane's answer counts as converged unless the point is far from the cell (beyond
  // kFarStep in xi), where Newton's first step would have failed: such a lane is located again
  // from its own cell, as before, not walked on from a neighbour.
  const B4 near = detail::maxAbs3(pred) <= detail::kFarStep;
  B4 converged = hit & near;
  if (detail::any4(newton)) {
    const B4 newton_converged = detail::newtonCached(M, pl, start, newton, X, Jinv);
    for (int a = 0; a < D; ++a) X[a] = affine ? pred[a] : X[a];
    converged = affine ? converged : newton_converged;
  } else {
    for (int a = 0; a < D; ++a) X[a] = pred[a];  // all affine: no Newton (a tetrahedral mesh)
  }
  V4 violation, f[4];
  const B4 ok = detail::insideCached(M, X, &violation);
  detail::fieldCached(M, X, comps, f);
  const B4 accept = converged & ok & hit;
  // The accepted lanes' last answer, for the next query's predictor (the others keep theirs;
  // affine lanes need none).
  const B4 renew = accept & ~affine;
  if (detail::any4(renew)) renewEntries(block, M, renew, X, pl, Jinv);
  if (accept[0] & accept[1] & accept[2] & accept[3])
    storeBlock(i, f, X);  // all four (the usual case): vector stores
  else
    settleLanes(i, lanes, block, M, hit, accept, converged, violation, f, X);
}

// The lanes in their cached cell: active, and the key is this field's for their cell hint.
template <class Map>
detail::B4 MeshFlowField::CachedPass<Map>::cachedLanes(std::size_t i, int lanes, const double* block) const {
  namespace lc = detail::lane_cache;
  B4 hit{};
  if (lanes == kPack) {
    const std::int32_t* h = q.cell + i;
    const V4 hv = {double(h[0]), double(h[1]), double(h[2]), double(h[3])};
    hit = (hv >= 0) & (detail::load4(block + kPack * lc::kKey) == hv + 1) &
          (detail::load4(block + kPack * lc::kOwner) == owner);
    if (q.active) {
      std::uint32_t a4;
      std::memcpy(&a4, q.active + i, sizeof a4);
      if (a4 != 0x01010101u)
        for (int l = 0; l < kPack; ++l) hit[l] = q.active[i + std::size_t(l)] ? hit[l] : 0;
    }
  } else {
    for (int l = 0; l < lanes; ++l) {
      const std::int32_t h = q.cell[i + std::size_t(l)];
      hit[l] = (!q.active || q.active[i + std::size_t(l)]) && h >= 0 && block[kPack * lc::kKey + l] == lc::keyOf(h) &&
                       block[kPack * lc::kOwner + l] == owner
                   ? -1
                   : 0;
    }
  }
  return hit;
}

// The active lanes not in their cached cell go to the locator from their cell hint.
template <class Map>
void MeshFlowField::CachedPass<Map>::deferMisses(std::size_t i, int lanes, B4 hit) {
  for (int l = 0; l < lanes; ++l) {
    const std::size_t il = i + std::size_t(l);
    if (!hit[l] && (!q.active || q.active[il])) defer(il, q.cell[il], true);
  }
}

// The lane's last answer in this cell moved by the inverse Jacobian there (Newton's first step,
// without evaluating the map): one iteration fewer for a point a few % of a cell from the last.
// Returns how far that moves (max |d xi|).
template <class Map>
detail::V4 MeshFlowField::CachedPass<Map>::predict(const Map& M, const double* block, const V4* pl, V4* pred) const {
  namespace lc = detail::lane_cache;
  V4 pc[3] = {};
  for (int a = 0; a < D; ++a) pc[a] = detail::load4(block + kPack * (lc::kPLast + a)) - M.X0[a];
  V4 move{};
  for (int a = 0; a < D; ++a) {
    V4 d{};
    for (int b = 0; b < D; ++b) d += detail::load4(block + kPack * (lc::kJinv + 3 * a + b)) * (pl[b] - pc[b]);
    pred[a] = detail::load4(block + kPack * (lc::kXiLast + a)) + d;
    move = detail::max4(move, detail::abs4(d));
  }
  return move;
}

// No prediction (the cell just entered; a pyramid's near its apex): the lane's last xi where it
// lies in the reference element (newtonStart's rule), else the centre.
template <class Map>
void MeshFlowField::CachedPass<Map>::newtonStart(const Map& M, std::size_t i, int lanes, const V4* pred, B4 predicted,
                                                 V4* start) const {
  V4 given[3] = {};
  for (int a = 0; a < D; ++a) given[a] = detail::loadLanes(q.xi[a] + i, lanes);
  const B4 finite = (given[0] == given[0]) & (given[1] == given[1]) & (given[2] == given[2]);
  B4 use = finite & (M.violation(given) <= 1e-6);
  if constexpr (D == 3) use &= ~M.is_pyramid | (given[2] < 0.9);
  for (int a = 0; a < D; ++a) start[a] = predicted ? pred[a] : use ? given[a] : detail::centreOf(M.kind, a);
}

// The renewed lanes' xi, point and inverse Jacobian into their entries (the others keep theirs).
template <class Map>
void MeshFlowField::CachedPass<Map>::renewEntries(double* block, const Map& M, B4 renew, const V4* X, const V4* pl,
                                                  const V4 (*Jinv)[D]) const {
  namespace lc = detail::lane_cache;
  const bool every = renew[0] & renew[1] & renew[2] & renew[3];
  auto keep = [&](int k, V4 v) {
    detail::store4(block + kPack * k, every ? v : renew ? v : detail::load4(block + kPack * k));
  };
  for (int a = 0; a < D; ++a) {
    keep(lc::kXiLast + a, X[a]);
    keep(lc::kPLast + a, pl[a] + M.X0[a]);
    for (int b = 0; b < D; ++b) keep(lc::kJinv + 3 * a + b, Jinv[a][b]);
  }
}

// All four lanes accepted: their answers as vector stores.
template <class Map>
void MeshFlowField::CachedPass<Map>::storeBlock(std::size_t i, const V4* f, const V4* X) const {
  detail::store4(q.u + i, f[0]);
  detail::store4(q.v + i, f[1]);
  detail::store4(q.w + i, f[2]);
  if (q.rho && comps == 4) detail::store4(q.rho + i, f[3]);
  if (q.flag) {
    constexpr std::uint32_t kOk4 = 0x01010101u * kernel::kFlowOk;
    std::memcpy(q.flag + i, &kOk4, sizeof kOk4);
  }
  for (int a = 0; a < 3; ++a) detail::store4(q.xi[a] + i, X[a]);
}

// Lane by lane: an accepted lane's answer stored; a lane just outside its interior cell deferred to
// the neighbour across the violated face; any other cached lane deferred to its own cell.
template <class Map>
void MeshFlowField::CachedPass<Map>::settleLanes(std::size_t i, int lanes, const double* block, const Map& M, B4 hit,
                                                 B4 accept, B4 converged, V4 violation, const V4* f, const V4* X) {
  namespace lc = detail::lane_cache;
  for (int l = 0; l < lanes; ++l) {
    if (!hit[l]) continue;
    const std::size_t il = i + std::size_t(l);
    if (accept[l]) {
      q.u[il] = f[0][l];
      q.v[il] = f[1][l];
      q.w[il] = f[2][l];
      if (q.rho && comps == 4) q.rho[il] = f[3][l];
      if (q.flag) q.flag[il] = kernel::kFlowOk;
      for (int a = 0; a < 3; ++a) q.xi[a][il] = X[a][l];
      continue;
    }
    const std::int32_t c = q.cell[il];
    if (converged[l] && violation[l] > elements::kInsideTol && block[kPack * lc::kInterior + l] != 0) {
      // Just outside an interior cell (converged, or affine and near: a small step of a
      // trajectory): the walk goes on from the neighbour across the violated parametric face,
      // without testing this cell again. (The locator's own test may pick the face whose plane the
      // point is clearly beyond instead; inside the mesh either walk ends in the cell that holds the
      // point. Next to the hull, where the face decides between a wall hit and the far field, the
      // locator decides from the cell itself, exactly as without the cache.)
      // (the cell's type and neighbours from the cache entry: no mesh data read)
      const double x3[3] = {X[0][l], X[1][l], X[2][l]};
      int face;
      elements::violation(detail::cellTypeOfKind(int(M.kind[l])), x3, &face);
      defer(il, std::int32_t(block[kPack * (lc::kNeighbours + face) + l]), false);
      continue;
    }
    defer(il, c, true);
  }
}

template <class Map>
void MeshFlowField::CachedPass<Map>::defer(std::size_t i, std::int32_t c, bool start) {
  if (n_pending == kMaxPending) locateDeferred();
  if (c >= 0 && c < m.cellCount()) {  // (what the search reads first, asked for now)
    __builtin_prefetch(m.cellNodeSlots(c));
    __builtin_prefetch(m.types() + c);
  }
  pending[n_pending] = static_cast<std::uint32_t>(i), from[n_pending] = c, keep_start[n_pending++] = start;
}

// The deferred lanes located together, their answers stored and their new cells cached.
template <class Map>
void MeshFlowField::CachedPass<Map>::locateDeferred() {
  namespace lc = detail::lane_cache;
  // The node records of the cells the lanes start in, fetched for all of them before any is
  // tested (their node slots were asked for when the lanes were deferred): the misses overlap.
  const double* rec = m.nodeRecords();
  for (int k = 0; k < n_pending; ++k) {
    if (from[k] < 0 || from[k] >= m.cellCount()) continue;
    const std::int32_t* nd = m.cellNodeSlots(from[k]);
    for (int j = 0; j < UnstructuredMesh::kMaxCellNodes; ++j)
      __builtin_prefetch(rec + UnstructuredMesh::kRecord * std::ptrdiff_t(nd[j]));
  }
  double px[kMaxPending], py[kMaxPending], pz[kMaxPending], sx[3][kMaxPending];
  for (int k = 0; k < n_pending; ++k) {
    const std::uint32_t i = pending[k];
    px[k] = q.x[i], py[k] = q.y[i], pz[k] = q.z[i];
    for (int a = 0; a < 3; ++a) sx[a][k] = keep_start[k] ? q.xi[a][i] : std::nan("");
  }
  const double* starts[3] = {sx[0], sx[1], sx[2]};
  Location loc[kMaxPending];
  field.locator_->findBatch(std::size_t(n_pending), px, py, pz, nullptr, from, starts, loc);
  for (int k = 0; k < n_pending; ++k) {
    const std::uint32_t i = pending[k];
    field.store(q, i, loc[k], true);
    double* block = blockOf(i);
    const int kind = loc[k].status == LocateStatus::Inside ? detail::laneCacheKind(m.cellType(loc[k].cell)) : -1;
    if (kind >= 0)
      detail::fillLaneCache(m, field.id(), loc[k].cell, kind, comps, block, int(i % kPack));
    else
      block[kPack * lc::kKey + i % kPack] = 0;
  }
  n_pending = 0;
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

void MeshFlowField::sampleScattered(const FlowQuery& q) const { sampleScattered(q, nullptr); }

void MeshFlowField::sampleScattered(const FlowQuery& q, std::uint8_t* inside) const {
  const UnstructuredMesh& m = *mesh_;
  const Vec3 lo = m.lower(), hi = m.upper();
  const std::vector<std::size_t> order = detail::localityOrder(q.n, q.x, q.y, q.z, lo.data(), hi.data(), m.dimension());
  // Runs of kChunk points of that order, each gathered, sampled with no hints and scattered back,
  // handed to the threads as they come free (points outside the mesh cost far more).
  constexpr std::size_t kChunk = 64;
  const std::int64_t chunks = std::int64_t((q.n + kChunk - 1) / kChunk);
  const bool rho_out = q.rho && m.hasDensity();
  std::exception_ptr error;  // (an exception must not leave the OpenMP region)
#pragma omp parallel for schedule(dynamic) if (chunks > 4)
  for (std::int64_t c = 0; c < chunks; ++c) {
    const std::size_t k0 = std::size_t(c) * kChunk, k1 = std::min(q.n, k0 + kChunk);
    double x[kChunk], y[kChunk], z[kChunk], u[kChunk], v[kChunk], w[kChunk], rho[kChunk];
    std::uint8_t act[kChunk], flag[kChunk];
    std::int32_t cell[kChunk];
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t i = order[k], j = k - k0;
      x[j] = q.x[i], y[j] = q.y[i], z[j] = q.z[i];
      act[j] = !q.active || q.active[i];
      cell[j] = -1;
    }
    FlowQuery s;
    s.n = k1 - k0;
    s.x = x, s.y = y, s.z = z, s.active = act;
    s.u = u, s.v = v, s.w = w, s.rho = rho_out ? rho : nullptr;
    s.cell = cell, s.flag = flag;
    Location loc[kChunk];
    try {
      // sample(s) with no hints, as its own steps: findBatch (each lane's answer the one it gets
      // alone) and store, keeping where each point was found
      locator_->findBatch(s.n, x, y, z, act, cell, nullptr, loc);
      for (std::size_t j = 0; j < s.n; ++j)
        if (act[j]) store(s, j, loc[j], false);
    } catch (...) {
#pragma omp critical(icetraj_sample_scattered)
      if (!error) error = std::current_exception();
      continue;
    }
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t i = order[k], j = k - k0;
      if (!act[j]) continue;
      q.u[i] = u[j], q.v[i] = v[j], q.w[i] = w[j];
      if (rho_out) q.rho[i] = rho[j];
      if (q.flag) q.flag[i] = flag[j];
      if (q.cell) q.cell[i] = cell[j];
      if (inside) inside[i] = loc[j].status == LocateStatus::Inside;
    }
  }
  if (error) std::rethrow_exception(error);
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
