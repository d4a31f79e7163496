// Point location: the walk, both BVH traversals and brute force agree, on random, adversarial
// and outside points, in mixed 3D and 2D meshes (mesh/cell_locator.hpp).
#include "mesh/cell_locator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "mesh/block_mesh.hpp"
#include "mesh/elements.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::mesh {
namespace {

using Query = CellLocator::BvhQuery;

UnstructuredMesh mixedMesh(int n, double jitter, double first_layer = 0, std::uint64_t seed = 3) {
  BlockSpec s;
  s.nx = n, s.ny = n, s.nz = n;
  s.jitter = jitter;
  s.first_layer = first_layer;
  s.seed = seed;
  return buildMesh(blockMesh(s), MeshOptions{{}, "", 1, 1, 1, {}, {}});
}

Vec3 randomPoint(std::mt19937_64& rng, const UnstructuredMesh& m, double margin = 0) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = m.lower()[a] - margin + (m.upper()[a] - m.lower()[a] + 2 * margin) * U(rng);
  if (m.dimension() == 2) p[2] = 0;
  return p;
}

/// Both say inside (each cell passing the exact test) or both say outside.
void expectSame(const CellLocator& loc, const Location& a, const Location& b, const Vec3& p, const char* what) {
  ASSERT_EQ(int(a.status), int(b.status)) << what << " at " << p[0] << " " << p[1] << " " << p[2];
  if (a.status == LocateStatus::Inside && a.cell != b.cell) {
    // a point on a shared face or vertex lies in both cells
    EXPECT_EQ(int(loc.testCell(a.cell, p).status), int(LocateStatus::Inside)) << what;
    EXPECT_EQ(int(loc.testCell(b.cell, p).status), int(LocateStatus::Inside)) << what;
  }
}

TEST(CellLocator, WalkAndBvhAgreeOnRandomPointsInAMixedMesh) {
  const UnstructuredMesh m = mixedMesh(12, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::int32_t> cell(0, m.cellCount() - 1);
  int different = 0, hops = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vec3 p = randomPoint(rng, m);
    const Location b = loc.findBvh(p, Query::OccludedRay);
    ASSERT_EQ(int(b.status), int(LocateStatus::Inside)) << i;
    const Location w = loc.walk(p, cell(rng), 100000);  // from anywhere: the walk alone
    ASSERT_EQ(int(w.status), int(LocateStatus::Inside)) << "walk lost point " << i;
    hops += w.hops;
    if (w.cell != b.cell) {
      ++different;
      EXPECT_EQ(int(loc.testCell(w.cell, p).status), int(LocateStatus::Inside));
    }
    EXPECT_EQ(loc.locate(p, cell(rng)), b.cell);
  }
  EXPECT_EQ(different, 0);  // random points never land on shared faces
  EXPECT_GT(hops, 100000);
}

TEST(CellLocator, BothBvhTraversalsAndBruteForceAgree) {
  const UnstructuredMesh m = mixedMesh(8, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = randomPoint(rng, m, 0.05);  // some outside
    const Location a = loc.findBvh(p, Query::OccludedRay);
    const Location b = loc.findBvh(p, Query::PointQuery);
    const Location c = loc.findBruteForce(p);
    expectSame(loc, a, c, p, "occluded ray vs brute force");
    expectSame(loc, b, c, p, "point query vs brute force");
    expectSame(loc, loc.find(p, -1), c, p, "find vs brute force");
  }
  EXPECT_GT(loc.bvhBytes(), std::size_t(m.cellCount()) * 8);
}

// The point query lists the cells whose boxes hold the point (up to BvhSearch::kMaxCandidates = 32)
// and tests them after the traversal; beyond the list it tests them as they come. Nodes of an
// all-tetrahedron mesh lie in more boxes than that, so both paths are taken.
TEST(CellLocator, PointQueryAgreesWithBruteForceWhenAPointLiesInManyCellBoxes) {
  BlockSpec s;
  s.nx = s.ny = s.nz = 5;
  s.jitter = 0.15;
  s.mix = BlockMix::Tetrahedra;
  const UnstructuredMesh m = buildMesh(blockMesh(s), MeshOptions{{}, "", 1, 1, 1, {}, {}});
  const CellLocator loc(m);
  int most = 0, many = 0;
  for (std::int32_t n = 0; n < m.nodeCount(); ++n) {
    const Vec3 p = m.node(n);
    const int k = loc.bvhCandidates(p);
    most = std::max(most, k);
    many += k > 32;
    int holders = 0;
    for (std::int32_t c = 0; c < m.cellCount(); ++c) holders += loc.testCell(c, p).status == LocateStatus::Inside;
    ASSERT_GE(holders, 1) << "node " << n;
    EXPECT_GE(k, holders) << "node " << n;  // every cell that holds the point is a candidate
    expectSame(loc, loc.findBvh(p, Query::PointQuery), loc.findBruteForce(p), p, "point query at a node");
  }
  EXPECT_GT(many, 0) << "most candidates at a node: " << most;
  EXPECT_EQ(loc.bvhCandidates({2.0, 0.5, 0.5}), 0);  // outside every box
}

TEST(CellLocator, WalkingAlongStraightPathsNeverLosesAPoint) {
  const UnstructuredMesh m = mixedMesh(10, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double h = 0.1;  // cell size
  int steps = 0, bvh = 0;
  for (int path = 0; path < 400; ++path) {
    Vec3 p = randomPoint(rng, m, -0.02), d{U(rng), U(rng), U(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double step = h * (path % 3 == 0 ? 0.05 : (path % 3 == 1 ? 0.4 : 1.5));
    for (auto& c : d) c *= step / len;
    std::int32_t cell = loc.locate(p);
    ASSERT_GE(cell, 0);
    for (;;) {
      for (int a = 0; a < 3; ++a) p[a] += d[a];
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && p[a] > 1e-9 && p[a] < 1 - 1e-9;
      if (!inside) break;
      const Location w = loc.walk(p, cell, 64);
      ASSERT_EQ(int(w.status), int(LocateStatus::Inside)) << "path " << path << " step " << steps;
      const Location f = loc.find(p, cell);
      ASSERT_EQ(f.cell, w.cell);
      bvh += f.used_bvh;
      cell = w.cell;
      ++steps;
    }
  }
  EXPECT_GT(steps, 10000);
  EXPECT_EQ(bvh, 0);
}

TEST(CellLocator, AdversarialPointsOnFacesVerticesEdgesAndJustOutside) {
  const UnstructuredMesh m = mixedMesh(6, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int32_t> anycell(0, m.cellCount() - 1);
  std::vector<Vec3> pts;
  for (std::int32_t n = 0; n < m.nodeCount(); ++n) pts.push_back(m.node(n));  // vertices
  for (std::int32_t c = 0; c < m.cellCount(); ++c) {
    const int nf = m.faceCount(c);
    for (int f = 0; f < nf; ++f) {
      std::int32_t fn[4];
      const int k = m.faceNodes(c, f, fn);
      Vec3 g{0, 0, 0};
      for (int i = 0; i < k; ++i)
        for (int a = 0; a < 3; ++a) g[a] += m.node(fn[i])[a] / k;
      pts.push_back(g);  // face centroids (on the bilinear face for quads too)
      const Vec3 e0 = m.node(fn[0]), e1 = m.node(fn[1]);
      pts.push_back({0.5 * (e0[0] + e1[0]), 0.5 * (e0[1] + e1[1]), 0.5 * (e0[2] + e1[2])});  // edge midpoints
    }
  }
  int outside = 0, inside = 0;
  for (const Vec3& p : pts) {
    const Location ref = loc.findBruteForce(p);
    ASSERT_EQ(int(ref.status), int(LocateStatus::Inside));  // every such point is in the mesh
    expectSame(loc, loc.find(p, anycell(rng)), ref, p, "walk from a random cell");
    expectSame(loc, loc.findBvh(p, Query::OccludedRay), ref, p, "occluded ray");
    expectSame(loc, loc.findBvh(p, Query::PointQuery), ref, p, "point query");
    ++inside;
  }
  // just outside the hull: each hull face centroid pushed out by 1e-7 of the cell size
  for (std::int32_t c = 0; c < m.cellCount(); ++c)
    for (int f = 0; f < m.faceCount(c); ++f) {
      if (!UnstructuredMesh::isBoundary(m.neighbour(c, f))) continue;
      std::int32_t fn[4];
      const int k = m.faceNodes(c, f, fn);
      Vec3 g{0, 0, 0};
      for (int i = 0; i < k; ++i)
        for (int a = 0; a < 3; ++a) g[a] += m.node(fn[i])[a] / k;
      for (int a = 0; a < 3; ++a) {
        if (g[a] < 1e-12) g[a] = -1e-8;
        if (g[a] > 1 - 1e-12) g[a] = 1 + 1e-8;
      }
      const Location ref = loc.findBruteForce(g);
      EXPECT_EQ(int(ref.status), int(LocateStatus::Outside));
      const Location w = loc.find(g, c);
      EXPECT_EQ(int(w.status), int(LocateStatus::Outside));
      EXPECT_EQ(w.boundary, UnstructuredMesh::boundaryIndex(m.neighbour(c, f)));
      expectSame(loc, loc.findBvh(g, Query::OccludedRay), ref, g, "occluded ray, just outside");
      expectSame(loc, loc.findBvh(g, Query::PointQuery), ref, g, "point query, just outside");
      ++outside;
    }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 100);
}

TEST(CellLocator, StretchedBoundaryLayerCells) {
  // first layer 1e-4 high under cells 0.1 wide: aspect ratio 1000 at the wall
  const UnstructuredMesh m = mixedMesh(10, 0.1, 1e-4, 9);
  const CellLocator loc(m);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::uniform_int_distribution<std::int32_t> anycell(0, m.cellCount() - 1);
  int n = 0;
  for (int i = 0; i < 20000; ++i) {
    // points within the first few layers, log-uniform in height, some on the wall, some below it
    Vec3 p = {U(rng), U(rng), std::pow(10.0, -7 + 5 * U(rng))};
    if (i % 10 == 0) p[2] = 0;
    if (i % 10 == 1) p[2] = -p[2];
    const Location ref = loc.findBruteForce(p);
    expectSame(loc, loc.findBvh(p, Query::OccludedRay), ref, p, "occluded ray, boundary layer");
    expectSame(loc, loc.findBvh(p, Query::PointQuery), ref, p, "point query, boundary layer");
    const Location f = loc.find(p, anycell(rng));
    expectSame(loc, f, ref, p, "find, boundary layer");
    if (f.status == LocateStatus::Outside) {
      EXPECT_EQ(m.boundaryName(f.boundary), "wall");
    }
    n += ref.status == LocateStatus::Inside;
  }
  EXPECT_GT(n, 15000);
}

TEST(CellLocator, OutsidePointsKnowTheirBoundary) {
  const UnstructuredMesh m = mixedMesh(6, 0.1);
  const CellLocator loc(m);
  const int wall = m.findBoundary("wall"), far = m.findBoundary("farfield");
  // below the wall, cold and from a hint above it
  const Location a = loc.find({0.5, 0.5, -0.01});
  EXPECT_EQ(int(a.status), int(LocateStatus::Outside));
  EXPECT_EQ(a.boundary, wall);
  const std::int32_t above = loc.locate({0.5, 0.5, 0.02});
  ASSERT_GE(above, 0);
  const Location b = loc.find({0.5, 0.5, -0.01}, above);
  EXPECT_EQ(b.boundary, wall);
  EXPECT_GE(b.cell, 0);  // the hull cell: the hint for the next query
  // beyond the far field
  EXPECT_EQ(loc.find({1.2, 0.5, 0.5}).boundary, far);
  EXPECT_EQ(loc.find({0.5, 0.5, 1.01}, loc.locate({0.5, 0.5, 0.99})).boundary, far);
  EXPECT_EQ(loc.locate({7, 7, 7}), -1);
}

TEST(CellLocator, PlanarTriQuadMesh) {
  RawMesh raw = planarMesh(30, 20, {-1, -1, 0}, {2, 1, 0}, 0.2, 6);
  const UnstructuredMesh m = buildMesh(raw, MeshOptions{{}, "", 1, 1, 1, {}, {}});
  const CellLocator loc(m);
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<std::int32_t> anycell(0, m.cellCount() - 1);
  for (int i = 0; i < 20000; ++i) {
    Vec3 p = randomPoint(rng, m, 0.02);
    p[2] = 123.0;  // ignored in 2D
    const Location ref = loc.findBruteForce(p);
    expectSame(loc, loc.findBvh(p, Query::OccludedRay), ref, p, "2D occluded ray");
    expectSame(loc, loc.findBvh(p, Query::PointQuery), ref, p, "2D point query");
    const Location f = loc.find(p, anycell(rng));
    expectSame(loc, f, ref, p, "2D find");
    if (f.status == LocateStatus::Outside && p[0] > -1 && p[0] < 2) {
      EXPECT_EQ(m.boundaryName(f.boundary), p[1] < -1 ? "wall" : "farfield") << p[0] << " " << p[1];
    }
  }
  for (std::int32_t n = 0; n < m.nodeCount(); ++n) EXPECT_GE(loc.locate(m.node(n), anycell(rng)), 0) << "node " << n;
}

TEST(CellLocator, ConcurrentQueriesGiveTheSerialAnswers) {
  const UnstructuredMesh m = mixedMesh(10, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(1);
  std::vector<Vec3> pts(20000);
  for (auto& p : pts) p = randomPoint(rng, m, 0.05);
  std::vector<std::int32_t> serial(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) serial[i] = loc.locate(pts[i], i ? serial[i - 1] : -1);
  std::vector<std::int32_t> par(pts.size(), -7);
  std::vector<std::thread> th;
  for (int t = 0; t < 4; ++t)
    th.emplace_back([&, t] {
      for (std::size_t i = std::size_t(t); i < pts.size(); i += 4) par[i] = loc.locate(pts[i], -1);
    });
  for (auto& x : th) x.join();
  EXPECT_EQ(serial, par);
}

}  // namespace
}  // namespace icetraj::mesh

namespace icetraj::mesh {
namespace {

TEST(CellLocator, BatchGivesTheSameBitsAsOneLaneAtATime) {
  const UnstructuredMesh m = mixedMesh(8, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> U(-0.02, 0.02);
  const std::size_t n = 1000;
  std::vector<double> x(n), y(n), z(n), xi[3];
  for (auto& c : xi) c.assign(n, std::nan(""));
  std::vector<std::int32_t> hint(n);
  std::vector<std::uint8_t> active(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = randomPoint(rng, m, 0.03);
    const Location near = loc.find({p[0] + U(rng), p[1] + U(rng), p[2] + U(rng)});  // a nearby point's cell
    hint[i] = i % 7 == 0 ? -1 : (near.status == LocateStatus::Inside ? near.cell : -1);
    // Newton starts: the nearby point's xi (as a moving lane has), none (NaN), or one outside the
    // reference element (a start left over from another cell: the centre is used instead)
    for (int a = 0; a < 3; ++a)
      xi[a][i] = i % 3 == 0 ? std::nan("") : (i % 3 == 1 && near.status == LocateStatus::Inside ? near.xi[a] : 1.7);
    x[i] = p[0], y[i] = p[1], z[i] = p[2];
    active[i] = i % 11 != 5;
  }
  const double* start[3] = {xi[0].data(), xi[1].data(), xi[2].data()};
  for (const bool warm : {false, true}) {
    std::vector<Location> out(n);
    for (auto& L : out) L.cell = -77;
    loc.findBatch(n, x.data(), y.data(), z.data(), active.data(), hint.data(), warm ? start : nullptr, out.data());
    int started = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) {
        EXPECT_EQ(out[i].cell, -77);
        continue;
      }
      const double s[3] = {xi[0][i], xi[1][i], xi[2][i]};
      const Location L = loc.find({x[i], y[i], z[i]}, hint[i], warm ? s : nullptr);
      ASSERT_EQ(int(L.status), int(out[i].status)) << i;
      ASSERT_EQ(L.cell, out[i].cell) << i;
      EXPECT_EQ(L.boundary, out[i].boundary);
      EXPECT_EQ(L.hops, out[i].hops) << i;
      for (int k = 0; k < L.nodes; ++k) EXPECT_EQ(L.weights[k], out[i].weights[k]) << i;  // bit for bit
      // The start changes the weights at round-off only, never the cell.
      const Location C = loc.find({x[i], y[i], z[i]}, hint[i]);
      ASSERT_EQ(C.cell, L.cell) << i;
      for (int k = 0; k < L.nodes; ++k) EXPECT_NEAR(C.weights[k], L.weights[k], 1e-12) << i;
      started += warm && std::isfinite(s[0]) && s[0] != 1.7 && hint[i] >= 0;
    }
    if (warm) {
      EXPECT_GT(started, 200);
    }
  }
}

// find() tests the hint cell and, when the point left it across an interior face, that face's
// neighbour in the packed code; the rest of the walk resumes from there. It must be the walk's
// answer: the same cell after the same number of hops (the weights may differ at round-off, the
// packed tetrahedron's barycentric coordinates being computed in vector registers).
TEST(CellLocator, PackedFirstHopIsTheWalksFirstHop) {
  const UnstructuredMesh m = mixedMesh(10, 0.15);
  const CellLocator loc(m);
  std::mt19937_64 rng(77);
  std::uniform_int_distribution<std::int32_t> cell(0, m.cellCount() - 1);
  int by_hops[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    const std::int32_t c = cell(rng);
    // a point near c's centroid, pushed about a third of a cell out: inside c, a neighbour, or beyond
    const std::int32_t* nd = m.cellNodes(c);
    Vec3 g{0, 0, 0};
    const int n = m.cellNodeCount(c);
    for (int k = 0; k < n; ++k) g[0] += m.x()[nd[k]] / n, g[1] += m.y()[nd[k]] / n, g[2] += m.z()[nd[k]] / n;
    std::normal_distribution<double> G(0.0, 0.03);
    const Vec3 p{std::clamp(g[0] + G(rng), 0.001, 0.999), std::clamp(g[1] + G(rng), 0.001, 0.999),
                 std::clamp(g[2] + G(rng), 0.001, 0.999)};
    const Location f = loc.find(p, c);
    const Location w = loc.walk(p, c, loc.options().max_hops);
    ASSERT_EQ(int(w.status), int(LocateStatus::Inside)) << i;
    ASSERT_EQ(int(f.status), int(LocateStatus::Inside)) << i;
    EXPECT_EQ(f.cell, w.cell) << i;
    EXPECT_EQ(f.hops, w.hops) << i;
    EXPECT_FALSE(f.used_bvh) << i;
    for (int k = 0; k < f.nodes; ++k) EXPECT_NEAR(f.weights[k], w.weights[k], 1e-12) << i;
    ++by_hops[std::min(f.hops, 2)];
  }
  // every branch is taken: found in the hint, in the first hop's packed test, and further on
  EXPECT_GT(by_hops[0], 2000);
  EXPECT_GT(by_hops[1], 2000);
  EXPECT_GT(by_hops[2], 2000);
}

}  // namespace
}  // namespace icetraj::mesh

namespace icetraj::mesh {
namespace {

/// findMany(points) against find() point by point: the same Location, bit for bit.
void expectFindManyIsFind(const UnstructuredMesh& m, std::size_t n, std::uint64_t seed) {
  const CellLocator loc(m);
  std::mt19937_64 rng(seed);
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    // a fifth of them up to 5% outside the box (outside: the boundary behind them)
    const Vec3 p = randomPoint(rng, m, i % 5 == 0 ? 0.05 : 0.0);
    x[i] = p[0], y[i] = p[1], z[i] = p[2];
  }
  x[3] = std::nan("");  // a NaN coordinate: outside, wherever it sorts
  std::vector<Location> out(n);
  loc.findMany(n, x.data(), y.data(), z.data(), out.data());
  int inside = 0, outside_known = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Location L = loc.find({x[i], y[i], z[i]});
    ASSERT_EQ(int(L.status), int(out[i].status)) << i;
    ASSERT_EQ(L.cell, out[i].cell) << i;
    EXPECT_EQ(L.boundary, out[i].boundary) << i;
    EXPECT_EQ(L.nodes, out[i].nodes) << i;
    for (int k = 0; k < L.nodes; ++k) EXPECT_EQ(L.weights[k], out[i].weights[k]) << i;
    for (int a = 0; a < 3 && L.status == LocateStatus::Inside; ++a) EXPECT_EQ(L.xi[a], out[i].xi[a]) << i;
    inside += L.status == LocateStatus::Inside;
    outside_known += L.status == LocateStatus::Outside && L.boundary >= 0;
  }
  EXPECT_EQ(int(out[3].status), int(LocateStatus::Outside));
  EXPECT_GT(inside, int(n) / 2);  // (the test means something: most points are inside ...)
  EXPECT_GE(outside_known, std::max<int>(1, int(n) / 200));  // ... and some outside, behind a known boundary
}

TEST(CellLocator, FindManyGivesWhatFindGivesEachPoint) {
  expectFindManyIsFind(mixedMesh(10, 0.15), 5000, 41);
  expectFindManyIsFind(buildMesh(planarMesh(30, 20, {-1, -1, 0}, {2, 1, 0}, 0.2, 6), MeshOptions{{}, "", 1, 1, 1, {}, {}}),
                       3000, 42);  // 2D: z is ignored
}

}  // namespace
}  // namespace icetraj::mesh
