#include "mesh/cell_locator.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "kernel/error.hpp"
#include "mesh/detail/cell_test.hpp"
#include "mesh/detail/float_round.hpp"
#include "mesh/detail/morton.hpp"
#include "mesh/detail/packed_test.hpp"

namespace icetraj::mesh {

namespace {

using detail::CellOutcome;
using detail::CellTest;

// ---- Embree errors -> exceptions ---------------------------------------------------------------
// Embree reports errors through the device error function (and rtcGetDeviceError); C callbacks
// must not throw through Embree, so the message is kept and rethrown after each setup call.

thread_local std::string t_embree_error;

const char* errorName(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "error";
}

void onEmbreeError(void*, RTCError code, const char* str) {
  t_embree_error = std::string(errorName(code)) + (str && *str ? std::string(": ") + str : std::string());
}

void throwIfEmbreeError(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e == RTC_ERROR_NONE && t_embree_error.empty()) return;
  std::string msg = t_embree_error.empty() ? std::string(errorName(e)) : t_embree_error;
  t_embree_error.clear();
  throw Error(std::string("CellLocator: Embree ") + what + " failed: " + msg);
}

bool onEmbreeMemory(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(static_cast<long long>(bytes), std::memory_order_relaxed);
  return true;
}

using detail::roundDown;
using detail::roundUp;

// ---- callbacks -----------------------------------------------------------------------------------

/// Per-query state of a BVH search (on the caller's stack: queries are thread-safe).
struct BvhSearch {
  const UnstructuredMesh* mesh;
  double p[3];
  std::int32_t cell = -1;    // first cell whose exact test says inside
  std::int32_t failed = -1;  // a cell whose inverse map failed (reported if no cell holds p)
  CellTest test;
  // rtcPointQuery: the cells whose boxes hold p, in traversal order, tested after the traversal.
  // A cold query waits on memory: its cells' node slots and records are fetched together, while
  // Embree traverses, instead of one cell after another (mesh_bench's cold queries: 10-30% faster).
  static constexpr int kMaxCandidates = 32;
  int candidates = 0;
  std::int32_t candidate[kMaxCandidates];
};

/// rtcOccluded1 context: Embree passes it to the occlusion callback.
struct RayContext {
  RTCIntersectContext ctx;
  BvhSearch* search;
};

void cellBounds(const RTCBoundsFunctionArguments* args) {
  const auto* m = static_cast<const UnstructuredMesh*>(args->geometryUserPtr);
  const auto c = static_cast<std::int32_t>(args->primID);
  const std::int32_t* nd = m->cellNodes(c);
  const int n = m->cellNodeCount(c);
  const double* xs[3] = {m->x(), m->y(), m->z()};
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = xs[a][nd[0]];
  for (int k = 1; k < n; ++k)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], xs[a][nd[k]]), hi[a] = std::max(hi[a], xs[a][nd[k]]);
  const double ext = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // Twice the exact test's own box padding (which covers its inside tolerance), then rounded
  // outward to float: every point the exact test accepts lies in the box, and rounding the query
  // point to float cannot take it out (rounding is monotonic).
  const double pad = 2 * detail::kBoxPad * ext;
  RTCBounds* b = args->bounds_o;
  b->lower_x = roundDown(lo[0] - pad);
  b->lower_y = roundDown(lo[1] - pad);
  b->upper_x = roundUp(hi[0] + pad);
  b->upper_y = roundUp(hi[1] + pad);
  if (m->dimension() == 2) {
    b->lower_z = -1.0f;  // 2D: nodes and queries at z = 0
    b->upper_z = 1.0f;
  } else {
    b->lower_z = roundDown(lo[2] - pad);
    b->upper_z = roundUp(hi[2] + pad);
  }
}

inline void visitCell(BvhSearch* s, std::int32_t c) {
  CellTest t;
  detail::testCell(*s->mesh, c, s->p, t, /*prefilter=*/true);
  if (t.outcome == CellOutcome::Inside) {
    s->cell = c;
    s->test = t;
  } else if (t.outcome == CellOutcome::Failed && s->failed < 0) {
    s->failed = c;
  }
}

bool pointQueryCell(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<BvhSearch*>(args->userPtr);
  const auto c = static_cast<std::int32_t>(args->primID);
  if (s->candidates < BvhSearch::kMaxCandidates) {
    s->candidate[s->candidates++] = c;
    __builtin_prefetch(s->mesh->cellNodeSlots(c));
    __builtin_prefetch(s->mesh->types() + c);
  } else if (s->cell < 0) {
    visitCell(s, c);  // more boxes than the list holds (a point on a vertex of many cells): test now
  }
  return false;
}

bool countCell(RTCPointQueryFunctionArguments* args) {
  ++*static_cast<int*>(args->userPtr);
  return false;
}

/// After rtcPointQuery: the listed cells in turn until one holds the point (their node records
/// requested first, all at once).
void testCandidates(BvhSearch& s) {
  if (s.cell >= 0) return;  // found while the list was full
  const double* rec = s.mesh->nodeRecords();
  for (int k = 0; k < s.candidates; ++k) {
    const std::int32_t* nd = s.mesh->cellNodeSlots(s.candidate[k]);
    for (int j = 0; j < UnstructuredMesh::kMaxCellNodes; ++j)
      __builtin_prefetch(rec + UnstructuredMesh::kRecord * std::ptrdiff_t(nd[j]));
  }
  for (int k = 0; k < s.candidates && s.cell < 0; ++k) visitCell(&s, s.candidate[k]);
}

void occludedCell(const RTCOccludedFunctionNArguments* args) {
  if (args->valid[0] == 0) return;  // rtcOccluded1: N = 1
  BvhSearch* s = reinterpret_cast<RayContext*>(args->context)->search;
  visitCell(s, static_cast<std::int32_t>(args->primID));
  // tfar = -inf marks the ray occluded, which ends Embree's traversal at this first hit.
  if (s->cell >= 0) RTCRayN_tfar(args->ray, args->N, 0) = -std::numeric_limits<float>::infinity();
}

void intersectNothing(const RTCIntersectFunctionNArguments*) {}

struct NearestSearch {
  const UnstructuredMesh* mesh;
  double p[3];
  double best2 = std::numeric_limits<double>::infinity();
  std::int32_t cell = -1;
};

bool nearestCentroid(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<NearestSearch*>(args->userPtr);
  const auto c = static_cast<std::int32_t>(args->primID);
  const Vec3 g = s->mesh->cellCentroid(c);
  const double d2 = (g[0] - s->p[0]) * (g[0] - s->p[0]) + (g[1] - s->p[1]) * (g[1] - s->p[1]) +
                    (s->mesh->dimension() == 2 ? 0.0 : (g[2] - s->p[2]) * (g[2] - s->p[2]));
  if (d2 < s->best2) {
    s->best2 = d2;
    s->cell = c;
    // Shrinking the radius to the best centroid distance so far culls every box farther away.
    args->query->radius = roundUp(std::sqrt(d2));
    return true;
  }
  return false;
}

/// rtcPointQuery at p (z already 0 in 2D) with the given radius: fn(args) for each cell met.
void pointQuery(RTCScene scene, const double* p, float radius, RTCPointQueryFunction fn, void* user) {
  RTCPointQuery pq;
  pq.x = static_cast<float>(p[0]);
  pq.y = static_cast<float>(p[1]);
  pq.z = static_cast<float>(p[2]);
  pq.time = 0.0f;
  pq.radius = radius;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(scene, &pq, &ctx, fn, user);
}

void fillInside(Location& L, std::int32_t c, const CellTest& t) {
  L.status = LocateStatus::Inside;
  L.cell = c;
  L.boundary = -1;
  L.nodes = t.nodes;
  for (int a = 0; a < 3; ++a) L.xi[a] = t.xi[a];
  // all kMaxNodes weights (0 past t.nodes): a fixed-size copy is two vector moves, where a loop to
  // t.nodes became a call to memcpy
  static_assert(sizeof L.weights == sizeof t.N);
  std::memcpy(L.weights, t.N, sizeof t.N);
}

}  // namespace

struct CellLocator::Impl {
  const UnstructuredMesh* mesh = nullptr;
  Options opt;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::atomic<long long> bytes{0};
  std::size_t bvh_bytes = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

CellLocator::CellLocator(const UnstructuredMesh& mesh) : CellLocator(mesh, Options{}) {}

CellLocator::CellLocator(const UnstructuredMesh& mesh, const Options& options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.mesh = &mesh;
  I.opt = options;
  if (I.opt.max_hops < 0) I.opt.max_hops = 0;
  ICETRAJ_CHECK(mesh.cellCount() > 0, "CellLocator: the mesh has no cells");
  I.device = rtcNewDevice("verbose=0");
  if (!I.device) throwIfEmbreeError(nullptr, "rtcNewDevice");
  rtcSetDeviceErrorFunction(I.device, onEmbreeError, nullptr);
  rtcSetDeviceMemoryMonitorFunction(I.device, onEmbreeMemory, &I.bytes);
  I.scene = rtcNewScene(I.device);
  throwIfEmbreeError(I.device, "rtcNewScene");
  rtcSetSceneFlags(I.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(I.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_USER);
  throwIfEmbreeError(I.device, "rtcNewGeometry");
  rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(mesh.cellCount()));
  rtcSetGeometryUserData(g, const_cast<UnstructuredMesh*>(&mesh));
  rtcSetGeometryBoundsFunction(g, cellBounds, const_cast<UnstructuredMesh*>(&mesh));
  rtcSetGeometryIntersectFunction(g, intersectNothing);
  rtcSetGeometryOccludedFunction(g, occludedCell);
  rtcCommitGeometry(g);
  rtcAttachGeometry(I.scene, g);
  rtcReleaseGeometry(g);
  throwIfEmbreeError(I.device, "geometry setup");
  rtcCommitScene(I.scene);
  throwIfEmbreeError(I.device, "rtcCommitScene (BVH build)");
  I.bvh_bytes = static_cast<std::size_t>(std::max(0LL, I.bytes.load()));
}

CellLocator::~CellLocator() = default;
CellLocator::CellLocator(CellLocator&&) noexcept = default;
CellLocator& CellLocator::operator=(CellLocator&&) noexcept = default;

const UnstructuredMesh& CellLocator::mesh() const { return *impl_->mesh; }
const CellLocator::Options& CellLocator::options() const { return impl_->opt; }
std::size_t CellLocator::bvhBytes() const { return impl_->bvh_bytes; }

Location CellLocator::testCell(std::int32_t c, const Vec3& p) const {
  const UnstructuredMesh& m = *impl_->mesh;
  const double q[3] = {p[0], p[1], m.dimension() == 2 ? 0.0 : p[2]};
  CellTest t;
  detail::testCell(m, c, q, t);
  Location L;
  if (t.outcome == CellOutcome::Inside) {
    fillInside(L, c, t);
  } else {
    L.status = t.outcome == CellOutcome::Failed ? LocateStatus::Failed : LocateStatus::Outside;
    L.cell = c;
  }
  return L;
}

Location CellLocator::walk(const Vec3& p, std::int32_t start, int max_hops) const {
  return walkFrom(p, start, max_hops, nullptr);
}

Location CellLocator::walkFrom(const Vec3& p, std::int32_t start, int max_hops, const detail::CellTest* first,
                              std::int32_t prev, int hop0) const {
  const UnstructuredMesh& m = *impl_->mesh;
  const double q[3] = {p[0], p[1], m.dimension() == 2 ? 0.0 : p[2]};
  Location L;
  std::int32_t c = start;
  CellTest t;
  for (int hop = hop0;; ++hop) {
    if (hop == hop0 && first)
      t = *first;  // the packed test's verdict on the start cell
    else
      detail::testCell(m, c, q, t);
    L.hops = hop;
    if (t.outcome == CellOutcome::Inside) {
      fillInside(L, c, t);
      return L;
    }
    L.cell = c;
    if (t.outcome == CellOutcome::Failed) {
      L.status = LocateStatus::Failed;
      return L;
    }
    const std::int32_t nb = m.neighbour(c, t.face);
    L.status = LocateStatus::Outside;
    if (UnstructuredMesh::isBoundary(nb)) {
      L.boundary = UnstructuredMesh::boundaryIndex(nb);
      return L;
    }
    // Stepping straight back means the two cells disagree about their shared face (a far
    // extrapolation of one cell's inverse map): let the BVH decide.
    if (nb == prev || hop >= max_hops) {
      L.boundary = -1;
      return L;
    }
    prev = c;
    c = nb;
  }
}

Location CellLocator::findBvh(const Vec3& p, BvhQuery query) const {
  const Impl& I = *impl_;
  BvhSearch s;
  s.mesh = I.mesh;
  s.p[0] = p[0];
  s.p[1] = p[1];
  s.p[2] = I.mesh->dimension() == 2 ? 0.0 : p[2];
  if (query == BvhQuery::PointQuery) {
    pointQuery(I.scene, s.p, 0.0f, pointQueryCell, &s);
    testCandidates(s);
  } else {
    RayContext rc;
    rtcInitIntersectContext(&rc.ctx);
    rc.search = &s;
    RTCRay ray;
    ray.org_x = static_cast<float>(s.p[0]);
    ray.org_y = static_cast<float>(s.p[1]);
    ray.org_z = static_cast<float>(s.p[2]);
    // Direction (1, 1, 1): the slab tests then subtract exactly (1/dir = 1), and the zero-length
    // segment [0, 0] meets exactly the boxes that hold the origin.
    ray.dir_x = ray.dir_y = ray.dir_z = 1.0f;
    ray.tnear = 0.0f;
    ray.tfar = 0.0f;
    ray.time = 0.0f;
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(I.scene, &rc.ctx, &ray);
  }
  Location L;
  L.used_bvh = true;
  if (s.cell >= 0) {
    fillInside(L, s.cell, s.test);
  } else if (s.failed >= 0) {
    L.status = LocateStatus::Failed;
    L.cell = s.failed;
  }
  return L;
}

Location CellLocator::findBruteForce(const Vec3& p) const {
  const UnstructuredMesh& m = *impl_->mesh;
  const double q[3] = {p[0], p[1], m.dimension() == 2 ? 0.0 : p[2]};
  const double* rec = m.nodeRecords();
  const int dim = m.dimension();
  Location L;
  std::int32_t failed = -1;
  CellTest t;
  for (std::int32_t c = 0; c < m.cellCount(); ++c) {
    const std::int32_t* nd = m.cellNodes(c);
    const int n = m.cellNodeCount(c);
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a) {
      lo[a] = hi[a] = rec[UnstructuredMesh::kRecord * std::ptrdiff_t(nd[0]) + a];
      for (int k = 1; k < n; ++k) {
        const double v = rec[UnstructuredMesh::kRecord * std::ptrdiff_t(nd[k]) + a];
        lo[a] = std::min(lo[a], v), hi[a] = std::max(hi[a], v);
      }
    }
    const double pad = 2 * detail::kBoxPad * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    bool out = false;
    for (int a = 0; a < dim; ++a) out = out || q[a] < lo[a] - pad || q[a] > hi[a] + pad;
    if (out) continue;
    detail::testCell(m, c, q, t, /*prefilter=*/true);
    if (t.outcome == CellOutcome::Inside) {
      fillInside(L, c, t);
      return L;
    }
    if (t.outcome == CellOutcome::Failed && failed < 0) failed = c;
  }
  if (failed >= 0) {
    L.status = LocateStatus::Failed;
    L.cell = failed;
  }
  return L;
}

int CellLocator::bvhCandidates(const Vec3& p) const {
  const Impl& I = *impl_;
  const double q[3] = {p[0], p[1], I.mesh->dimension() == 2 ? 0.0 : p[2]};
  int count = 0;
  pointQuery(I.scene, q, 0.0f, countCell, &count);
  return count;
}

std::int32_t CellLocator::nearestCell(const Vec3& p) const {
  const Impl& I = *impl_;
  NearestSearch s;
  s.mesh = I.mesh;
  s.p[0] = p[0];
  s.p[1] = p[1];
  s.p[2] = I.mesh->dimension() == 2 ? 0.0 : p[2];
  pointQuery(I.scene, s.p, std::numeric_limits<float>::infinity(), nearestCentroid, &s);
  return s.cell;
}

namespace {

/// The packed hint test for the 3D types (0: hexahedron, 1: wedge, 2: pyramid, 3: tetrahedron), -1
/// for 2D meshes and no hint.
constexpr int kPackedKinds = 4;
int packedKind(const UnstructuredMesh& m, std::int32_t h) {
  if (h < 0 || h >= m.cellCount() || m.dimension() != 3) return -1;
  switch (m.cellType(h)) {
    case CellType::Hexahedron: return 0;
    case CellType::Wedge: return 1;
    case CellType::Pyramid: return 2;
    case CellType::Tetra: return 3;
    default: return -1;
  }
}

void testPackedKind(int kind, const UnstructuredMesh& m, const std::int32_t* cells, const double (*p)[3],
                    const double* const* start, int lanes, CellTest* r) {
  switch (kind) {
    case 0: detail::testPacked<CellType::Hexahedron>(m, cells, p, start, lanes, r); break;
    case 1: detail::testPacked<CellType::Wedge>(m, cells, p, start, lanes, r); break;
    case 2: detail::testPacked<CellType::Pyramid>(m, cells, p, start, lanes, r); break;
    default: detail::testPacked<CellType::Tetra>(m, cells, p, start, lanes, r); break;
  }
}

}  // namespace

Location CellLocator::find(const Vec3& p, std::int32_t hint, const double* xi_start) const {
  // One lane of findBatch: the two give the same bits by construction.
  // (no arithmetic on a null xi_start: undefined behaviour, which clang's UBSan reports)
  const double* start[3] = {xi_start, xi_start ? xi_start + 1 : nullptr, xi_start ? xi_start + 2 : nullptr};
  Location L;
  findBatch(1, &p[0], &p[1], &p[2], nullptr, &hint, xi_start ? start : nullptr, &L);
  return L;
}

std::int32_t CellLocator::packedFirstHop(std::int32_t hint, const detail::CellTest& r) const {
  const UnstructuredMesh& m = *impl_->mesh;
  if (r.face < 0 || impl_->opt.max_hops < 1) return -1;
  const std::int32_t nb = m.neighbour(hint, r.face);
  if (UnstructuredMesh::isBoundary(nb) || packedKind(m, nb) < 0) return -1;
  return nb;
}

Location CellLocator::findFrom(const Vec3& p, std::int32_t hint, const detail::CellTest* hint_test,
                              std::int32_t prev, int hop) const {
  const Impl& I = *impl_;
  const bool has_hint = hint >= 0 && hint < I.mesh->cellCount();
  Location w;
  if (has_hint) {
    w = walkFrom(p, hint, I.opt.max_hops, hint_test, prev, hop);
    if (w.status == LocateStatus::Inside) return w;
  }
  Location b = findBvh(p, I.opt.query);
  b.hops = w.hops;
  if (b.status == LocateStatus::Inside) return b;
  if (has_hint && w.status == LocateStatus::Outside && w.boundary >= 0) {
    w.used_bvh = true;  // the BVH confirmed: the point is behind the hull face the walk reached
    return w;
  }
  if (b.status == LocateStatus::Failed) return b;
  if (has_hint && w.status == LocateStatus::Failed) {
    w.used_bvh = true;
    return w;
  }
  // Outside, and no walk says through which face: walk from the nearest cell to find out.
  const std::int32_t near = nearestCell(p);
  if (near < 0) return b;
  Location w2 = walk(p, near, std::max(1000, I.opt.max_hops));
  w2.used_bvh = true;
  if (w2.status == LocateStatus::Inside) return w2;  // (the BVH and the walk agree by construction)
  Location out;
  out.status = LocateStatus::Outside;
  out.used_bvh = true;
  out.hops = w.hops + w2.hops;
  out.cell = w2.cell >= 0 ? w2.cell : near;
  out.boundary = w2.status == LocateStatus::Outside ? w2.boundary : -1;
  return out;
}

void CellLocator::findBatch(std::size_t n, const double* x, const double* y, const double* z,
                            const std::uint8_t* active, const std::int32_t* hint, const double* const* xi_start,
                            Location* out) const {
  const UnstructuredMesh& m = *impl_->mesh;
  constexpr std::size_t kChunk = 64;
  // A chunk's lanes to test in one round, by the packed kind of the cell each tests: the lane, its
  // cell, and (the first hop's round only) the cell it came from.
  struct Round {
    std::uint32_t lane[kPackedKinds][kChunk];
    std::int32_t cell[kPackedKinds][kChunk], from[kPackedKinds][kChunk];
    int count[kPackedKinds] = {};
    void add(int kind, std::uint32_t i, std::int32_t c) { lane[kind][count[kind]] = i, cell[kind][count[kind]++] = c; }
  };
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const std::size_t i1 = std::min(n, i0 + kChunk);
    // Round 0: lanes whose hint cell is 3D are tested kPack at a time, by type, from their Newton
    // starts. Round 1, the walk's first hop: a lane round 0 put outside across an interior face (one
    // in eight on a walk at 5% of a cell per step) is tested in that neighbour from its centre, as
    // the scalar walk would. The rest (no hint, 2D) and every lane the rounds do not settle take the
    // path of find(), lane by lane, the walk resuming from the packed verdict where there is one.
    Round rounds[2];
    for (std::size_t i = i0; i < i1; ++i) {
      if (active && !active[i]) continue;
      const std::int32_t h = hint ? hint[i] : -1;
      const int kind = packedKind(m, h);
      if (kind >= 0)
        rounds[0].add(kind, static_cast<std::uint32_t>(i), h);
      else
        out[i] = findFrom({x[i], y[i], z[i]}, h, nullptr);
    }
    for (int hop = 0; hop < 2; ++hop) {
      const Round& R = rounds[hop];
      for (int kind = 0; kind < kPackedKinds; ++kind)
        for (int k0 = 0; k0 < R.count[kind]; k0 += detail::kPack) {
          const int lanes = std::min(detail::kPack, R.count[kind] - k0);
          double p[detail::kPack][3], given[detail::kPack][3];
          const double* start[detail::kPack];
          CellTest r[detail::kPack];
          const std::int32_t* cells = R.cell[kind] + k0;
          for (int l = 0; l < lanes; ++l) {
            const std::uint32_t i = R.lane[kind][k0 + l];
            p[l][0] = x[i], p[l][1] = y[i], p[l][2] = z[i];
            start[l] = nullptr;
            if (xi_start && hop == 0) {
              for (int a = 0; a < 3; ++a) given[l][a] = xi_start[a][i];
              start[l] = given[l];
            }
          }
          testPackedKind(kind, m, cells, p, start, lanes, r);
          for (int l = 0; l < lanes; ++l) {
            const std::uint32_t i = R.lane[kind][k0 + l];
            if (r[l].outcome == CellOutcome::Inside) {
              Location& L = out[i];
              L.hops = hop;
              L.used_bvh = false;
              fillInside(L, cells[l], r[l]);
              continue;
            }
            const std::int32_t nb = hop == 0 ? packedFirstHop(cells[l], r[l]) : -1;
            if (nb >= 0) {
              const int k = packedKind(m, nb);
              rounds[1].from[k][rounds[1].count[k]] = cells[l];
              rounds[1].add(k, i, nb);
            } else {
              out[i] = findFrom({p[l][0], p[l][1], p[l][2]}, cells[l], r[l].face >= 0 ? &r[l] : nullptr,
                                hop == 0 ? -1 : R.from[kind][k0 + l], hop);
            }
          }
        }
    }
  }
}

void CellLocator::findMany(std::size_t n, const double* x, const double* y, const double* z, Location* out) const {
  const UnstructuredMesh& m = *impl_->mesh;
  const Vec3 lo = m.lower(), hi = m.upper();
  const std::vector<std::size_t> order = detail::localityOrder(n, x, y, z, lo.data(), hi.data(), m.dimension());
  const std::int64_t count = std::int64_t(n);
  // Runs of 64 of that order handed to the threads as they come free: the queries of a run stay
  // close to each other, and a thread that meets the costly points (outside the mesh: a nearest-
  // cell search and a walk) does not hold the others up. (An exception must not leave an OpenMP
  // region: the first is kept and rethrown.)
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 64) if (count >= std::int64_t(detail::kMortonSortFrom))
  for (std::int64_t k = 0; k < count; ++k) {
    const std::size_t i = order[std::size_t(k)];
    try {
      out[i] = find({x[i], y[i], z[i]});
    } catch (...) {
#pragma omp critical(icetraj_find_many)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

std::int32_t CellLocator::locate(const Vec3& p, std::int32_t hint) const {
  const Location L = find(p, hint);
  return L.status == LocateStatus::Inside ? L.cell : -1;
}

}  // namespace icetraj::mesh
