// MeshFlowField: batch sampling, flags, hints, density, the outside policies, and the kernel's
// integrator running in a mesh flowfield (mesh/mesh_flow.hpp).
#include "mesh/mesh_flow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "kernel/integrator.hpp"
#include "mesh/block_mesh.hpp"

namespace icetraj::mesh {
namespace {

namespace ik = icetraj::kernel;

const double kA[3] = {30.0, -2.0, 0.5};
const double kG[3][3] = {{3, -7, 1}, {2, 1, -4}, {-5, 9, 2}};

/// A jittered 6^3 block mesh carrying the linear velocity kA + kG x.
RawMesh linearFlowBlock() {
  BlockSpec s;
  s.nx = s.ny = s.nz = 6;
  s.jitter = 0.15;
  RawMesh raw = blockMesh(s);
  addLinearField(raw, "U", 3, kA, kG, false);
  return raw;
}

/// linearFlowBlock() with a linear density too.
UnstructuredMesh flowMesh() {
  RawMesh raw = linearFlowBlock();
  const double r0[1] = {1.1};
  const double rg[1][3] = {{0.1, -0.05, 0.02}};
  addLinearField(raw, "rho", 1, r0, rg, false);
  MeshOptions o;
  o.density = "rho";
  return buildMesh(raw, o);
}

Vec3 exactU(const Vec3& p) {
  Vec3 u;
  for (int a = 0; a < 3; ++a) u[a] = kA[a] + kG[a][0] * p[0] + kG[a][1] * p[1] + kG[a][2] * p[2];
  return u;
}

struct Batch {
  std::vector<double> x, y, z, u, v, w, rho;
  std::vector<std::uint8_t> active, flag;
  std::vector<std::int32_t> cell;
  explicit Batch(const std::vector<Vec3>& p)
      : u(p.size(), -99),
        v(p.size(), -99),
        w(p.size(), -99),
        rho(p.size(), -99),
        active(p.size(), 1),
        flag(p.size(), 77),
        cell(p.size(), -1) {
    for (const Vec3& q : p) x.push_back(q[0]), y.push_back(q[1]), z.push_back(q[2]);
  }
  ik::FlowQuery query() {
    ik::FlowQuery q;
    q.n = x.size();
    q.x = x.data(), q.y = y.data(), q.z = z.data();
    q.active = active.data();
    q.u = u.data(), q.v = v.data(), q.w = w.data(), q.rho = rho.data();
    q.cell = cell.data();
    q.flag = flag.data();
    return q;
  }
};

TEST(MeshFlow, SmallBatchGivesTheRightFlags) {
  const MeshFlowField flow(flowMesh());
  ASSERT_TRUE(flow.hasDensity());
  EXPECT_FALSE(flow.isUniform());
  const std::vector<Vec3> pts = {
      {0.31, 0.42, 0.53},  // 0 inside, cold
      {0.77, 0.12, 0.05},  // 1 inside, with a hint (set below)
      {0.5, 0.5, -0.03},   // 2 below the wall, hint above it -> wall
      {1.05, 0.5, 0.5},    // 3 beyond the far field, hint inside -> outside
      {0.2, 0.2, 0.2},     // 4 inactive
      {0.5, 0.6, -0.2},    // 5 below the wall, cold -> wall (nearest cell, then the walk)
      {3, 3, 3},           // 6 far away, cold -> outside
      {0.0, 0.0, 0.0},     // 7 a corner node of the mesh
  };
  Batch b(pts);
  b.cell[1] = flow.locator().locate({0.7, 0.1, 0.1});
  b.cell[2] = flow.locator().locate({0.5, 0.5, 0.03});
  b.cell[3] = flow.locator().locate({0.95, 0.5, 0.5});
  b.active[4] = 0;
  flow.sample(b.query());
  const std::uint8_t want[8] = {ik::kFlowOk, ik::kFlowOk,   ik::kFlowWall,    ik::kFlowOutside,
                                77,          ik::kFlowWall, ik::kFlowOutside, ik::kFlowOk};
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(int(b.flag[i]), int(want[i])) << "lane " << i;
  for (std::size_t i : {0u, 1u, 7u}) {
    const Vec3 e = exactU(pts[i]);
    EXPECT_NEAR(b.u[i], e[0], 1e-12) << i;
    EXPECT_NEAR(b.v[i], e[1], 1e-12) << i;
    EXPECT_NEAR(b.w[i], e[2], 1e-12) << i;
    EXPECT_NEAR(b.rho[i], 1.1 + 0.1 * pts[i][0] - 0.05 * pts[i][1] + 0.02 * pts[i][2], 1e-12) << i;
    ASSERT_GE(b.cell[i], 0);
    EXPECT_EQ(int(flow.locator().testCell(b.cell[i], pts[i]).status), int(LocateStatus::Inside));
  }
  // inactive lane untouched; outside lanes keep a hull cell as the next hint
  EXPECT_EQ(b.u[4], -99);
  EXPECT_EQ(b.cell[4], -1);
  EXPECT_GE(b.cell[2], 0);
  EXPECT_GE(b.cell[3], 0);
  EXPECT_EQ(flow.mesh().boundaryName(flow.boundaryAt(pts[2], b.cell[2])), "wall");
  EXPECT_EQ(flow.mesh().boundaryName(flow.boundaryAt(pts[3], b.cell[3])), "farfield");
  EXPECT_EQ(flow.boundaryAt(pts[0]), -1);
  // resampling with the written hints gives the same answers
  std::vector<double> u1 = b.u;
  flow.sample(b.query());
  EXPECT_EQ(u1, b.u);
}

TEST(MeshFlow, ABatchGivesEachLaneWhatItGetsAlone) {
  const MeshFlowField flow(flowMesh());
  std::vector<Vec3> pts;
  for (int i = 0; i < 300; ++i)
    pts.push_back({-0.05 + 1.1 * std::fmod(0.37 * i, 1.0), -0.05 + 1.1 * std::fmod(0.61 * i, 1.0),
                   -0.05 + 1.1 * std::fmod(0.83 * i, 1.0)});
  Batch b(pts);
  for (std::size_t i = 0; i < pts.size(); ++i)
    b.cell[i] = flow.locator().locate({pts[i][0] + 0.01, pts[i][1] - 0.01, pts[i][2] + 0.01});
  const std::vector<std::int32_t> hints = b.cell;
  flow.sample(b.query());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::uint8_t flag;
    std::int32_t cell;
    const Vec3 v = flow.velocityAt(pts[i], hints[i], &flag, &cell);
    EXPECT_EQ(v[0], b.u[i]) << i;
    EXPECT_EQ(v[1], b.v[i]) << i;
    EXPECT_EQ(v[2], b.w[i]) << i;
    EXPECT_EQ(flag, b.flag[i]) << i;
    EXPECT_EQ(cell, b.cell[i]) << i;
  }
}

// sampleScattered: every point as sample() gives it alone with no hint, bit for bit, in whatever
// (Morton) order and on whichever thread it was located; inactive lanes untouched, hints ignored.
TEST(MeshFlow, ScatteredPointsGetWhatEachGetsAloneWithoutAHint) {
  for (const bool freestream : {false, true}) {
    MeshFlowOptions o;
    if (freestream) o.outside = OutsidePolicy::Freestream, o.freestream = {65.2, 0, -1};
    const MeshFlowField flow(flowMesh(), o);
    std::vector<Vec3> pts;
    for (int i = 0; i < 3000; ++i)
      pts.push_back({-0.05 + 1.1 * std::fmod(0.37 * i, 1.0), -0.05 + 1.1 * std::fmod(0.61 * i, 1.0),
                     -0.05 + 1.1 * std::fmod(0.83 * i, 1.0)});
    Batch b(pts);
    for (std::size_t i = 0; i < pts.size(); ++i) b.active[i] = i % 13 != 4, b.cell[i] = 5;  // (hints: ignored)
    flow.sampleScattered(b.query());
    int counts[4] = {};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!b.active[i]) {
        EXPECT_EQ(b.u[i], -99.0) << i;
        EXPECT_EQ(b.flag[i], 77) << i;
        EXPECT_EQ(b.cell[i], 5) << i;
        continue;
      }
      std::int32_t cell = -1;
      const ik::PointSample r = ik::samplePoint(flow, pts[i], &cell);
      EXPECT_EQ(r.velocity[0], b.u[i]) << i;
      EXPECT_EQ(r.velocity[1], b.v[i]) << i;
      EXPECT_EQ(r.velocity[2], b.w[i]) << i;
      EXPECT_EQ(r.rho, b.rho[i]) << i;
      ASSERT_EQ(r.flag, b.flag[i]) << i;
      EXPECT_EQ(cell, b.cell[i]) << i;
      ++counts[std::min<int>(b.flag[i], 3)];
    }
    EXPECT_GT(counts[ik::kFlowOk], 2000);  // mostly inside; some behind the wall (and, without the
    EXPECT_GT(counts[ik::kFlowWall], 10);  // freestream policy, outside)
    if (!freestream) {
      EXPECT_GT(counts[ik::kFlowOutside], 10);
    }
  }
}

// sampleScattered with what a query may leave out (no active, flag or cell arrays), a mesh with no
// density (q.rho then untouched), a NaN point, and a 2D mesh.
TEST(MeshFlow, ScatteredPointsWithOptionalArraysLeftOutAndIn2D) {
  RawMesh raw3 = linearFlowBlock();
  RawMesh raw2 = planarMesh(20, 10, {0, 0, 0}, {2, 1, 0}, 0.2, 3);
  addLinearField(raw2, "U", 3, kA, kG, false);
  for (const RawMesh* raw : {&raw3, &raw2}) {
    const MeshFlowField flow(buildMesh(*raw));
    ASSERT_FALSE(flow.hasDensity());
    std::vector<Vec3> pts;
    for (int i = 0; i < 1000; ++i)
      pts.push_back({-0.05 + 2.1 * std::fmod(0.37 * i, 1.0), -0.05 + 1.1 * std::fmod(0.61 * i, 1.0),
                     -0.05 + 1.1 * std::fmod(0.83 * i, 1.0)});
    pts[7] = {std::nan(""), 0.5, 0.5};
    Batch b(pts);
    ik::FlowQuery q = b.query();
    q.active = nullptr, q.flag = nullptr, q.cell = nullptr;
    flow.sampleScattered(q);
    int inside = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_EQ(b.rho[i], -99.0) << i;  // no density: not written
      std::uint8_t flag;
      const Vec3 v = flow.velocityAt(pts[i], -1, &flag);
      EXPECT_EQ(v[0], b.u[i]) << i;
      EXPECT_EQ(v[1], b.v[i]) << i;
      EXPECT_EQ(v[2], b.w[i]) << i;
      inside += flag == ik::kFlowOk;
      if (flag == ik::kFlowOk) {
        EXPECT_NEAR(b.u[i], exactU(pts[i])[0] - (raw == &raw2 ? kG[0][2] * pts[i][2] : 0), 1e-9) << i;
      }
    }
    EXPECT_GT(inside, 300);
    EXPECT_EQ(b.u[7], 0.0);  // the NaN point: outside (velocity 0)
  }
}

TEST(MeshFlow, FreestreamPolicyOutsideButWallsStillImpact) {
  MeshFlowOptions o;
  o.outside = OutsidePolicy::Freestream;
  o.freestream = {65.2, 0, -1};
  const MeshFlowField flow(flowMesh(), o);
  std::uint8_t flag = 99;
  Vec3 v = flow.velocityAt({1.5, 0.5, 0.5}, -1, &flag);
  EXPECT_EQ(int(flag), int(ik::kFlowOk));
  EXPECT_EQ(v[0], 65.2);
  EXPECT_EQ(v[2], -1.0);
  v = flow.velocityAt({0.5, 0.5, -0.5}, -1, &flag);
  EXPECT_EQ(int(flag), int(ik::kFlowWall));
  // the freestream density: the mean over the far-field nodes
  EXPECT_GT(flow.freestreamDensity(), 1.0);
  EXPECT_LT(flow.freestreamDensity(), 1.25);
  const Vec3 p{0.123, 0.456, 0.789};
  std::int32_t cell = -1;
  v = flow.velocityAt(p, -1, &flag, &cell);
  EXPECT_EQ(int(flag), int(ik::kFlowOk));
  EXPECT_GE(cell, 0);
  EXPECT_NEAR(v[1], exactU(p)[1], 1e-12);
}

TEST(MeshFlow, PlanarMesh) {
  RawMesh raw = planarMesh(20, 10, {0, 0, 0}, {2, 1, 0}, 0.2, 3);
  addLinearField(raw, "U", 3, kA, kG, false);
  const MeshFlowField flow(buildMesh(raw));
  EXPECT_FALSE(flow.hasDensity());
  std::uint8_t flag;
  const Vec3 v = flow.velocityAt({1.3, 0.4, 5.0}, -1, &flag);  // z ignored in 2D
  EXPECT_EQ(int(flag), int(ik::kFlowOk));
  EXPECT_NEAR(v[0], kA[0] + kG[0][0] * 1.3 + kG[0][1] * 0.4, 1e-12);
  flow.velocityAt({1.3, -0.1, 0}, -1, &flag);
  EXPECT_EQ(int(flag), int(ik::kFlowWall));
  flow.velocityAt({1.3, 1.1, 0}, -1, &flag);
  EXPECT_EQ(int(flag), int(ik::kFlowOutside));
}

/// The integrator in a mesh flowfield: a uniform field on the mesh flies exactly as UniformFlow,
/// and a falling fragment impacts the wall.
TEST(MeshFlow, IntegratorInAMeshFlowfield) {
  BlockSpec s;
  s.nx = s.ny = s.nz = 5;
  s.jitter = 0.15;
  s.upper = {2, 2, 2};
  RawMesh raw = blockMesh(s);
  const double a[3] = {3.0, 0.5, 0.0};
  const double g[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  addLinearField(raw, "U", 3, a, g, false);
  const MeshFlowField mesh_flow(buildMesh(raw));
  const ik::UniformFlow uniform({3.0, 0.5, 0.0});
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::FlatPlate6Dof;
  cfg.dt = 1e-3;
  cfg.t_max = 0.2;
  cfg.gravity = {0, 0, -9.80665};
  const ik::Integrator im(cfg, mesh_flow), iu(cfg, uniform);
  const std::size_t n = 20;
  ik::ParticleBatch bm(ik::Model::Dof6, n), bu(ik::Model::Dof6, n);
  ik::FragmentParams p;
  p.mass = 0.01;
  p.area = 0.01;
  p.chord = 0.1;
  p.inertia = {{{1e-5, 0, 0}, {0, 1e-5, 0}, {0, 0, 2e-5}}};
  for (std::size_t i = 0; i < n; ++i) {
    ik::FragmentState st;
    st.position = {0.3 + 0.05 * double(i), 1.0, 1.5};
    st.velocity = {0, 0, 0};
    const double h = 0.1 * double(i);
    st.q = {std::cos(h), std::sin(h), 0, 0};
    bm.set(i, st, p);
    bu.set(i, st, p);
  }
  im.run(bm);
  iu.run(bu);
  for (std::size_t i = 0; i < n; ++i) {
    const ik::FragmentState a1 = bm.get(i), b1 = bu.get(i);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a1.position[k], b1.position[k], 1e-9) << "lane " << i;
    EXPECT_EQ(int(bm.status(i)), int(bu.status(i)));
  }
  // dropped from 0.1 m above the wall: impact on the wall near z = 0
  cfg.t_max = 2;
  const ik::Integrator drop(cfg, mesh_flow);
  ik::ParticleBatch bd(ik::Model::Dof6, 1);
  ik::FragmentState st;
  st.position = {1.0, 1.0, 0.1};
  bd.set(0, st, p);
  drop.run(bd);
  EXPECT_EQ(int(bd.status(0)), int(ik::Status::Impact));
  EXPECT_NEAR(bd.event(0).state.position[2], 0.0, 1e-6);
  const int b = mesh_flow.boundaryAt(bd.event(0).state.position, bd.cell()[0]);
  ASSERT_GE(b, 0);
  EXPECT_EQ(mesh_flow.mesh().boundaryName(b), "wall");
  // thrown upward out of the far field: left_domain
  ik::ParticleBatch bo(ik::Model::Dof6, 1);
  st.position = {1.0, 1.0, 1.9};
  st.velocity = {0, 0, 10};
  bo.set(0, st, p);
  drop.run(bo);
  EXPECT_EQ(int(bo.status(0)), int(ik::Status::LeftDomain));
  EXPECT_NEAR(bo.event(0).state.position[2], 2.0, 1e-6);
}

}  // namespace
}  // namespace icetraj::mesh

namespace icetraj::mesh {
namespace {

// The face an impact lands on (wall-impact tallies): for points just behind the wall z = 0 and
// points on it, the hull face found is on the wall, lies in z = 0 and contains the point's (x, y).
TEST(MeshFlow, HullFaceAtFindsTheFaceUnderThePoint) {
  BlockSpec s;
  s.nx = s.ny = s.nz = 5;
  s.mix = BlockMix::Mixed;
  RawMesh raw = blockMesh(s);
  MeshOptions geometry_only;
  geometry_only.velocity.clear();
  const MeshFlowField f(buildMesh(raw, geometry_only));
  const UnstructuredMesh& m = f.mesh();
  const int wall = m.findBoundary("wall");
  ASSERT_GE(wall, 0);
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 200; ++i) {
    const double x = 0.02 + 0.96 * uniform(), y = 0.02 + 0.96 * uniform();
    for (double z : {-1e-3, 0.0}) {
      const MeshFlowField::HullFace h = f.hullFaceAt({x, y, z});
      ASSERT_EQ(h.boundary, wall) << x << " " << y << " " << z;
      ASSERT_GE(h.cell, 0);
      ASSERT_EQ(m.neighbour(h.cell, h.face), -1 - wall);
      std::int32_t nodes[4];
      const int k = m.faceNodes(h.cell, h.face, nodes);
      double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
      for (int j = 0; j < k; ++j) {
        EXPECT_NEAR(m.node(nodes[j])[2], 0.0, 1e-12);
        for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], m.node(nodes[j])[a]), hi[a] = std::max(hi[a], m.node(nodes[j])[a]);
      }
      // The block's faces are axis-aligned squares or triangles of them: the point is in the box.
      EXPECT_TRUE(x >= lo[0] - 1e-12 && x <= hi[0] + 1e-12 && y >= lo[1] - 1e-12 && y <= hi[1] + 1e-12)
          << x << " " << y << " face box " << lo[0] << ".." << hi[0] << ", " << lo[1] << ".." << hi[1];
    }
  }
  // Inside, away from the hull: no face.
  EXPECT_EQ(f.hullFaceAt({0.5, 0.5, 0.5}).boundary, -1);
}

}  // namespace
}  // namespace icetraj::mesh
