// Shape functions, forward and inverse maps and the inside test of every element type
// (mesh/elements.hpp, mesh/detail/cell_test.hpp).
#include "mesh/elements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mesh/detail/cell_test.hpp"

namespace icetraj::mesh {
namespace {

namespace el = elements;

constexpr CellType kAll[] = {CellType::Triangle,   CellType::Quad,  CellType::Tetra,
                             CellType::Hexahedron, CellType::Wedge, CellType::Pyramid};

/// A random point of the reference cell (uniform enough for tests).
void randomReference(CellType t, std::mt19937_64& rng, double* xi) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (;;) {
    xi[0] = U(rng), xi[1] = U(rng), xi[2] = cellDimension(t) == 3 ? U(rng) : 0.0;
    if (el::insideParametric(t, xi, -1e-3)) return;  // strictly inside
  }
}

/// A randomly distorted cell: the reference nodes under a random affine map with positive
/// determinant (scaled to `scale`, anisotropy up to `aspect`) plus a random displacement of each
/// node; retried until every corner Jacobian is positive.
void randomCell(CellType t, std::mt19937_64& rng, double distortion, double scale, double aspect, double (*X)[3]) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int n = nodeCount(t), dim = cellDimension(t);
  const double(*ref)[3] = el::referenceNodes(t);
  for (;;) {
    double A[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) A[a][b] = (a == b ? 1.0 : 0.0) + 0.3 * U(rng);
    if (dim == 2) A[0][2] = A[1][2] = A[2][0] = A[2][1] = 0, A[2][2] = 1;
    const double stretch[3] = {scale, scale / aspect, dim == 3 ? scale : 1.0};
    const double off[3] = {10 * U(rng), 10 * U(rng), dim == 3 ? 10 * U(rng) : 0.0};
    for (int k = 0; k < n; ++k) {
      double r[3];
      for (int a = 0; a < 3; ++a) r[a] = ref[k][a] + (a < dim ? distortion * U(rng) : 0.0);
      for (int a = 0; a < 3; ++a) {
        X[k][a] = off[a];
        for (int b = 0; b < 3; ++b) X[k][a] += A[a][b] * r[b] * stretch[b];
      }
      if (dim == 2) X[k][2] = 0;
    }
    bool ok = true;
    for (int k = 0; k <= n && ok; ++k) {
      const double* xi = k < n ? ref[k] : el::referenceCentre(t);
      ok = el::jacobianDet(t, X, xi) > 0;
    }
    if (ok) return;
  }
}

void testCell(CellType t, const double (*X)[3], const double* p, detail::CellTest& r) {
  switch (t) {
    case CellType::Triangle: detail::testCellNodes<CellType::Triangle>(X, p, r); return;
    case CellType::Quad: detail::testCellNodes<CellType::Quad>(X, p, r); return;
    case CellType::Tetra: detail::testCellNodes<CellType::Tetra>(X, p, r); return;
    case CellType::Hexahedron: detail::testCellNodes<CellType::Hexahedron>(X, p, r); return;
    case CellType::Wedge: detail::testCellNodes<CellType::Wedge>(X, p, r); return;
    case CellType::Pyramid: detail::testCellNodes<CellType::Pyramid>(X, p, r); return;
    case CellType::Line: break;
  }
  FAIL() << "no such cell";
}

TEST(Elements, ShapeFunctionsAreKroneckerAtNodesAndSumToOne) {
  std::mt19937_64 rng(7);
  for (CellType t : kAll) {
    const int n = nodeCount(t);
    const double(*ref)[3] = el::referenceNodes(t);
    for (int k = 0; k < n; ++k) {
      double N[8];
      el::shape(t, ref[k], N);
      for (int i = 0; i < n; ++i) EXPECT_NEAR(N[i], i == k ? 1.0 : 0.0, 1e-14) << toString(t) << " node " << k;
    }
    for (int s = 0; s < 100; ++s) {
      double xi[3], N[8];
      randomReference(t, rng, xi);
      el::shape(t, xi, N);
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += N[i];
      EXPECT_NEAR(sum, 1.0, 1e-14) << toString(t);
    }
  }
}

TEST(Elements, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (CellType t : kAll) {
    const int n = nodeCount(t), dim = cellDimension(t);
    for (int s = 0; s < 50; ++s) {
      double xi[3], N[8], dN[8][3];
      randomReference(t, rng, xi);
      el::shapeDeriv(t, xi, N, dN);
      double N0[8];
      el::shape(t, xi, N0);
      for (int i = 0; i < n; ++i) EXPECT_NEAR(N[i], N0[i], 1e-15);
      for (int j = 0; j < dim; ++j) {
        const double h = 1e-6;
        double a[3] = {xi[0], xi[1], xi[2]}, b[3] = {xi[0], xi[1], xi[2]};
        a[j] += h, b[j] -= h;
        double Na[8], Nb[8];
        el::shape(t, a, Na);
        el::shape(t, b, Nb);
        for (int i = 0; i < n; ++i) EXPECT_NEAR(dN[i][j], (Na[i] - Nb[i]) / (2 * h), 1e-8) << toString(t);
      }
    }
  }
}

TEST(Elements, FaceTablesPointOutwardAndMatchTheViolatedConstraint) {
  for (CellType t : kAll) {
    const el::FaceTable& ft = el::faces(t);
    const double(*ref)[3] = el::referenceNodes(t);
    const double* centre = el::referenceCentre(t);
    const int n = nodeCount(t);
    for (int f = 0; f < ft.count; ++f) {
      // the face's centroid lies on the face: no violation, and only the face's nodes weigh
      double c[3] = {0, 0, 0};
      for (int v = 0; v < ft.size[f]; ++v)
        for (int a = 0; a < 3; ++a) c[a] += ref[ft.node[f][v]][a] / ft.size[f];
      double N[8];
      el::shape(t, c, N);
      for (int k = 0; k < n; ++k) {
        bool on = false;
        for (int v = 0; v < ft.size[f]; ++v) on = on || ft.node[f][v] == k;
        if (!on) {
          EXPECT_NEAR(N[k], 0.0, 1e-14) << toString(t) << " face " << f << " node " << k;
        }
      }
      // a point just beyond the face centroid violates exactly that face
      double out[3];
      for (int a = 0; a < 3; ++a) out[a] = c[a] + 0.01 * (c[a] - centre[a]);
      int g = -1;
      EXPECT_GT(el::violation(t, out, &g), 0.0) << toString(t) << " face " << f;
      EXPECT_EQ(g, f) << toString(t);
      // the right-hand normal points away from the centre
      const double* a0 = ref[ft.node[f][0]];
      double nrm[3];
      if (cellDimension(t) == 2) {
        const double* a1 = ref[ft.node[f][1]];
        nrm[0] = a1[1] - a0[1], nrm[1] = -(a1[0] - a0[0]), nrm[2] = 0;
      } else {
        const double* a1 = ref[ft.node[f][1]];
        const double* a2 = ref[ft.node[f][2]];
        const double u[3] = {a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]};
        const double v[3] = {a2[0] - a0[0], a2[1] - a0[1], a2[2] - a0[2]};
        nrm[0] = u[1] * v[2] - u[2] * v[1], nrm[1] = u[2] * v[0] - u[0] * v[2], nrm[2] = u[0] * v[1] - u[1] * v[0];
      }
      const double d = nrm[0] * (c[0] - centre[0]) + nrm[1] * (c[1] - centre[1]) + nrm[2] * (c[2] - centre[2]);
      EXPECT_GT(d, 0.0) << toString(t) << " face " << f;
    }
    // every reference cell has a positive Jacobian
    EXPECT_GT(el::jacobianDet(t, ref, centre), 0.0) << toString(t);
  }
}

// The headline property: a linear field is reproduced exactly at random interior points of
// randomly distorted cells, through the inverse map the locator uses.
TEST(Elements, EveryTypeReproducesALinearFieldInDistortedCells) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (CellType t : kAll) {
    const int n = nodeCount(t);
    int newton_iters_max = 0;
    for (int cell = 0; cell < 200; ++cell) {
      double X[8][3];
      const double aspect = cell % 4 == 3 ? 1000.0 : 1.0;  // every fourth cell stretched 1000:1
      randomCell(t, rng, 0.15, 2.0, aspect, X);
      double a = U(rng), G[3] = {U(rng), U(rng), cellDimension(t) == 3 ? U(rng) : 0.0};
      double f[8];
      for (int k = 0; k < n; ++k) f[k] = a + G[0] * X[k][0] + G[1] * X[k][1] + G[2] * X[k][2];
      for (int s = 0; s < 50; ++s) {
        double xi[3], p[3];
        randomReference(t, rng, xi);
        el::forwardMap(t, X, xi, p);
        detail::CellTest r;
        testCell(t, X, p, r);
        ASSERT_EQ(int(r.outcome), int(detail::CellOutcome::Inside)) << toString(t) << " cell " << cell;
        double fi = 0;
        for (int k = 0; k < n; ++k) fi += r.N[k] * f[k];
        const double exact = a + G[0] * p[0] + G[1] * p[1] + G[2] * p[2];
        EXPECT_NEAR(fi, exact, 1e-12) << toString(t) << " cell " << cell;
        // inverse map round trip
        const el::InverseResult inv = el::inverseMap(t, X, p);
        ASSERT_EQ(int(inv.status), int(el::InverseStatus::Converged)) << toString(t);
        newton_iters_max = std::max(newton_iters_max, inv.iterations);
        for (int d = 0; d < cellDimension(t); ++d) EXPECT_NEAR(inv.xi[d], xi[d], 1e-10) << toString(t);
        double back[3];
        el::forwardMap(t, X, inv.xi, back);
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(back[d], p[d], 1e-12 * 20);
      }
    }
    EXPECT_LE(newton_iters_max, 8) << toString(t);
  }
}

TEST(Elements, PointsOutsideAreOutside) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (CellType t : kAll) {
    const el::FaceTable& ft = el::faces(t);
    const double(*ref)[3] = el::referenceNodes(t);
    const double* centre = el::referenceCentre(t);
    for (int cell = 0; cell < 100; ++cell) {
      double X[8][3];
      randomCell(t, rng, 0.1, 1.0, cell % 2 ? 1000.0 : 1.0, X);
      for (int f = 0; f < ft.count; ++f) {
        // beyond face f by 1e-6 .. 0.3 of the cell (parametric), then mapped to space
        double c[3] = {0, 0, 0};
        for (int v = 0; v < ft.size[f]; ++v)
          for (int a = 0; a < 3; ++a) c[a] += ref[ft.node[f][v]][a] / ft.size[f];
        const double eps = std::pow(10.0, -6 + 5.5 * U(rng));
        double xo[3], p[3];
        for (int a = 0; a < 3; ++a) xo[a] = c[a] + eps * (c[a] - centre[a]);
        el::forwardMap(t, X, xo, p);
        detail::CellTest r;
        testCell(t, X, p, r);
        EXPECT_EQ(int(r.outcome), int(detail::CellOutcome::Outside)) << toString(t) << " face " << f << " eps " << eps;
        EXPECT_EQ(r.face, f) << toString(t) << " eps " << eps;
        // and the face centroid itself is inside (on the boundary, within the tolerance)
        double pc[3];
        el::forwardMap(t, X, c, pc);
        testCell(t, X, pc, r);
        EXPECT_EQ(int(r.outcome), int(detail::CellOutcome::Inside)) << toString(t) << " face " << f;
      }
      // far away points: outside, with an exit face on the near side
      double far[3] = {X[0][0] + 100, X[0][1] - 50, cellDimension(t) == 3 ? X[0][2] + 70 : 0.0};
      detail::CellTest r;
      testCell(t, X, far, r);
      EXPECT_EQ(int(r.outcome), int(detail::CellOutcome::Outside)) << toString(t);
    }
  }
}

TEST(Elements, NodesAreInsideTheirCells) {
  std::mt19937_64 rng(5);
  for (CellType t : kAll) {
    const int n = nodeCount(t);
    for (int cell = 0; cell < 50; ++cell) {
      double X[8][3];
      randomCell(t, rng, 0.15, 1.0, 1.0, X);
      for (int k = 0; k < n; ++k) {
        detail::CellTest r;
        testCell(t, X, X[k], r);
        ASSERT_EQ(int(r.outcome), int(detail::CellOutcome::Inside)) << toString(t) << " node " << k;
        for (int i = 0; i < n; ++i) EXPECT_NEAR(r.N[i], i == k ? 1.0 : 0.0, 1e-9) << toString(t);
      }
    }
  }
}

TEST(Elements, PyramidApexNeighbourhoodConverges) {
  // Points close to the apex: the rational coordinates keep the Jacobian regular there.
  std::mt19937_64 rng(3);
  double X[5][3];
  randomCell(CellType::Pyramid, rng, 0.1, 1.0, 1.0, X);
  for (double d : {1e-2, 1e-5, 1e-9, 1e-13}) {
    const double xi[3] = {0.5, 0.5 + d / 4, 1 - d};
    double p[3];
    el::forwardMap(CellType::Pyramid, X, xi, p);
    detail::CellTest r;
    detail::testCellNodes<CellType::Pyramid>(X, p, r);
    ASSERT_EQ(int(r.outcome), int(detail::CellOutcome::Inside)) << d;
    EXPECT_NEAR(r.N[4], 1 - d, 1e-9);
  }
}

}  // namespace
}  // namespace icetraj::mesh
