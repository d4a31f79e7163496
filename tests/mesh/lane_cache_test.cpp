// The per-lane cell cache of MeshFlowField (mesh/detail/lane_cache.hpp, FlowQuery::cache): its
// polynomial form of each type's map and shape functions, and that sampling with it gives what
// sampling without it gives, lane by lane, to round-off.
#include "mesh/detail/lane_cache.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "kernel/integrator.hpp"
#include "mesh/block_mesh.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::mesh {
namespace {

namespace ik = icetraj::kernel;
namespace lc = icetraj::mesh::detail::lane_cache;
using icetraj::mesh::detail::V4;
namespace md = icetraj::mesh::detail;
using namespace elements;

constexpr CellType kKinds[4] = {CellType::Hexahedron, CellType::Wedge, CellType::Pyramid, CellType::Tetra};

/// A random parametric point inside the reference element of t.
void randomInside(CellType t, std::mt19937_64& rng, double* xi) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (;;) {
    for (int a = 0; a < 3; ++a) xi[a] = U(rng);
    if (insideParametric(t, xi, -1e-3)) return;
  }
}

// The monomial coefficients reproduce every shape-function interpolation, and CachedMap4 the
// forward map and Jacobian of elements.hpp, for each 3D type in randomly distorted cells.
TEST(LaneCache, TheMonomialFormIsEachTypesMapAndShapeFunctions) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-0.2, 0.2);
  for (int kind = 0; kind < 4; ++kind) {
    const CellType t = kKinds[kind];
    const int n = nodeCount(t);
    for (int trial = 0; trial < 50; ++trial) {
      double X[8][3], f[8];
      const double(*ref)[3] = referenceNodes(t);
      for (int k = 0; k < n; ++k) {
        for (int a = 0; a < 3; ++a) X[k][a] = 2 * ref[k][a] + U(rng);
        f[k] = 10 * U(rng);
      }
      double xc[3][8], mono_f[8];
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < n; ++k) xc[a][k] = X[k][a];
      md::monomials(kind, f, mono_f);
      // one lane's entry repeated in the four lanes of a block
      double block[4 * lc::columns(3)] = {};
      auto put = [&](int k, double v) {
        for (int l = 0; l < 4; ++l) block[4 * k + l] = v;
      };
      for (int a = 0; a < 3; ++a) {
        double mono[8];
        md::monomials(kind, xc[a], mono);
        put(lc::kX0 + a, mono[0]);
        for (int j = 0; j < 7; ++j) put(lc::kMap + 3 * j + a, mono[j + 1]);
      }
      put(lc::kKind, kind);
      put(lc::kSize, 1);
      const md::CachedMap4 M(block);
      double xi[3];
      randomInside(t, rng, xi);
      // interpolation: sum N_k f_k against F0 + sum F_j u_j
      double N[8];
      shape(t, xi, N);
      double want = 0;
      for (int k = 0; k < n; ++k) want += N[k] * f[k];
      const V4 X4[3] = {md::splat4(xi[0]), md::splat4(xi[1]), md::splat4(xi[2])};
      V4 u[7];
      M.monomialsAt(X4, u);
      double got = mono_f[0];
      for (int j = 0; j < 7; ++j) got += mono_f[j + 1] * u[j][0];
      EXPECT_NEAR(got, want, 1e-12) << "kind " << kind;
      // forward map and Jacobian
      double x[3], J[3][3];
      forwardMap(t, X, xi, x);
      jacobian(t, X, xi, J);
      V4 x4[3], J4[3][3];
      M.eval(X4, x4, J4);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(x4[a][0] + M.X0[a][0], x[a], 1e-12) << "kind " << kind;
        for (int b = 0; b < 3; ++b) EXPECT_NEAR(J4[a][b][0], J[a][b], 1e-12) << "kind " << kind << " J" << a << b;
      }
      // the inside test
      int face;
      const double v = violation(t, xi, &face);
      EXPECT_NEAR(M.violation(X4)[0], v, 1e-15) << "kind " << kind;
      const double out[3] = {xi[0] + 0.7, xi[1] - 0.9, xi[2] + 0.4};
      EXPECT_NEAR(M.violation(std::array<V4, 3>{md::splat4(out[0]), md::splat4(out[1]), md::splat4(out[2])}.data())[0],
                  violation(t, out, &face), 1e-15)
          << "kind " << kind;
    }
  }
}

const double kA[3] = {30.0, -2.0, 0.5};
const double kG[3][3] = {{3, -7, 1}, {2, 1, -4}, {-5, 9, 2}};

std::shared_ptr<const UnstructuredMesh> mixedMesh(BlockMix mix, double jitter, bool density) {
  BlockSpec s;
  s.nx = s.ny = s.nz = 6;
  s.jitter = jitter;
  s.mix = mix;
  RawMesh raw = blockMesh(s);
  addLinearField(raw, "U", 3, kA, kG, false);
  MeshOptions o;
  if (density) {
    const double r0[1] = {1.1};
    const double rg[1][3] = {{0.1, -0.05, 0.02}};
    addLinearField(raw, "rho", 1, r0, rg, false);
    o.density = "rho";
  }
  return std::make_shared<const UnstructuredMesh>(buildMesh(raw, o));
}

/// Lanes moving along straight lines, sampled with or without a lane cache.
struct Lanes {
  std::size_t n, columns;
  std::vector<double> x, y, z, u, v, w, rho, cache, xi;
  std::vector<std::uint8_t> active, flag;
  std::vector<std::int32_t> cell;
  Lanes(std::size_t n_, std::size_t columns_)
      : n(n_), columns(columns_), x(n), y(n), z(n), u(n), v(n), w(n), rho(n), cache(columns * ((n + 3) / 4 * 4), 0.0),
        xi(3 * n, std::nan("")),
        active(n, 1), flag(n), cell(n, -1) {}
  void sample(const MeshFlowField& f, bool cached) {
    ik::FlowQuery q;
    q.n = n;
    q.x = x.data(), q.y = y.data(), q.z = z.data();
    q.active = active.data();
    q.u = u.data(), q.v = v.data(), q.w = w.data(), q.rho = rho.data();
    q.cell = cell.data();
    for (int a = 0; a < 3; ++a) q.xi[a] = xi.data() + a * n;
    q.flag = flag.data();
    if (cached) q.cache = cache.data();
    f.sample(q);
  }
  /// Column k of lane i of the cache (FlowQuery::cache's blocks of four lanes).
  double& entry(int k, std::size_t i) { return cache[(i / 4) * 4 * columns + 4 * std::size_t(k) + i % 4]; }
};

// A 2D cell's entry (fillLaneCache) is the 3D cell it is the base of, extruded by a unit z: at
// t = 0 its map, Jacobian and field are the triangle's or quadrilateral's, and its inside test
// is theirs (clamped at 0 by the extrusion's own t >= 0).
TEST(LaneCache, APlanarCellIsTheBaseOfItsExtrudedCell) {
  RawMesh raw = planarMesh(6, 6, {0, 0, 0}, {1, 1, 0}, 0.2, 7);
  addLinearField(raw, "U", 3, kA, kG, false);
  const auto mesh = std::make_shared<const UnstructuredMesh>(buildMesh(raw, MeshOptions{}));
  const UnstructuredMesh& m = *mesh;
  const MeshFlowField field(mesh);
  std::mt19937_64 rng(13);
  int seen[2] = {};
  for (std::int32_t c = 0; c < m.cellCount(); ++c) {
    const CellType t = m.cellType(c);
    const int kind = md::laneCacheKind(t);
    ASSERT_TRUE(kind == 4 || kind == 5) << c;
    ASSERT_EQ(md::cellTypeOfKind(kind), t);
    ++seen[kind - 4];
    std::vector<double> block(md::kPack * lc::columns(3), 0.0);
    md::fillLaneCache(m, 1, c, kind, 3, block.data(), 0);
    EXPECT_EQ(block[md::kPack * lc::kAffine], t == CellType::Triangle ? 1.0 : 0.0) << c;  // the quads are jittered
    const md::CachedMap4 M(block.data());
    double X[8][3];
    for (int k = 0; k < nodeCount(t); ++k) {
      const Vec3 x = m.node(m.cellNodes(c)[k]);
      for (int a = 0; a < 3; ++a) X[k][a] = x[a];
    }
    for (int trial = 0; trial < 5; ++trial) {
      double xi[3];
      randomInside(t, rng, xi);
      xi[2] = 0;
      double x[3], J[3][3];
      forwardMap(t, X, xi, x);
      jacobian(t, X, xi, J);
      const V4 X4[3] = {md::splat4(xi[0]), md::splat4(xi[1]), md::splat4(xi[2])};
      V4 x4[3], J4[3][3];
      M.eval(X4, x4, J4);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(x4[a][0] + M.X0[a][0], a < 2 ? x[a] : 0.0, 1e-13) << c;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) EXPECT_NEAR(J4[a][b][0], J[a][b], 1e-13) << c;
      EXPECT_EQ(J4[0][2][0], 0.0);
      EXPECT_EQ(J4[1][2][0], 0.0);
      EXPECT_EQ(J4[2][0][0], 0.0);
      EXPECT_EQ(J4[2][1][0], 0.0);
      EXPECT_EQ(J4[2][2][0], 1.0);
      V4 f[3];
      md::fieldCached<3>(M, X4, f);
      const Vec3 want = field.velocityAt({x[0], x[1], 0});
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(f[a][0], want[a], 1e-11) << c;
      int face;
      EXPECT_NEAR(M.violation(X4)[0], std::max(0.0, violation(t, xi, &face)), 1e-15) << c;
      const double out[3] = {xi[0] + 0.7, xi[1] - 0.9, 0};
      EXPECT_NEAR(M.violation(std::array<V4, 3>{md::splat4(out[0]), md::splat4(out[1]), V4{}}.data())[0],
                  std::max(0.0, violation(t, out, &face)), 1e-15)
          << c;
    }
  }
  EXPECT_GT(seen[0], 10);  // triangles
  EXPECT_GT(seen[1], 10);  // quadrilaterals
}

struct SamplingCase {
  BlockMix mix;
  bool density;
  std::size_t lanes;
  double first_layer;   // > 0: boundary-layer cells of aspect ratio ~ 1 / (6 first_layer) at the wall
  bool planar = false;  // a 2D mesh of triangles and quadrilaterals instead (mix unused)
};

/// The mesh of a SamplingCase (6^3 blocks, jitter 0.15; planar: 12 x 12 quads, half of them cut
/// into triangles).
std::shared_ptr<const UnstructuredMesh> samplingMesh(const SamplingCase& c) {
  if (c.planar) {
    RawMesh raw = planarMesh(12, 12, {0, 0, 0}, {1, 1, 0}, 0.15, 3);
    addLinearField(raw, "U", 3, kA, kG, false);
    MeshOptions o;
    if (c.density) {
      const double r0[1] = {1.1};
      const double rg[1][3] = {{0.1, -0.05, 0.02}};
      addLinearField(raw, "rho", 1, r0, rg, false);
      o.density = "rho";
    }
    return std::make_shared<const UnstructuredMesh>(buildMesh(raw, o));
  }
  if (c.first_layer <= 0) return mixedMesh(c.mix, 0.15, c.density);
  BlockSpec s;
  s.nx = s.ny = s.nz = 6;
  s.jitter = 0.15;
  s.mix = c.mix;
  s.first_layer = c.first_layer;
  RawMesh raw = blockMesh(s);
  addLinearField(raw, "U", 3, kA, kG, false);
  return std::make_shared<const UnstructuredMesh>(buildMesh(raw, MeshOptions{}));
}

// Along random paths through meshes of each type (and the mixed one, and a boundary-layer one),
// leaving through the wall (z = 0) and the far field, with inactive lanes and lane counts that are
// not a multiple of four (and more lanes than sample() locates at once): the cached sample gives
// each lane the flag of the uncached one, inside the same cell, its velocity, density and xi to
// round-off, and leaves inactive lanes alone. Most answers come from the cache: a mirror of the
// cached lanes whose cached velocity is offset by +1000 shows which.
TEST(LaneCache, SamplingWithTheCacheGivesWhatSamplingWithoutItGives) {
  const SamplingCase cases[] = {
      {BlockMix::Mixed, true, 203, 0},      {BlockMix::Mixed, false, 203, 0},
      {BlockMix::Hexahedra, true, 203, 0},  {BlockMix::Wedges, false, 203, 0},
      {BlockMix::Pyramids, true, 203, 0},   {BlockMix::Tetrahedra, false, 203, 0},
      {BlockMix::Mixed, false, 601, 0},     {BlockMix::Hexahedra, false, 203, 1.0 / 6 / 200},
      {BlockMix::Mixed, false, 203, 1.0 / 6 / 50},
      {BlockMix::Mixed, false, 203, 0, true},       {BlockMix::Mixed, true, 601, 0, true},
  };
  for (const SamplingCase& sc : cases) {
    SCOPED_TRACE(testing::Message() << "mix " << int(sc.mix) << " density " << sc.density << " lanes " << sc.lanes
                                    << " first layer " << sc.first_layer << " planar " << sc.planar);
    const auto mesh = samplingMesh(sc);
    const MeshFlowField field(mesh);
    const std::size_t kN = sc.lanes;
    Lanes with(kN, field.laneCacheColumns()), without(kN, 0), mirror(kN, field.laneCacheColumns());
    ASSERT_EQ(field.laneCacheColumns(), lc::columns(sc.density ? 4 : 3));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0.02, 0.98), D(-1, 1);
    std::vector<double> dx(kN), dy(kN), dz(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      with.x[i] = U(rng), with.y[i] = U(rng), with.z[i] = sc.first_layer > 0 ? 0.02 * U(rng) : U(rng);
      const double step = (i % 3 == 0 ? 0.3 : 0.04) / (sc.planar ? 12 : 6);  // of a cell: 30% or 4%
      dx[i] = step * D(rng), dy[i] = step * D(rng), dz[i] = step * D(rng);
      if (sc.first_layer > 0) dz[i] = -std::fabs(dz[i]) * 0.05;  // slowly down into the wall
      if (sc.planar) with.z[i] = dz[i] = 0;
      with.active[i] = i % 17 != 5;
    }
    without.x = with.x, without.y = with.y, without.z = with.z, without.active = with.active;
    long from_cache = 0, compared = 0;
    for (int step = 0; step < 120; ++step) {
      // the mirror: this query of the cached lanes with every cached velocity offset by +1000
      mirror.x = with.x, mirror.y = with.y, mirror.z = with.z, mirror.active = with.active;
      mirror.cell = with.cell, mirror.xi = with.xi, mirror.cache = with.cache;
      for (std::size_t i = 0; i < kN; ++i) mirror.entry(lc::kField, i) += 1000;
      mirror.sample(field, true);
      for (std::size_t i = 0; i < kN; ++i)
        if (!with.active[i]) with.u[i] = -77, with.flag[i] = 99, with.cell[i] = -5;
      with.sample(field, true);
      without.sample(field, false);
      for (std::size_t i = 0; i < kN; ++i) {
        SCOPED_TRACE(testing::Message() << "step " << step << " lane " << i);
        if (!with.active[i]) {
          ASSERT_EQ(with.u[i], -77);
          ASSERT_EQ(with.flag[i], 99);
          ASSERT_EQ(with.cell[i], -5);
          ASSERT_EQ(with.entry(lc::kKey, i), 0.0);
          with.cell[i] = -1;
          continue;
        }
        ASSERT_EQ(with.flag[i], without.flag[i]);
        // (outside, the cell is the hull cell the search ended in, which depends on the path)
        if (with.flag[i] != ik::kFlowOk) continue;
        ASSERT_EQ(with.cell[i], without.cell[i]);
        ++compared;
        EXPECT_NEAR(with.u[i], without.u[i], 1e-11);
        EXPECT_NEAR(with.v[i], without.v[i], 1e-11);
        EXPECT_NEAR(with.w[i], without.w[i], 1e-11);
        if (sc.density) {
          EXPECT_NEAR(with.rho[i], without.rho[i], 1e-13);
        }
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(with.xi[a * kN + i], without.xi[a * kN + i], 1e-12);
        if (std::fabs(mirror.u[i] - with.u[i] - 1000) < 1e-6) {
          ++from_cache;
        } else {
          EXPECT_NEAR(mirror.u[i], with.u[i], 1e-11);  // else the same answer, from the mesh
        }
      }
      for (std::size_t i = 0; i < kN; ++i) {
        with.x[i] = without.x[i] = with.x[i] + dx[i];
        with.y[i] = without.y[i] = with.y[i] + dy[i];
        with.z[i] = without.z[i] = with.z[i] + dz[i];
      }
    }
    EXPECT_GT(compared, 4000);
    EXPECT_GT(from_cache, compared / 2);  // two lanes in three move 4% of a cell per query
  }
}

// A lane's answers do not depend on the lanes that share its vector (which a campaign's thread
// scheduling decides): the same paths sampled alone and interleaved with other lanes give the
// same bits, step after step (Newton's iteration and the predictor kept for the next query are
// each lane's own).
TEST(LaneCache, ALanesAnswersDoNotDependOnTheLanesBesideIt) {
  for (const bool planar : {false, true}) {
    SCOPED_TRACE(planar ? "2D mesh" : "3D mesh");
    const auto mesh = samplingMesh({BlockMix::Mixed, false, 0, 0, planar});
    const MeshFlowField field(mesh);
    constexpr std::size_t kN = 64;
    Lanes alone(kN, field.laneCacheColumns()), mixed(2 * kN, field.laneCacheColumns());
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> U(0.05, 0.95), D(-1, 1);
    std::vector<double> d(3 * 2 * kN);
    for (std::size_t i = 0; i < 2 * kN; ++i) {
      mixed.x[i] = U(rng), mixed.y[i] = U(rng), mixed.z[i] = U(rng);
      const double step = (i % 5 == 0 ? 0.3 : i % 2 ? 0.002 : 0.05) / 6;  // of a cell: 30%, 5%, 0.2%
      for (int a = 0; a < 3; ++a) d[3 * i + a] = step * D(rng);
      if (planar) mixed.z[i] = d[3 * i + 2] = 0;
    }
    // lane k alone is lane 2k + 1 of the mixed set
    for (std::size_t k = 0; k < kN; ++k)
      alone.x[k] = mixed.x[2 * k + 1], alone.y[k] = mixed.y[2 * k + 1], alone.z[k] = mixed.z[2 * k + 1];
    for (int step = 0; step < 60; ++step) {
      alone.sample(field, true);
      mixed.sample(field, true);
      for (std::size_t k = 0; k < kN; ++k) {
        const std::size_t i = 2 * k + 1;
        SCOPED_TRACE(testing::Message() << "step " << step << " lane " << k);
        ASSERT_EQ(alone.flag[k], mixed.flag[i]);
        ASSERT_EQ(alone.u[k], mixed.u[i]);
        ASSERT_EQ(alone.v[k], mixed.v[i]);
        ASSERT_EQ(alone.w[k], mixed.w[i]);
        for (int a = 0; a < 3; ++a) ASSERT_EQ(std::isnan(alone.xi[a * kN + k]) ? 0.0 : alone.xi[a * kN + k],
                                              std::isnan(mixed.xi[a * 2 * kN + i]) ? 0.0 : mixed.xi[a * 2 * kN + i]);
      }
      for (std::size_t i = 0; i < 2 * kN; ++i) {
        mixed.x[i] += d[3 * i], mixed.y[i] += d[3 * i + 1], mixed.z[i] += d[3 * i + 2];
        if (i % 2) alone.x[i / 2] = mixed.x[i], alone.y[i / 2] = mixed.y[i], alone.z[i / 2] = mixed.z[i];
      }
    }
  }
}

/// Two solutions on one 4^3 hexahedral grid: the same cells, velocities kA + kG x and
/// (-5, 1, 2) + kG x.
struct TwoFields {
  static RawMesh grid(const double* a) {
    BlockSpec s;
    s.nx = s.ny = s.nz = 4;
    RawMesh raw = blockMesh(s);
    addLinearField(raw, "U", 3, a, kG, false);
    return raw;
  }
  static constexpr double kA2[3] = {-5, 1, 2};
  MeshFlowField f1{buildMesh(grid(kA))}, f2{buildMesh(grid(kA2))};
};

// Two fields on one mesh (two solutions on one grid) sampled through one cache: each lane gets
// the field it asks, never the other's cached cell.
TEST(LaneCache, AFieldDoesNotReadAnotherFieldsEntries) {
  const TwoFields two;
  const MeshFlowField &f1 = two.f1, &f2 = two.f2;
  Lanes L(8, f1.laneCacheColumns());
  for (std::size_t i = 0; i < 8; ++i) L.x[i] = 0.1 + 0.1 * double(i), L.y[i] = 0.4, L.z[i] = 0.6;
  L.sample(f1, true);
  L.sample(f1, true);  // now answered from f1's entries
  L.sample(f2, true);  // the same cells, the same cache
  for (std::size_t i = 0; i < 8; ++i) {
    const Vec3 want = f2.velocityAt({L.x[i], L.y[i], L.z[i]});
    EXPECT_NEAR(L.u[i], want[0], 1e-11) << i;
    EXPECT_NEAR(L.v[i], want[1], 1e-11) << i;
  }
}

// The same with fields made far apart: their ids differ by 2^21, which the entry's key held
// modulo 2^21 before, so that the second field read the first one's entries as its own.
TEST(LaneCache, FieldsMadeMillionsApartDoNotShareEntries) {
  const RawMesh raw1 = TwoFields::grid(kA), raw2 = TwoFields::grid(TwoFields::kA2);
  const MeshFlowField f1{buildMesh(raw1)};
  const std::uint64_t apart = std::uint64_t(1) << 21;
  for (std::uint64_t k = 0; f1.id() + apart > ik::UniformFlow({0, 0, 0}).id() + 1; ++k) ASSERT_LT(k, apart);
  const MeshFlowField f2{buildMesh(raw2)};
  ASSERT_EQ(f2.id() - f1.id(), apart);  // (ids count the fields made, one at a time here)
  Lanes L(7, f1.laneCacheColumns());  // (7: a last block of fewer lanes, tested lane by lane, too)
  for (std::size_t i = 0; i < 7; ++i) L.x[i] = 0.1 + 0.1 * double(i), L.y[i] = 0.4, L.z[i] = 0.6;
  L.sample(f1, true);
  L.sample(f1, true);
  L.sample(f2, true);
  for (std::size_t i = 0; i < 7; ++i) {
    const Vec3 want = f2.velocityAt({L.x[i], L.y[i], L.z[i]});
    EXPECT_NEAR(L.u[i], want[0], 1e-11) << i;
    EXPECT_NEAR(L.v[i], want[1], 1e-11) << i;
  }
}

// A lane inside its cached cell is answered from the cache alone: a changed cached coefficient
// changes the answer (so the test above compared the cached path, not the mesh's), and a cache
// whose key is another cell is not read.
TEST(LaneCache, ALaneInItsCachedCellIsAnsweredFromTheCache) {
  const auto mesh = mixedMesh(BlockMix::Mixed, 0.1, false);
  const MeshFlowField field(mesh);
  Lanes L(8, field.laneCacheColumns());
  for (std::size_t i = 0; i < 8; ++i) L.x[i] = 0.1 + 0.1 * double(i), L.y[i] = 0.4, L.z[i] = 0.6;
  L.sample(field, true);
  const std::vector<double> u0 = L.u;
  for (std::size_t i = 0; i < 8; ++i) L.entry(lc::kField, i) += 1000;  // F[u][0], the constant term of u
  L.sample(field, true);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(L.u[i], u0[i] + 1000, 1e-9) << i;
  for (std::size_t i = 0; i < 8; ++i) L.entry(lc::kKey, i) += 1;  // another cell's key
  L.sample(field, true);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(L.u[i], u0[i], 1e-11) << i;  // read from the mesh, refilled
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(L.entry(lc::kKey, i), lc::keyOf(L.cell[i]));
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(L.entry(lc::kOwner, i), lc::ownerOf(field.id()));
}

// An affine cell (every tetrahedron; a hexahedron of an undistorted grid) is cached with its exact,
// constant inverse map, and its lanes are answered by it: xi = J^-1 (p - X0), the entry's last
// answer (xi 0 at X0) never written back, so that the answer does not depend on the lane's past
// or its neighbours. A distorted hexahedron is not affine, and its entry follows the lane.
TEST(LaneCache, AnAffineCellIsAnsweredByItsInverseMap) {
  struct Case {
    BlockMix mix;
    double jitter;
    bool affine;
  };
  for (const Case c : {Case{BlockMix::Tetrahedra, 0.15, true}, Case{BlockMix::Hexahedra, 0.0, true},
                       Case{BlockMix::Wedges, 0.0, true}, Case{BlockMix::Pyramids, 0.0, true},
                       Case{BlockMix::Hexahedra, 0.15, false}}) {
    SCOPED_TRACE(testing::Message() << "mix " << int(c.mix) << " jitter " << c.jitter);
    const auto mesh = mixedMesh(c.mix, c.jitter, false);
    const MeshFlowField field(mesh);
    constexpr std::size_t kN = 16;
    Lanes L(kN, field.laneCacheColumns()), plain(kN, field.laneCacheColumns());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0.1, 0.9);
    for (std::size_t i = 0; i < kN; ++i) L.x[i] = plain.x[i] = U(rng), L.y[i] = plain.y[i] = U(rng), L.z[i] = plain.z[i] = U(rng);
    L.sample(field, true);
    for (std::size_t i = 0; i < kN; ++i) {
      ASSERT_EQ(L.flag[i], ik::kFlowOk);
      EXPECT_EQ(L.entry(lc::kAffine, i), c.affine ? 1.0 : 0.0) << i;
      if (!c.affine) continue;
      // the stored inverse inverts the cell's Jacobian, and the last answer is xi 0 at node 0
      double X[8][3], J[3][3];
      mesh->gatherNodes(L.cell[i], X);
      const double centre[3] = {0.25, 0.25, 0.25};
      jacobian(mesh->cellType(L.cell[i]), X, centre, J);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          double id = 0;
          for (int k = 0; k < 3; ++k) id += L.entry(lc::kJinv + 3 * a + k, i) * J[k][b];
          EXPECT_NEAR(id, a == b ? 1.0 : 0.0, 1e-12);
        }
        EXPECT_EQ(L.entry(lc::kXiLast + a, i), 0.0);
        EXPECT_EQ(L.entry(lc::kPLast + a, i), X[0][a]);
      }
    }
    const std::vector<double> filled = L.cache;
    const std::vector<std::int32_t> first_cell = L.cell;
    // small moves inside the cells: answered from the cache, as the uncached path answers
    for (int step = 0; step < 5; ++step) {
      for (std::size_t i = 0; i < kN; ++i) L.x[i] = plain.x[i] = plain.x[i] + 1e-4, L.y[i] = plain.y[i] -= 2e-4;
      L.sample(field, true);
      plain.sample(field, false);
      for (std::size_t i = 0; i < kN; ++i) {
        ASSERT_EQ(L.cell[i], plain.cell[i]);
        EXPECT_NEAR(L.u[i], plain.u[i], 1e-11);
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(L.xi[a * kN + i], plain.xi[a * kN + i], 1e-12);
      }
    }
    // (the lanes still in their first cell: a lane that changed cell has another cell's entry)
    int stayed = 0, rewritten = 0;
    for (std::size_t i = 0; i < kN; ++i) {
      if (L.cell[i] != first_cell[i]) continue;
      ++stayed;
      bool changed = false;
      for (int k = lc::kXiLast; k < lc::kAffine; ++k)
        changed = changed || L.entry(k, i) != filled[(i / 4) * 4 * L.columns + 4 * std::size_t(k) + i % 4];
      rewritten += changed;
    }
    EXPECT_GE(stayed, int(kN) / 2);
    EXPECT_EQ(rewritten, c.affine ? 0 : stayed);
    // A jump of several cells while the hint stays (inside the mesh, and out through its faces):
    // the cell and flag of the uncached path.
    for (std::size_t i = 0; i < kN; ++i) L.x[i] = plain.x[i] = plain.x[i] + 0.45, L.z[i] = plain.z[i] = plain.z[i] - 0.3;
    L.sample(field, true);
    plain.sample(field, false);
    for (std::size_t i = 0; i < kN; ++i) {
      ASSERT_EQ(L.flag[i], plain.flag[i]) << i;
      EXPECT_EQ(L.cell[i], plain.cell[i]) << i;
    }
  }
}

// Every type reproduces a linear field exactly through the cached path too (the thesis' check of
// an interpolation, section 3.1.4), at points moving a little inside their cells.
TEST(LaneCache, ALinearFieldIsReproducedExactlyFromTheCache) {
  for (const BlockMix mix : {BlockMix::Hexahedra, BlockMix::Wedges, BlockMix::Pyramids, BlockMix::Tetrahedra}) {
    const auto mesh = mixedMesh(mix, 0.18, false);
    const MeshFlowField field(mesh);
    constexpr std::size_t kN = 64;
    Lanes L(kN, field.laneCacheColumns());
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> U(0.05, 0.95), D(-1e-3, 1e-3);
    for (std::size_t i = 0; i < kN; ++i) L.x[i] = U(rng), L.y[i] = U(rng), L.z[i] = U(rng);
    for (int step = 0; step < 5; ++step) {
      L.sample(field, true);
      for (std::size_t i = 0; i < kN; ++i) {
        ASSERT_EQ(L.flag[i], ik::kFlowOk);
        const double p[3] = {L.x[i], L.y[i], L.z[i]};
        const double got[3] = {L.u[i], L.v[i], L.w[i]};
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(got[a], kA[a] + kG[a][0] * p[0] + kG[a][1] * p[1] + kG[a][2] * p[2], 1e-12)
              << "mix " << int(mix) << " lane " << i;
        L.x[i] += D(rng), L.y[i] += D(rng), L.z[i] += D(rng);
      }
    }
  }
}

// The integrator keeps a batch's cache per field: a batch stepped in one mesh field and then in
// another on the same mesh with a different velocity gets the second field's velocity, not the
// cached first one's.
TEST(LaneCache, ABatchSteppedInAnotherFieldDoesNotReadTheFirstOnesCache) {
  const TwoFields two;
  const MeshFlowField &f1 = two.f1, &f2 = two.f2;
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof3;
  cfg.dt = 1e-4;
  cfg.t_max = 1;
  ik::FragmentParams p;
  p.mass = 0.01;
  p.area = 0.01;
  p.chord = 0.1;
  ik::FragmentState st;
  st.position = {0.5, 0.5, 0.5};
  const ik::Integrator i1(cfg, f1), i2(cfg, f2);
  ik::ParticleBatch b(ik::Model::Dof3, 1);
  b.set(0, st, p);
  i1.step(b);  // the lane's cell is now cached, with f1's velocity
  ASSERT_GE(b.cell()[0], 0);
  // the reference: the same state in a fresh lane (no cell hint, no cache), stepped in f2
  ik::ParticleBatch fresh(ik::Model::Dof3, 1);
  fresh.set(0, b.get(0), p, b.time()[0]);
  i2.step(b);
  i2.step(fresh);
  const ik::FragmentState got = b.get(0), want = fresh.get(0);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(got.velocity[a], want.velocity[a], 1e-12) << a;
  // and the two fields differ enough for the check to tell them apart
  EXPECT_GT(std::fabs(f1.velocityAt({0.5, 0.5, 0.5})[0] - f2.velocityAt({0.5, 0.5, 0.5})[0]), 10);
}

// A lane a driver moves (ParticleBatch::moveLane, to keep the active lanes in front) takes its
// cache entry along: its trajectory is the same bits as in a batch where it never moved, even when
// the lane it moves into had cached the same cell for another fragment.
TEST(LaneCache, AMovedLaneKeepsItsCacheEntry) {
  // a velocity that is not linear in x (a linear one is reproduced whatever the Newton start)
  BlockSpec s;
  s.nx = s.ny = s.nz = 6;
  s.jitter = 0.15;
  RawMesh raw = blockMesh(s);
  addLinearField(raw, "U", 3, kA, kG, false);
  std::vector<double>& u = raw.point_data["U"].values;
  for (std::size_t n = 0; n < u.size(); ++n) u[n] *= 1 + 0.3 * std::sin(7.0 * double(n));
  const MeshFlowField field(buildMesh(raw, MeshOptions{}));
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof3;
  cfg.dt = 1e-4;
  cfg.t_max = 1;
  const ik::Integrator integ(cfg, field);
  ik::FragmentParams p;
  p.mass = 0.01;
  p.area = 0.01;
  p.chord = 0.1;
  constexpr std::size_t kN = 64;
  ik::ParticleBatch moved(ik::Model::Dof3, 2 * kN), still(ik::Model::Dof3, kN);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.2, 0.8), V(-30, 30);
  for (std::size_t k = 0; k < kN; ++k) {
    ik::FragmentState mover, other;
    mover.position = other.position = {U(rng), U(rng), U(rng)};
    other.velocity = {V(rng), V(rng), V(rng)};  // the same first cell, another path in it
    moved.set(k, other, p);
    moved.set(kN + k, mover, p);
    still.set(k, mover, p);
  }
  for (int step = 0; step < 10; ++step) integ.step(moved), integ.step(still);
  for (std::size_t k = 0; k < kN; ++k) {
    moved.finish(k, ik::Status::Timeout);
    moved.moveLane(kN + k, k);
    moved.finish(kN + k, ik::Status::Timeout);
  }
  for (int step = 0; step < 100; ++step) integ.step(moved), integ.step(still);
  for (std::size_t k = 0; k < kN; ++k) {
    const ik::FragmentState got = moved.get(k), want = still.get(k);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(got.position[a], want.position[a]) << k << " " << a;
      EXPECT_EQ(got.velocity[a], want.velocity[a]) << k << " " << a;
    }
  }
}

// A lane leaving its cell is sent to the neighbour its entry names (kNeighbours, kInterior), with
// no mesh data read: the entry must be the mesh's adjacency, for every cell of a mixed mesh, the
// hull cells included. (A wrong neighbour would not change an answer, the walk going on from
// there, only the hops: this checks the entry itself.)
TEST(LaneCache, AnEntryHoldsItsCellsNeighbours) {
  const auto mesh = mixedMesh(BlockMix::Mixed, 0.1, false);
  const UnstructuredMesh& m = *mesh;
  std::vector<double> block(4 * lc::columns(3));
  int interior = 0, hull = 0;
  for (std::int32_t c = 0; c < m.cellCount(); ++c) {
    const int kind = md::laneCacheKind(m.cellType(c));
    ASSERT_GE(kind, 0);
    EXPECT_EQ(md::cellTypeOfKind(kind), m.cellType(c));
    const int l = c % 4;
    md::fillLaneCache(m, 1, c, kind, 3, block.data(), l);
    bool on_hull = false;
    for (int f = 0; f < m.faceCount(c); ++f) {
      EXPECT_EQ(block[4 * (lc::kNeighbours + f) + l], double(m.neighbour(c, f))) << c << " " << f;
      on_hull = on_hull || UnstructuredMesh::isBoundary(m.neighbour(c, f));
    }
    EXPECT_EQ(block[4 * lc::kInterior + l], on_hull ? 0.0 : 1.0) << c;
    (on_hull ? hull : interior) += 1;
  }
  EXPECT_GT(interior, 100);
  EXPECT_GT(hull, 100);
}

}  // namespace
}  // namespace icetraj::mesh
