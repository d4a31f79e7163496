#pragma once
// The hint-cell test for several lanes at once (the maps are elements.hpp's LocalMap, lane-wise:
// keep the two in step). Newton's loop is latency-bound (each iteration
// waits for the previous one), so the scalar test uses a fraction of the core; kPack independent
// lanes iterated together (lanes innermost, so the compiler vectorises) fill it. Same maps, same
// stopping rules and the same inside test as the scalar path (cell_test.hpp): a lane this test
// does not find inside is handed to the scalar walk, which re-tests the cell exactly as before.
#include <cmath>
#include <cstdint>

#include "mesh/detail/cell_test.hpp"
#include "mesh/elements.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::mesh::detail {

constexpr int kPack = 4;

/// Per-lane forward maps x(xi) - X0 of kPack cells of one type, lanes innermost.
template <CellType T>
struct PackedMap;

template <>
struct PackedMap<CellType::Hexahedron> {
  static constexpr int kCoef = 7;
  double a[kCoef][3][kPack];  // r, s, t, rs, rt, st, rst
  double size[kPack];
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      a[0][i][l] = X[1][i] - X[0][i];
      a[1][i][l] = X[3][i] - X[0][i];
      a[2][i][l] = X[4][i] - X[0][i];
      a[3][i][l] = X[0][i] - X[1][i] + X[2][i] - X[3][i];
      a[4][i][l] = X[0][i] - X[1][i] - X[4][i] + X[5][i];
      a[5][i][l] = X[0][i] - X[3][i] - X[4][i] + X[7][i];
      a[6][i][l] = -X[0][i] + X[1][i] - X[2][i] + X[3][i] + X[4][i] - X[5][i] + X[6][i] - X[7][i];
      sz = std::max(sz, std::max(std::fabs(a[0][i][l]), std::max(std::fabs(a[1][i][l]), std::fabs(a[2][i][l]))));
    }
    size[l] = sz;
  }
  void eval(const double (*xi)[kPack], double (*x)[kPack], double (*J)[3][kPack]) const {
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < kPack; ++l) {
        const double r = xi[0][l], s = xi[1][l], t = xi[2][l], rs = r * s, rt = r * t, st = s * t, rst = rs * t;
        x[i][l] = ((a[0][i][l] * r + a[1][i][l] * s) + (a[2][i][l] * t + a[3][i][l] * rs)) +
                  ((a[4][i][l] * rt + a[5][i][l] * st) + a[6][i][l] * rst);
        J[i][0][l] = (a[0][i][l] + a[3][i][l] * s) + (a[4][i][l] * t + a[6][i][l] * st);
        J[i][1][l] = (a[1][i][l] + a[3][i][l] * r) + (a[5][i][l] * t + a[6][i][l] * rt);
        J[i][2][l] = (a[2][i][l] + a[4][i][l] * r) + (a[5][i][l] * s + a[6][i][l] * rs);
      }
  }
};

template <>
struct PackedMap<CellType::Wedge> {
  double a[5][3][kPack];  // r, s, t, rt, st
  double size[kPack];
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      a[0][i][l] = X[2][i] - X[0][i];
      a[1][i][l] = X[1][i] - X[0][i];
      a[2][i][l] = X[3][i] - X[0][i];
      a[3][i][l] = X[0][i] - X[2][i] - X[3][i] + X[5][i];
      a[4][i][l] = X[0][i] - X[1][i] - X[3][i] + X[4][i];
      sz = std::max(sz, std::max(std::fabs(a[0][i][l]), std::max(std::fabs(a[1][i][l]), std::fabs(a[2][i][l]))));
    }
    size[l] = sz;
  }
  void eval(const double (*xi)[kPack], double (*x)[kPack], double (*J)[3][kPack]) const {
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < kPack; ++l) {
        const double r = xi[0][l], s = xi[1][l], t = xi[2][l];
        x[i][l] = (a[0][i][l] * r + a[1][i][l] * s) + (a[2][i][l] * t + (a[3][i][l] * r + a[4][i][l] * s) * t);
        J[i][0][l] = a[0][i][l] + a[3][i][l] * t;
        J[i][1][l] = a[1][i][l] + a[4][i][l] * t;
        J[i][2][l] = a[2][i][l] + a[3][i][l] * r + a[4][i][l] * s;
      }
  }
};

template <>
struct PackedMap<CellType::Pyramid> {
  double e1[3][kPack], e3[3][kPack], e4[3][kPack], d[3][kPack], m[3][kPack];
  double size[kPack];
  void set(int l, const double (*X)[3]) {
    double sz = 0;
    for (int i = 0; i < 3; ++i) {
      e1[i][l] = X[1][i] - X[0][i];
      e3[i][l] = X[3][i] - X[0][i];
      e4[i][l] = X[4][i] - X[0][i];
      d[i][l] = X[0][i] - X[1][i] + X[2][i] - X[3][i];
      m[i][l] = e4[i][l] - 0.5 * (e1[i][l] + e3[i][l]);
      sz = std::max(sz, std::max(std::fabs(e1[i][l]), std::max(std::fabs(e3[i][l]), std::fabs(e4[i][l]))));
    }
    size[l] = sz;
  }
  void eval(const double (*xi)[kPack], double (*x)[kPack], double (*J)[3][kPack]) const {
    double aq[kPack], bq[kPack], g[kPack], gz[kPack], a[kPack], b[kPack];
    for (int l = 0; l < kPack; ++l) {
      const double z = xi[2][l];
      a[l] = xi[0][l] - 0.5 * z;
      b[l] = xi[1][l] - 0.5 * z;
      const double q = 1 - z;
      const double iq = 1.0 / (std::fabs(q) < 1e-12 ? (q < 0 ? -1e-12 : 1e-12) : q);
      aq[l] = a[l] * iq;
      bq[l] = b[l] * iq;
      g[l] = a[l] * bq[l];
      gz[l] = g[l] * iq - 0.5 * (aq[l] + bq[l]);
    }
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < kPack; ++l) {
        x[i][l] = (a[l] * e1[i][l] + b[l] * e3[i][l]) + (xi[2][l] * e4[i][l] + g[l] * d[i][l]);
        J[i][0][l] = e1[i][l] + bq[l] * d[i][l];
        J[i][1][l] = e3[i][l] + aq[l] * d[i][l];
        J[i][2][l] = m[i][l] + gz[l] * d[i][l];
      }
  }
};

/// Newton for kPack lanes at once: the scalar newtonLocal's rules (residual below 1e-14 of the
/// cell size, or a step below kNewtonTol; singular Jacobian; divergence) applied per lane. Lanes
/// keep iterating in lockstep until all have stopped; a stopped lane's xi is no longer updated.
/// Every loop is over the lanes without branches (selects), so that it vectorises: the per-lane
/// bookkeeping written with early exits cost as much as the arithmetic.
template <CellType T>
inline void newtonPacked(const PackedMap<T>& M, const double (*pl)[kPack], const double (*start)[kPack],
                         double (*xi)[kPack], elements::InverseStatus* st) {
  using elements::InverseStatus;
  // Lane state: 0 running, else the InverseStatus it stopped with (as a double: one vector type).
  constexpr double kRunning = 0, kConverged = 1, kSingular = 2, kFar = 3, kDiverged = 4;
  double state[kPack];
  for (int l = 0; l < kPack; ++l) {
    for (int a = 0; a < 3; ++a) xi[a][l] = start[a][l];
    state[l] = kRunning;
  }
  for (int it = 1; it <= elements::kNewtonMaxIter; ++it) {
    double x[3][kPack], J[3][3][kPack], r[3][kPack], dxi[3][kPack], ok[kPack];
    M.eval(xi, x, J);
    for (int a = 0; a < 3; ++a)
      for (int l = 0; l < kPack; ++l) r[a][l] = pl[a][l] - x[a][l];
    for (int l = 0; l < kPack; ++l) {
      // solve3 lane-wise (cofactors), without branches
      const double c00 = J[1][1][l] * J[2][2][l] - J[1][2][l] * J[2][1][l];
      const double c01 = J[1][2][l] * J[2][0][l] - J[1][0][l] * J[2][2][l];
      const double c02 = J[1][0][l] * J[2][1][l] - J[1][1][l] * J[2][0][l];
      const double c10 = J[0][2][l] * J[2][1][l] - J[0][1][l] * J[2][2][l];
      const double c11 = J[0][0][l] * J[2][2][l] - J[0][2][l] * J[2][0][l];
      const double c12 = J[0][1][l] * J[2][0][l] - J[0][0][l] * J[2][1][l];
      const double c20 = J[0][1][l] * J[1][2][l] - J[0][2][l] * J[1][1][l];
      const double c21 = J[0][2][l] * J[1][0][l] - J[0][0][l] * J[1][2][l];
      const double c22 = J[0][0][l] * J[1][1][l] - J[0][1][l] * J[1][0][l];
      const double det = J[0][0][l] * c00 + J[0][1][l] * c01 + J[0][2][l] * c02;
      const double n0 = J[0][0][l] * J[0][0][l] + J[1][0][l] * J[1][0][l] + J[2][0][l] * J[2][0][l];
      const double n1 = J[0][1][l] * J[0][1][l] + J[1][1][l] * J[1][1][l] + J[2][1][l] * J[2][1][l];
      const double n2 = J[0][2][l] * J[0][2][l] + J[1][2][l] * J[1][2][l] + J[2][2][l] * J[2][2][l];
      ok[l] = det * det > 1e-28 * n0 * n1 * n2 ? 1.0 : 0.0;
      const double inv = 1.0 / det;
      dxi[0][l] = (c00 * r[0][l] + c10 * r[1][l] + c20 * r[2][l]) * inv;
      dxi[1][l] = (c01 * r[0][l] + c11 * r[1][l] + c21 * r[2][l]) * inv;
      dxi[2][l] = (c02 * r[0][l] + c12 * r[1][l] + c22 * r[2][l]) * inv;
    }
    double running = 0;
    for (int l = 0; l < kPack; ++l) {
      // newtonLocal's order: residual small -> converged (xi kept); singular -> stop (xi kept);
      // else step, then step small -> converged, first step far -> Far, |xi| huge -> diverged.
      const double res = std::max(std::fabs(r[0][l]), std::max(std::fabs(r[1][l]), std::fabs(r[2][l])));
      const double step = std::max(std::fabs(dxi[0][l]), std::max(std::fabs(dxi[1][l]), std::fabs(dxi[2][l])));
      const bool run = state[l] == kRunning;
      const bool small_res = res <= 1e-14 * M.size[l];
      const bool singular = ok[l] == 0.0;
      const bool update = run && !small_res && !singular;
      for (int a = 0; a < 3; ++a) xi[a][l] = update ? xi[a][l] + dxi[a][l] : xi[a][l];
      const double sum = std::fabs(xi[0][l]) + std::fabs(xi[1][l]) + std::fabs(xi[2][l]);
      const double next = small_res                     ? kConverged
                          : singular                    ? kSingular
                          : step < elements::kNewtonTol ? kConverged
                          : (it == 1 && step > kFarStep) ? kFar
                          : !(sum < 1e3)                ? kDiverged
                                                        : kRunning;
      state[l] = run ? next : state[l];
      running += state[l] == kRunning ? 1.0 : 0.0;
    }
    if (running == 0) break;
  }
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
  for (int l = 0; l < kPack; ++l) {
    double e1[3], e2[3], e3[3], d[3];
    for (int i = 0; i < 3; ++i) {
      e1[i] = X[1][i][l] - X[0][i][l];
      e2[i] = X[2][i][l] - X[0][i][l];
      e3[i] = X[3][i][l] - X[0][i][l];
      d[i] = pl[i][l];
    }
    const double c23[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2], e2[0] * e3[1] - e2[1] * e3[0]};
    const double c12[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double cd3[3] = {d[1] * e3[2] - d[2] * e3[1], d[2] * e3[0] - d[0] * e3[2], d[0] * e3[1] - d[1] * e3[0]};
    const double det = e1[0] * c23[0] + e1[1] * c23[1] + e1[2] * c23[2];
    ok[l] = std::fabs(det) > 0;
    const double inv = 1.0 / det;
    xi[0][l] = (d[0] * c23[0] + d[1] * c23[1] + d[2] * c23[2]) * inv;
    xi[1][l] = (e1[0] * cd3[0] + e1[1] * cd3[1] + e1[2] * cd3[2]) * inv;
    xi[2][l] = (d[0] * c12[0] + d[1] * c12[1] + d[2] * c12[2]) * inv;
  }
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
 */
template <CellType T>
inline void testPacked(const UnstructuredMesh& m, const std::int32_t* cells, const double (*p)[3],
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
    newtonPacked<T>(M, pl, xi0, xi, st);
    for (int l = 0; l < kPack; ++l) size[l] = M.size[l];
  }
  for (int l = 0; l < lanes; ++l) {
    r[l].outcome = CellOutcome::Outside;
    r[l].face = -1;
    if (st[l] != elements::InverseStatus::Converged) continue;
    const double x3[3] = {xi[0][l], xi[1][l], xi[2][l]};
    int f;
    if (E::violation(x3, &f) > elements::kInsideTol) {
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
    E::shape(x3, r[l].N);
  }
}

}  // namespace icetraj::mesh::detail
