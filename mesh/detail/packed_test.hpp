#pragma once
// The hint-cell test for several lanes at once (the maps are elements.hpp's LocalMap, lane-wise:
// keep the two in step). Newton's loop is latency-bound (each iteration
// waits for the previous one), so the scalar test uses a fraction of the core; kPack independent
// lanes iterated together, one lane per element of a vector register, fill it. Same maps, same
// stopping rules and the same inside test as the scalar path (cell_test.hpp): a lane this test
// does not find inside is handed to the scalar walk, which re-tests the cell exactly as before.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "mesh/detail/cell_test.hpp"
#include "mesh/elements.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::mesh::detail {

constexpr int kPack = 4;

// kPack lanes in one register: GCC's vector extension (clang has it too). GCC's SLP vectoriser did
// vectorise the lane loops written out with [kPack] arrays, but with shuffles and much of the
// per-lane bookkeeping left scalar: 846 instructions for the hexahedron's Newton, 376 this way.
// Comparisons give lane masks (-1 true, 0 false) and ?: selects lane by lane, so that every lane
// runs the same instructions.
using V4 = double __attribute__((vector_size(8 * kPack)));
using B4 = std::int64_t __attribute__((vector_size(8 * kPack)));
inline V4 load4(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }
inline V4 splat4(double x) { return V4{} + x; }
inline V4 abs4(V4 v) {  // the sign bit cleared: one instruction (a compare and select took three)
  return reinterpret_cast<V4>(reinterpret_cast<B4>(v) & (B4{} + 0x7fffffffffffffffLL));
}
inline V4 max4(V4 a, V4 b) { return a > b ? a : b; }
inline bool any4(B4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
/// max(|v0|, |v1|, |v2|) lane by lane: Newton's residual and step norms.
inline V4 maxAbs3(const V4* v) { return max4(abs4(v[0]), max4(abs4(v[1]), abs4(v[2]))); }

/// Per-lane forward maps x(xi) - X0 of kPack cells of one type, lanes in the vector elements.
template <CellType T>
struct PackedMap;

template <>
struct PackedMap<CellType::Hexahedron> {
  V4 a[7][3];  // r, s, t, rs, rt, st, rst
  V4 size;
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      const double a0 = X[1][i] - X[0][i], a1 = X[3][i] - X[0][i], a2 = X[4][i] - X[0][i];
      a[0][i][l] = a0;
      a[1][i][l] = a1;
      a[2][i][l] = a2;
      a[3][i][l] = X[0][i] - X[1][i] + X[2][i] - X[3][i];
      a[4][i][l] = X[0][i] - X[1][i] - X[4][i] + X[5][i];
      a[5][i][l] = X[0][i] - X[3][i] - X[4][i] + X[7][i];
      a[6][i][l] = -X[0][i] + X[1][i] - X[2][i] + X[3][i] + X[4][i] - X[5][i] + X[6][i] - X[7][i];
      sz = std::max(sz, std::max(std::fabs(a0), std::max(std::fabs(a1), std::fabs(a2))));
    }
    size[l] = sz;
  }
  void eval(const V4* xi, V4* x, V4 (*J)[3]) const {
    const V4 r = xi[0], s = xi[1], t = xi[2], rs = r * s, rt = r * t, st = s * t, rst = rs * t;
    for (int i = 0; i < 3; ++i) {
      x[i] = ((a[0][i] * r + a[1][i] * s) + (a[2][i] * t + a[3][i] * rs)) + ((a[4][i] * rt + a[5][i] * st) + a[6][i] * rst);
      J[i][0] = (a[0][i] + a[3][i] * s) + (a[4][i] * t + a[6][i] * st);
      J[i][1] = (a[1][i] + a[3][i] * r) + (a[5][i] * t + a[6][i] * rt);
      J[i][2] = (a[2][i] + a[4][i] * r) + (a[5][i] * s + a[6][i] * rs);
    }
  }
};

template <>
struct PackedMap<CellType::Wedge> {
  V4 a[5][3];  // r, s, t, rt, st
  V4 size;
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      const double a0 = X[2][i] - X[0][i], a1 = X[1][i] - X[0][i], a2 = X[3][i] - X[0][i];
      a[0][i][l] = a0;
      a[1][i][l] = a1;
      a[2][i][l] = a2;
      a[3][i][l] = X[0][i] - X[2][i] - X[3][i] + X[5][i];
      a[4][i][l] = X[0][i] - X[1][i] - X[3][i] + X[4][i];
      sz = std::max(sz, std::max(std::fabs(a0), std::max(std::fabs(a1), std::fabs(a2))));
    }
    size[l] = sz;
  }
  void eval(const V4* xi, V4* x, V4 (*J)[3]) const {
    const V4 r = xi[0], s = xi[1], t = xi[2];
    for (int i = 0; i < 3; ++i) {
      x[i] = (a[0][i] * r + a[1][i] * s) + (a[2][i] * t + (a[3][i] * r + a[4][i] * s) * t);
      J[i][0] = a[0][i] + a[3][i] * t;
      J[i][1] = a[1][i] + a[4][i] * t;
      J[i][2] = a[2][i] + a[3][i] * r + a[4][i] * s;
    }
  }
};

template <>
struct PackedMap<CellType::Pyramid> {
  V4 e1[3], e3[3], e4[3], d[3], m[3];
  V4 size;
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      const double a1 = X[1][i] - X[0][i], a3 = X[3][i] - X[0][i], a4 = X[4][i] - X[0][i];
      e1[i][l] = a1;
      e3[i][l] = a3;
      e4[i][l] = a4;
      d[i][l] = X[0][i] - X[1][i] + X[2][i] - X[3][i];
      m[i][l] = a4 - 0.5 * (a1 + a3);
      sz = std::max(sz, std::max(std::fabs(a1), std::max(std::fabs(a3), std::fabs(a4))));
    }
    size[l] = sz;
  }
  void eval(const V4* xi, V4* x, V4 (*J)[3]) const {
    const V4 z = xi[2];
    const V4 a = xi[0] - 0.5 * z, b = xi[1] - 0.5 * z;
    const V4 q = 1 - z;
    const V4 iq = 1.0 / (abs4(q) < 1e-12 ? (q < 0 ? splat4(-1e-12) : splat4(1e-12)) : q);
    const V4 aq = a * iq, bq = b * iq;
    const V4 g = a * bq;
    const V4 gz = g * iq - 0.5 * (aq + bq);
    for (int i = 0; i < 3; ++i) {
      x[i] = (a * e1[i] + b * e3[i]) + (z * e4[i] + g * d[i]);
      J[i][0] = e1[i] + bq * d[i];
      J[i][1] = e3[i] + aq * d[i];
      J[i][2] = m[i] + gz * d[i];
    }
  }
};

/// Element<T>::violation (its value, not the face) and Element<T>::shape for kPack lanes: the same
/// formulas in the same order (a NaN coordinate, too, gives what the scalar comparisons give).
template <CellType T>
struct PackedElement;

template <>
struct PackedElement<CellType::Tetra> {
  static V4 violation(const V4* x) {
    V4 v = -x[1];
    v = max4(x[0] + x[1] + x[2] - 1, v);
    v = max4(-x[0], v);
    return max4(-x[2], v);
  }
  static void shape(const V4* x, V4* N) {
    N[0] = 1 - x[0] - x[1] - x[2];
    N[1] = x[0];
    N[2] = x[1];
    N[3] = x[2];
  }
};

template <>
struct PackedElement<CellType::Hexahedron> {
  static V4 violation(const V4* x) {
    V4 v = -x[0];
    const V4 w[5] = {x[0] - 1, -x[1], x[1] - 1, -x[2], x[2] - 1};
    for (int i = 0; i < 5; ++i) v = max4(w[i], v);
    return v;
  }
  static void shape(const V4* x, V4* N) {
    const V4 r = x[0], s = x[1], t = x[2], rm = 1 - r, sm = 1 - s, tm = 1 - t;
    N[0] = rm * sm * tm, N[1] = r * sm * tm, N[2] = r * s * tm, N[3] = rm * s * tm;
    N[4] = rm * sm * t, N[5] = r * sm * t, N[6] = r * s * t, N[7] = rm * s * t;
  }
};

template <>
struct PackedElement<CellType::Wedge> {
  static V4 violation(const V4* x) {
    V4 v = -x[2];
    const V4 w[4] = {x[2] - 1, -x[0], x[0] + x[1] - 1, -x[1]};
    for (int i = 0; i < 4; ++i) v = max4(w[i], v);
    return v;
  }
  static void shape(const V4* x, V4* N) {
    const V4 r = x[0], s = x[1], t = x[2], l = 1 - r - s, tm = 1 - t;
    N[0] = l * tm, N[1] = s * tm, N[2] = r * tm, N[3] = l * t, N[4] = s * t, N[5] = r * t;
  }
};

template <>
struct PackedElement<CellType::Pyramid> {
  static V4 violation(const V4* x) {
    const V4 a = x[0] - 0.5 * x[2], b = x[1] - 0.5 * x[2], q = 1 - x[2];
    V4 v = -x[2];
    const V4 w[4] = {-b, a - q, b - q, -a};
    for (int i = 0; i < 4; ++i) v = max4(w[i], v);
    return v;
  }
  static void shape(const V4* x, V4* N) {
    const V4 a = x[0] - 0.5 * x[2], b = x[1] - 0.5 * x[2], q0 = 1 - x[2];
    const V4 q = abs4(q0) < 1e-12 ? (q0 < 0 ? splat4(-1e-12) : splat4(1e-12)) : q0;  // Element's safeQ
    const V4 g = a * b / q;
    const B4 apex = abs4(1 - x[2]) < 1e-12;
    N[0] = apex ? V4{} : q - a - b + g;
    N[1] = apex ? V4{} : a - g;
    N[2] = apex ? V4{} : g;
    N[3] = apex ? V4{} : b - g;
    N[4] = apex ? splat4(1) : x[2];
  }
};

/// Newton for kPack lanes at once (Map: a PackedMap, or lane_cache.hpp's CachedMap4): the scalar newtonLocal's rules (residual below 1e-14 of the
/// cell size, or a step below kNewtonTol; singular Jacobian; divergence) applied per lane. Lanes
/// keep iterating in lockstep until all have stopped; a stopped lane's xi is no longer updated.
/// Every step is a vector operation with per-lane selects, no branch on a lane.
template <class Map>
inline void newtonPacked(const Map& M, const double (*pl)[kPack], const double (*start)[kPack],
                         double (*xi)[kPack], elements::InverseStatus* st) {
  using elements::InverseStatus;
  // Lane state: 0 running, else the InverseStatus it stopped with (as a double: one vector type).
  constexpr double kRunning = 0, kConverged = 1, kSingular = 2, kFar = 3, kDiverged = 4;
  const V4 P[3] = {load4(pl[0]), load4(pl[1]), load4(pl[2])};
  V4 X[3] = {load4(start[0]), load4(start[1]), load4(start[2])};
  V4 state = splat4(kRunning);
  const V4 res_tol = 1e-14 * M.size;
  for (int it = 1; it <= elements::kNewtonMaxIter; ++it) {
    V4 x[3], J[3][3];
    M.eval(X, x, J);
    const V4 r[3] = {P[0] - x[0], P[1] - x[1], P[2] - x[2]};
    V4 dxi[3];
    const B4 ok = elements::detail::solve3Cofactors(J, r, dxi);
    // newtonLocal's order: residual small -> converged (xi kept); singular -> stop (xi kept);
    // else step, then step small -> converged, first step far -> Far, |xi| huge -> diverged.
    const V4 res = maxAbs3(r);
    const V4 step = maxAbs3(dxi);
    const B4 run = state == kRunning;
    const B4 small_res = res <= res_tol;
    const B4 update = run & ~small_res & ok;
    for (int a = 0; a < 3; ++a) X[a] = update ? X[a] + dxi[a] : X[a];
    const V4 sum = abs4(X[0]) + abs4(X[1]) + abs4(X[2]);
    const V4 bounded = sum < 1e3 ? splat4(kRunning) : splat4(kDiverged);
    const V4 after_step = step < elements::kNewtonTol ? splat4(kConverged)
                          : it == 1                   ? (step > kFarStep ? splat4(kFar) : bounded)
                                                      : bounded;
    const V4 next = small_res ? splat4(kConverged) : ok ? after_step : splat4(kSingular);
    state = run ? next : state;
    if (!any4(state == kRunning)) break;
  }
  for (int a = 0; a < 3; ++a) store4(xi[a], X[a]);
  for (int l = 0; l < kPack; ++l)
    st[l] = state[l] == kConverged  ? InverseStatus::Converged
            : state[l] == kSingular ? InverseStatus::Singular
            : state[l] == kFar      ? InverseStatus::Far
                                    : InverseStatus::NotConverged;
}

/// Barycentric coordinates of kPack tetrahedra at once: elements::tetBarycentric lane-wise (same
/// formulas). ok[l] is false for a degenerate lane.
inline void tetBarycentricPacked(const double (*X)[3][kPack], const double (*pl)[kPack], double (*xi)[kPack],
                                 bool* ok) {
  V4 e1[3], e2[3], e3[3], d[3];
  for (int i = 0; i < 3; ++i) {
    const V4 x0 = load4(X[0][i]);
    e1[i] = load4(X[1][i]) - x0;
    e2[i] = load4(X[2][i]) - x0;
    e3[i] = load4(X[3][i]) - x0;
    d[i] = load4(pl[i]);
  }
  const V4 c23[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2], e2[0] * e3[1] - e2[1] * e3[0]};
  const V4 c12[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const V4 cd3[3] = {d[1] * e3[2] - d[2] * e3[1], d[2] * e3[0] - d[0] * e3[2], d[0] * e3[1] - d[1] * e3[0]};
  const V4 det = e1[0] * c23[0] + e1[1] * c23[1] + e1[2] * c23[2];
  const B4 good = abs4(det) > 0;
  const V4 inv = 1.0 / det;
  store4(xi[0], (d[0] * c23[0] + d[1] * c23[1] + d[2] * c23[2]) * inv);
  store4(xi[1], (e1[0] * cd3[0] + e1[1] * cd3[1] + e1[2] * cd3[2]) * inv);
  store4(xi[2], (d[0] * c12[0] + d[1] * c12[1] + d[2] * c12[2]) * inv);
  for (int l = 0; l < kPack; ++l) ok[l] = good[l] != 0;
}

/// Where Newton starts for a lane: the given parametric point when it lies in the reference
/// element (the lane's last answer in this cell), else the centre (no start, NaN, a start from
/// another cell that falls outside, or near the pyramid's apex, where its map is singular).
template <CellType T>
inline void newtonStart(const double* given, double (*start)[kPack], int l) {
  const double* c = elements::detail::kCentreOf<T>;
  bool use = given != nullptr;
  if (use) {
    int f;
    use = elements::Element<T>::violation(given, &f) <= 1e-6 && (T != CellType::Pyramid || given[2] < 0.9);
  }
  for (int a = 0; a < 3; ++a) start[a][l] = use ? given[a] : c[a];
}

/**
 * Inside test of kPack (cell, point) lanes of one 3D type. A lane found inside gets outcome
 * Inside with xi and the weights. A lane found outside with the verdict the scalar test
 * (testCellNodes) would reach from the same inverse map gets outcome Outside and the exit face
 * (face >= 0), so the walk goes on from the neighbour without testing this cell again. Every
 * other lane (inverse map far, singular or not converged, a degenerate tetrahedron) gets Outside
 * with face -1: undecided, the scalar test decides it. start: per lane, where Newton's inverse map
 * starts (null, or a lane's null: the centre; see newtonStart). xi and the weights depend on the
 * start at round-off, so the verdict can only for a point within round-off of a face (which the
 * cells on both sides then hold).
 *
 * Never inlined: find() (one lane) and findBatch() must run the same machine code, or the compiler
 * may contract multiply-adds differently in each and the two disagree in the last bit.
 */
template <CellType T>
[[gnu::noinline]] void testPacked(const UnstructuredMesh& m, const std::int32_t* cells, const double (*p)[3],
                       const double* const* start, int lanes, CellTest* r) {
  using E = elements::Element<T>;
  constexpr int n = E::kNodes;
  double pl[3][kPack], xi[3][kPack];
  elements::InverseStatus st[kPack];
  double size[kPack];
  if constexpr (T == CellType::Tetra) {
    const double* rec = m.nodeRecords();
    double X[4][3][kPack];
    for (int l = 0; l < kPack; ++l) {
      const int src = l < lanes ? l : 0;  // pad with copies of lane 0
      const std::int32_t* nd = m.cellNodeSlots(cells[src]);
      for (int k = 0; k < 4; ++k)
        for (int a = 0; a < 3; ++a) X[k][a][l] = rec[UnstructuredMesh::kRecord * std::ptrdiff_t(nd[k]) + a];
      for (int a = 0; a < 3; ++a) pl[a][l] = p[src][a] - X[0][a][l];
    }
    bool ok[kPack];
    tetBarycentricPacked(X, pl, xi, ok);
    for (int l = 0; l < kPack; ++l) st[l] = ok[l] ? elements::InverseStatus::Converged : elements::InverseStatus::Singular;
  } else {
    PackedMap<T> M;
    double xi0[3][kPack];
    for (int l = 0; l < kPack; ++l) {
      const int src = l < lanes ? l : 0;  // pad with copies of lane 0
      newtonStart<T>(start ? start[src] : nullptr, xi0, l);
      double X[n][3];
      gatherNodeRecords<n>(m, cells[src], X);
      M.set(l, X);
      for (int a = 0; a < 3; ++a) pl[a][l] = p[src][a] - X[0][a];
    }
    newtonPacked(M, pl, xi0, xi, st);
    for (int l = 0; l < kPack; ++l) size[l] = M.size[l];
  }
  // The inside test and the weights of every lane at once; the exit face only for a lane outside.
  const V4 xi4[3] = {load4(xi[0]), load4(xi[1]), load4(xi[2])};
  const V4 violation = PackedElement<T>::violation(xi4);
  V4 N[n];
  PackedElement<T>::shape(xi4, N);
  for (int l = 0; l < lanes; ++l) {
    r[l].outcome = CellOutcome::Outside;
    r[l].face = -1;
    if (st[l] != elements::InverseStatus::Converged) continue;
    const double x3[3] = {xi[0][l], xi[1][l], xi[2][l]};
    if (violation[l] > elements::kInsideTol) {
      int f;
      E::violation(x3, &f);
      // Outside: the exit face as testCellNodes chooses it after a converged inverse map.
      if constexpr (T == CellType::Tetra) {
        r[l].face = static_cast<std::int8_t>(f);
      } else {
        double X[n][3];
        gatherNodeRecords<n>(m, cells[l], X);
        bool clearly;
        const int g = geometricExitFace<T>(X, p[l], kBoxPad * size[l], &clearly);
        r[l].face = static_cast<std::int8_t>(clearly ? g : f);
      }
      continue;
    }
    r[l].outcome = CellOutcome::Inside;
    r[l].nodes = n;
    for (int a = 0; a < 3; ++a) r[l].xi[a] = x3[a];
    for (int k = 0; k < n; ++k) r[l].N[k] = N[k][l];
    padWeights<n>(r[l].N);
  }
}

}  // namespace icetraj::mesh::detail
