#pragma once
// A lane's cell kept in FlowQuery::cache: the cell's forward map and its velocity (and density)
// as polynomials in the parametric coordinates, so that the next query of the lane in the same
// cell reads no mesh data (no node slots, no node records, no gather, no dispatch on type) and
// four contiguous lanes run Newton's inverse map in one vector register, whatever their types.
//
// One form serves the four 3D types. With a = r - c t, b = s - c t, q = 1 - k t (c = 1/2, k = 1
// for a pyramid; 0 for the others) and g = a b / q, every map of elements.hpp is
//   x(r, s, t) = X0 + A0 a + A1 b + A2 t + A3 g + A4 a t + A5 b t + A6 a b t,
// the same monomials for any field interpolated with the cell's shape functions (thesis eqs
// 3.1-3.28; the hexahedron uses all eight, a wedge drops ab and abt, a tetrahedron keeps the
// linear ones, a pyramid is linear plus its rational term g). A 2D cell is the t = 0 base of the
// tetrahedron (triangle) or hexahedron (quadrilateral) it extrudes to by z = t (laneCacheKind). Only a lane that this cached test
// finds inside (Newton converged by newtonPacked's rules, or the direct inverse of an affine cell:
// lane_cache::kAffine; inside by kInsideTol) takes its answer;
// every other lane goes to CellLocator::findBatch: from the neighbour across the violated face
// when the lane has just left an interior cell, else from the same cell, tested again from
// scratch. So the cache changes answers at round-off (xi to ~1e-12,
// the velocity in the last bits), never the cell of a point inside; cell_locator.hpp's find()
// stays the reference.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "kernel/flowfield.hpp"
#include "mesh/detail/packed_test.hpp"
#include "mesh/elements.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::mesh::detail {

/// The columns of one lane's entry (FlowQuery::cache: blocks of kPack lanes, column k of lane l of
/// a block at block[kPack * k + l]).
namespace lane_cache {
constexpr int kKey = 0;     // keyOf(cell) (0: empty; a zero-filled cache holds nothing)
constexpr int kKind = 1;    // 0 hexahedron, 1 wedge, 2 pyramid, 3 tetrahedron, 4 triangle, 5 quadrilateral
constexpr int kSize = 2;    // the map's size (residual tolerance, as PackedMap::size)
constexpr int kX0 = 3;      // node 0, 3 columns
constexpr int kMap = 6;     // A[j][i] at kMap + 3 j + i, j = 0..6 (the monomials after the constant)
// The lane's last answer in the cell, for the next query's Newton start (a predictor step):
constexpr int kXiLast = 27;  // its xi, 3 columns
constexpr int kPLast = 30;   // its point, 3 columns
constexpr int kJinv = 33;    // the inverse Jacobian of Newton's last step there, (J^-1)[a][b] at kJinv + 3 a + b;
                             // NaN at kJinv: none (the cell was just entered)
// 1: the map is affine (every tetrahedron; another type whose nonlinear coefficients are all
// exactly 0, as in an axis-aligned undistorted grid) and regular. Its Jacobian is then constant:
// kJinv holds its inverse (cofactors, exact to round-off), kXiLast 0 and kPLast X0 for good, so
// that the predictor above is the answer, xi = J^-1 (p - X0), with no Newton.
constexpr int kAffine = 42;
// The cell's walk data, so that a lane leaving it reads no mesh data to know where it goes: 1 when
// no face of the cell is on the hull, and its face neighbours (UnstructuredMesh::neighbour(c, f),
// f below the type's face count; 0 past it).
constexpr int kInterior = 43;
constexpr int kNeighbours = 44;  // 6 columns
// The field that filled the entry (ownerOf(FlowField::id)), so that an entry another field filled
// on the same mesh (two solutions on one grid sharing a caller's FlowQuery::cache) is never read
// as this one's, however many fields a program makes.
constexpr int kOwner = 50;
constexpr int kField = 51;   // F[c][j] at kField + 8 c + j, c = u, v, w (, rho), j = 0 constant, 1..7 as A
inline double keyOf(std::int32_t c) { return double(c) + 1; }
/// A field id as an exact double, offset by 2^52 so that no other column's value (cells, kinds,
/// flags: small integers) reads as one (ids count the fields made: far below 2^52).
inline double ownerOf(std::uint64_t id) { return 0x1p52 + double(id); }
/// Columns for a field of 3 (velocity) or 4 (and density) components.
constexpr std::size_t columns(int components) { return std::size_t(kField + 8 * components); }
}  // namespace lane_cache
static_assert(kernel::kFlowCacheBlock == std::size_t(kPack), "a cache block is one vector of lanes");

/// The cell type of a cache kind (laneCacheKind's inverse).
inline CellType cellTypeOfKind(int kind) {
  static constexpr CellType kTypes[6] = {CellType::Hexahedron, CellType::Wedge,    CellType::Pyramid,
                                         CellType::Tetra,      CellType::Triangle, CellType::Quad};
  return kTypes[kind];
}

/// The cache kind of a cell type, or -1 (lines: not cached). A 2D cell is cached as the 3D cell
/// it is the base of, extruded by a unit z (elements.hpp's LocalMap<Quad> does the same): a
/// triangle as a tetrahedron's base, a quadrilateral as a hexahedron's, at t = 0, where their
/// maps, shape functions and inside tests are the 2D cell's (lanes in a 2D mesh query z = 0).
inline int laneCacheKind(CellType t) {
  switch (t) {
    case CellType::Hexahedron: return 0;
    case CellType::Wedge: return 1;
    case CellType::Pyramid: return 2;
    case CellType::Tetra: return 3;
    case CellType::Triangle: return 4;
    case CellType::Quad: return 5;
    default: return -1;
  }
}
inline bool isPlanarKind(int kind) { return kind >= 4; }

/// The monomial coefficients (constant, then the seven of the form above) of the values f at the
/// nodes of a cell of the given kind (elements.hpp's node order and shape functions).
inline void monomials(int kind, const double* f, double* m) {
  for (int j = 0; j < 8; ++j) m[j] = 0;
  m[0] = f[0];
  switch (kind) {
    case 0:  // hexahedron: N0 = (1-r)(1-s)(1-t), ...
      m[1] = f[1] - f[0];
      m[2] = f[3] - f[0];
      m[3] = f[4] - f[0];
      m[4] = f[0] - f[1] + f[2] - f[3];
      m[5] = f[0] - f[1] - f[4] + f[5];
      m[6] = f[0] - f[3] - f[4] + f[7];
      m[7] = -f[0] + f[1] - f[2] + f[3] + f[4] - f[5] + f[6] - f[7];
      break;
    case 1:  // wedge: N0 = (1-r-s)(1-t), N1 = s(1-t), N2 = r(1-t), N3..5 the same times t
      m[1] = f[2] - f[0];
      m[2] = f[1] - f[0];
      m[3] = f[3] - f[0];
      m[5] = f[0] - f[2] - f[3] + f[5];
      m[6] = f[0] - f[1] - f[3] + f[4];
      break;
    case 2:  // pyramid: N0 = q - a - b + g, N1 = a - g, N2 = g, N3 = b - g, N4 = t
      m[1] = f[1] - f[0];
      m[2] = f[3] - f[0];
      m[3] = f[4] - f[0];
      m[4] = f[0] - f[1] + f[2] - f[3];
      break;
    case 3:  // tetrahedron: N0 = 1-r-s-t, N1 = r, N2 = s, N3 = t
      m[1] = f[1] - f[0];
      m[2] = f[2] - f[0];
      m[3] = f[3] - f[0];
      break;
    case 4:  // triangle: N0 = 1-r-s, N1 = r, N2 = s
      m[1] = f[1] - f[0];
      m[2] = f[2] - f[0];
      break;
    default:  // quadrilateral: N0 = (1-r)(1-s), N1 = r(1-s), N2 = rs, N3 = (1-r)s
      m[1] = f[1] - f[0];
      m[2] = f[3] - f[0];
      m[4] = f[0] - f[1] + f[2] - f[3];
      break;
  }
}

inline B4 invert3(const V4 (*J)[3], V4 (*Jinv)[3]);
inline B4 invert2(const V4 (*J)[2], V4 (*Jinv)[2]);
/// newtonCached's inverse and norm by the map's dimension.
inline B4 invertJacobian(const V4 (*J)[3], V4 (*Jinv)[3]) { return invert3(J, Jinv); }
inline B4 invertJacobian(const V4 (*J)[2], V4 (*Jinv)[2]) { return invert2(J, Jinv); }
template <int D>
inline V4 maxAbs(const V4* v) {
  if constexpr (D == 3)
    return maxAbs3(v);
  else
    return max4(abs4(v[0]), abs4(v[1]));
}

/// Fills lane l (0..kPack) of a cache block with cell c (kind = laneCacheKind of its type, >= 0)
/// for the field with the given id (FlowField::id);
/// components 3 or 4 (u, v, w and rho, from the node records).
inline void fillLaneCache(const UnstructuredMesh& m, std::uint64_t field_id, std::int32_t c, int kind, int components, double* block,
                          int l) {
  using namespace lane_cache;
  static constexpr int kNodesOf[6] = {8, 6, 5, 4, 3, 4};
  const int n = kNodesOf[kind];
  const std::int32_t* nd = m.cellNodeSlots(c);
  double v[7][8];  // x, y, z, u, v, w, rho at the nodes
  for (int k = 0; k < n; ++k) {
    const double* r = m.nodeRecords() + UnstructuredMesh::kRecord * std::ptrdiff_t(nd[k]);
    for (int a = 0; a < 7; ++a) v[a][k] = r[a];
  }
  auto col = [&](int k) -> double& { return block[kPack * k + l]; };
  col(kKey) = keyOf(c);
  col(kOwner) = ownerOf(field_id);
  col(kKind) = kind;
  double size = 0;
  const bool planar = isPlanarKind(kind);
  for (int i = 0; i < 3; ++i) {
    double mono[8];
    monomials(kind, v[i], mono);
    if (planar && i == 2)  // z = t: the unit extrusion (the nodes' z, 0 in a 2D mesh, unused)
      for (int j = 0; j < 8; ++j) mono[j] = j == 3 ? 1 : 0;
    col(kX0 + i) = mono[0];
    for (int j = 0; j < 7; ++j) col(kMap + 3 * j + i) = mono[j + 1];
    for (int j = 0; j < (planar ? 2 : 3); ++j)  // the edges from node 0 (in the plane: LocalMap's size)
      if (!(planar && i == 2)) size = std::max(size, std::fabs(mono[j + 1]));
  }
  col(kSize) = size;
  col(kJinv) = std::nan("");
  col(kAffine) = 0;
  bool affine = true;  // the monomials after the linear ones have no coefficient
  for (int j = 3; j < 7; ++j)
    for (int i = 0; i < 3; ++i) affine = affine && col(kMap + 3 * j + i) == 0;
  if (affine) {
    // J = dx/d(r, s, t) = [A0, A1, A2 - c (A0 + A1)], inverted by the code Newton uses
    const double shift = kind == 2 ? 0.5 : 0.0;  // c of the form above
    V4 J[3][3], Jinv[3][3];
    for (int i = 0; i < 3; ++i) {
      const double a0 = col(kMap + i), a1 = col(kMap + 3 + i), a2 = col(kMap + 6 + i);
      J[i][0] = splat4(a0), J[i][1] = splat4(a1), J[i][2] = splat4(a2 - shift * (a0 + a1));
    }
    if (invert3(J, Jinv)[0]) {
      col(kAffine) = 1;
      for (int a = 0; a < 3; ++a) {
        col(kXiLast + a) = 0;
        col(kPLast + a) = col(kX0 + a);
        for (int b = 0; b < 3; ++b) col(kJinv + 3 * a + b) = Jinv[a][b][0];
      }
    }
  }
  bool interior = true;
  const int faces = m.faceCount(c);
  for (int f = 0; f < 6; ++f) {
    const std::int32_t nb = f < faces ? m.neighbour(c, f) : 0;
    interior = interior && !UnstructuredMesh::isBoundary(nb);
    col(kNeighbours + f) = nb;
  }
  col(kInterior) = interior ? 1 : 0;
  for (int ci = 0; ci < components; ++ci) {
    double mono[8];
    monomials(kind, v[3 + ci], mono);
    for (int j = 0; j < 8; ++j) col(kField + 8 * ci + j) = mono[j];
  }
}

/// p[0..lanes) as a vector (lanes <= kPack), the missing elements copies of p[0].
inline V4 loadLanes(const double* p, int lanes) {
  if (lanes == kPack) return load4(p);
  V4 v = splat4(p[0]);
  for (int l = 1; l < lanes; ++l) v[l] = p[l];
  return v;
}

/// Four contiguous lanes' cached cells: the form above with per-lane coefficients.
struct CachedMap4 {
  static constexpr int kDim = 3;
  const double* block;  // the cache block: the map coefficients are read from it where used
  V4 X0[3], kind, size, c, k;
  B4 is_hex, is_wedge, is_pyramid;
  bool any_pyramid;  // else 1 / (1 - k t) is exactly 1: no division

  explicit CachedMap4(const double* cache_block) : block(cache_block) {
    using namespace lane_cache;
    for (int a = 0; a < 3; ++a) X0[a] = load4(block + kPack * (kX0 + a));
    kind = load4(block + kPack * kKind);
    size = load4(block + kPack * kSize);
    is_hex = (kind == 0) | (kind == 5), is_wedge = kind == 1, is_pyramid = kind == 2;  // (5: a quadrilateral)
    c = is_pyramid ? splat4(0.5) : V4{};
    k = is_pyramid ? splat4(1) : V4{};
    any_pyramid = any4(is_pyramid);
  }
  /// The coefficient of monomial j (0..6 after the constant) in coordinate i.
  V4 A(int j, int i) const { return load4(block + kPack * (lane_cache::kMap + 3 * j + i)); }
  /// x(xi) - X0 and the Jacobian J[i][j] = dx_i / dxi_j.
  void eval(const V4* xi, V4* x, V4 (*J)[3]) const {
    const V4 t = xi[2], a = xi[0] - c * t, b = xi[1] - c * t;
    const V4 iq = any_pyramid ? 1.0 / (1 - k * t) : splat4(1);
    const V4 aq = a * iq, bq = b * iq, g = a * bq, ab = a * b, at = a * t, bt = b * t;
    const V4 gt = g * iq * k;  // dg/dt at fixed a, b
    for (int i = 0; i < 3; ++i) {
      x[i] = ((A(0, i) * a + A(1, i) * b) + (A(2, i) * t + A(3, i) * g)) + ((A(4, i) * at + A(5, i) * bt) + A(6, i) * (ab * t));
      const V4 da = (A(0, i) + A(3, i) * bq) + (A(4, i) * t + A(6, i) * bt);
      const V4 db = (A(1, i) + A(3, i) * aq) + (A(5, i) * t + A(6, i) * at);
      const V4 dt = (A(2, i) + A(3, i) * gt) + ((A(4, i) * a + A(5, i) * b) + A(6, i) * ab);
      J[i][0] = da;
      J[i][1] = db;
      J[i][2] = dt - c * (da + db);
    }
  }
  /// The largest violated constraint of each lane's reference element (elements.hpp's
  /// violation(), per kind): <= kInsideTol is inside.
  V4 violation(const V4* xi) const {
    const V4 r = xi[0], s = xi[1], t = xi[2];
    const V4 low = max4(-t, max4(-(r - c * t), -(s - c * t)));  // r, s for all but the pyramid
    const V4 hex = max4(max4(r - 1, s - 1), t - 1);
    const V4 wedge = max4(r + s - 1, t - 1);
    const V4 tet = r + s + t - 1;
    const V4 q = 1 - t;
    const V4 pyr = max4(r - 0.5 * t - q, s - 0.5 * t - q);
    const V4 high = is_hex ? hex : is_wedge ? wedge : is_pyramid ? pyr : tet;
    return max4(low, high);
  }
  /// The monomials at xi (after the constant): what the field coefficients multiply.
  void monomialsAt(const V4* xi, V4* u) const {
    const V4 t = xi[2], a = xi[0] - c * t, b = xi[1] - c * t;
    const V4 ab = a * b;
    u[0] = a, u[1] = b, u[2] = t, u[3] = any_pyramid ? ab / (1 - k * t) : ab, u[4] = a * t, u[5] = b * t, u[6] = ab * t;
  }
};

/// The inverse of J (cofactors over the determinant), and whether J is regular relative to the
/// lengths of its columns (solve3Cofactors' test), lane by lane.
inline B4 invert3(const V4 (*J)[3], V4 (*Jinv)[3]) {
  const V4 c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1], c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2],
           c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  const V4 det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
  const V4 inv = 1.0 / det;
  Jinv[0][0] = c00 * inv;
  Jinv[1][0] = c01 * inv;
  Jinv[2][0] = c02 * inv;
  Jinv[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) * inv;
  Jinv[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) * inv;
  Jinv[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) * inv;
  Jinv[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) * inv;
  Jinv[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) * inv;
  Jinv[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) * inv;
  const V4 n0 = J[0][0] * J[0][0] + J[1][0] * J[1][0] + J[2][0] * J[2][0];
  const V4 n1 = J[0][1] * J[0][1] + J[1][1] * J[1][1] + J[2][1] * J[2][1];
  const V4 n2 = J[0][2] * J[0][2] + J[1][2] * J[1][2] + J[2][2] * J[2][2];
  return det * det > 1e-28 * n0 * n1 * n2;
}

/**
 * Newton's inverse map for the cached maps of four lanes, from per-lane starts, with newtonPacked's
 * stopping rules (residual below 1e-14 of the cell size, or a step below kNewtonTol; singular
 * Jacobian, a first step beyond kFarStep or |xi| beyond 1e3 fail). Only the given lanes iterate,
 * and a lane that stopped keeps its xi and Jinv while the others go on, so that its bits never
 * depend on the lanes beside it. Returns the lanes that converged (a lane mask); X is the last
 * iterate, Jinv the inverse Jacobian of the lane's last step (for the next query's predictor).
 */
template <class Map>  // CachedMap4, or CachedMap2 (below) in r and s
[[gnu::always_inline]] inline B4 newtonCached(const Map& M, const V4* P, const V4* start, B4 lanes, V4* X,
                                              V4 (*Jinv)[Map::kDim]) {
  constexpr int D = Map::kDim;
  constexpr double kRunning = 0, kConverged = 1, kFailed = 2;
  for (int a = 0; a < D; ++a) X[a] = start[a];
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) Jinv[a][b] = V4{};
  V4 state = lanes ? splat4(kRunning) : splat4(kFailed);  // the other lanes do not hold the loop
  const V4 res_tol = 1e-14 * M.size;
  for (int it = 1; it <= elements::kNewtonMaxIter; ++it) {
    V4 x[D], J[D][D], Jnew[D][D];
    M.eval(X, x, J);
    const B4 regular = invertJacobian(J, Jnew);
    const B4 run = state == kRunning;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) Jinv[a][b] = run ? Jnew[a][b] : Jinv[a][b];
    V4 r[D], dxi[D];
    for (int a = 0; a < D; ++a) r[a] = P[a] - x[a];
    for (int a = 0; a < D; ++a) {
      dxi[a] = Jnew[a][0] * r[0];
      for (int b = 1; b < D; ++b) dxi[a] += Jnew[a][b] * r[b];
    }
    const V4 res = maxAbs<D>(r);
    const V4 step = maxAbs<D>(dxi);
    const B4 small_res = res <= res_tol;
    const B4 update = run & ~small_res & regular;
    for (int a = 0; a < D; ++a) X[a] = update ? X[a] + dxi[a] : X[a];
    V4 sum = abs4(X[0]);
    for (int a = 1; a < D; ++a) sum += abs4(X[a]);
    const V4 after_step = step < elements::kNewtonTol   ? splat4(kConverged)
                          : it == 1 && step > kFarStep  ? splat4(kFailed)
                          : sum < 1e3                   ? splat4(kRunning)
                                                        : splat4(kFailed);
    const V4 next = small_res ? splat4(kConverged) : regular ? after_step : splat4(kFailed);
    state = run ? next : state;
    if (!any4(state == kRunning)) break;
  }
  return state == kConverged;
}

/// The lanes of M whose converged xi is inside (within kInsideTol), finite, and (a pyramid) not at
/// the apex, where its g is 0/0.
inline B4 insideCached(const CachedMap4& M, const V4* X, V4* violation) {
  *violation = M.violation(X);
  return (*violation <= elements::kInsideTol) & (~M.is_pyramid | (1 - X[2] > 1e-9)) & (X[0] == X[0]) &
         (X[1] == X[1]) & (X[2] == X[2]);
}

/// The field (components u, v, w[, rho]) of a cache block's lanes at xi.
template <int components>
inline void fieldCached(const CachedMap4& M, const V4* X, V4* f) {
  V4 u[7];
  M.monomialsAt(X, u);
  for (int c = 0; c < components; ++c) {
    const double* F = M.block + kPack * (lane_cache::kField + 8 * c);
    V4 acc = load4(F);
    for (int j = 0; j < 7; ++j) acc += load4(F + kPack * (j + 1)) * u[j];
    f[c] = acc;
  }
}

/**
 * Four contiguous lanes' cached 2D cells (a 2D mesh: triangles and quadrilaterals), the extruded
 * entry's x and y rows at t = 0: x = X0 + A0 r + A1 s + A3 rs (A3 = 0 for a triangle). The same
 * entries as CachedMap4 reads, with the extrusion's trivial t row and column left out of Newton,
 * the inside test and the field (a 2D mesh's lanes all take this path: a lane's bits stay its own).
 */
struct CachedMap2 {
  static constexpr int kDim = 2;
  const double* block;
  V4 X0[2], kind, size;
  B4 is_quad;
  explicit CachedMap2(const double* cache_block) : block(cache_block) {
    using namespace lane_cache;
    for (int a = 0; a < 2; ++a) X0[a] = load4(block + kPack * (kX0 + a));
    kind = load4(block + kPack * kKind);
    size = load4(block + kPack * kSize);
    is_quad = kind == 5;
  }
  V4 A(int j, int i) const { return load4(block + kPack * (lane_cache::kMap + 3 * j + i)); }
  void eval(const V4* xi, V4* x, V4 (*J)[2]) const {
    const V4 r = xi[0], s = xi[1], rs = r * s;
    for (int i = 0; i < 2; ++i) {
      x[i] = (A(0, i) * r + A(1, i) * s) + A(3, i) * rs;
      J[i][0] = A(0, i) + A(3, i) * s;
      J[i][1] = A(1, i) + A(3, i) * r;
    }
  }
  /// elements.hpp's triangle and quadrilateral violation() (their values).
  V4 violation(const V4* xi) const {
    const V4 r = xi[0], s = xi[1];
    const V4 high = is_quad ? max4(r - 1, s - 1) : r + s - 1;
    return max4(max4(-r, -s), high);
  }
};

/// The inverse of a 2x2 J, and whether J is regular by invert3's test (the extruded 3x3 J's
/// third column is the unit t, so its determinant and column lengths are the 2x2 ones).
inline B4 invert2(const V4 (*J)[2], V4 (*Jinv)[2]) {
  const V4 det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const V4 inv = 1.0 / det;
  Jinv[0][0] = J[1][1] * inv;
  Jinv[0][1] = -J[0][1] * inv;
  Jinv[1][0] = -J[1][0] * inv;
  Jinv[1][1] = J[0][0] * inv;
  const V4 n0 = J[0][0] * J[0][0] + J[1][0] * J[1][0];
  const V4 n1 = J[0][1] * J[0][1] + J[1][1] * J[1][1];
  return det * det > 1e-28 * n0 * n1;
}


inline B4 insideCached(const CachedMap2& M, const V4* X, V4* violation) {
  *violation = M.violation(X);
  return (*violation <= elements::kInsideTol) & (X[0] == X[0]) & (X[1] == X[1]);
}

/// The field of a cache block's 2D lanes at (r, s): F0 + F1 r + F2 s + F4 rs (the entry's
/// monomials; the t terms are 0).
template <int components>
inline void fieldCached(const CachedMap2& M, const V4* X, V4* f) {
  const V4 r = X[0], s = X[1], rs = r * s;
  for (int c = 0; c < components; ++c) {
    const double* F = M.block + kPack * (lane_cache::kField + 8 * c);
    f[c] = (load4(F) + load4(F + kPack) * r) + (load4(F + 2 * kPack) * s + load4(F + 4 * kPack) * rs);
  }
}
/// fieldCached for 3 (velocity) or 4 (and density) components.
template <class Map>
inline void fieldCached(const Map& M, const V4* X, int components, V4* f) {
  if (components == 4)
    fieldCached<4>(M, X, f);
  else
    fieldCached<3>(M, X, f);
}

/// The centre where Newton starts in a lane's cell when its last xi is unusable (kCentreOf; t = 0
/// for the 2D kinds).
inline V4 centreOf(const V4& kind, int a) {
  if (a == 2) return kind >= 4 ? V4{} : kind == 2 ? splat4(0.25) : kind == 3 ? splat4(0.25) : splat4(0.5);
  return kind == 1 ? splat4(1.0 / 3) : kind == 3 ? splat4(0.25) : kind == 4 ? splat4(1.0 / 3) : splat4(0.5);
}

}  // namespace icetraj::mesh::detail
