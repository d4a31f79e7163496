// A new solution on the same mesh (MeshFlowField::setNodeVelocity / setNodeDensity): in place, in
// the RawMesh's node order, the locator kept, and batches stepped before follow the new air
// (mesh/mesh_flow.hpp). Also sampleScattered's inside output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "kernel/integrator.hpp"
#include "mesh/block_mesh.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::mesh {
namespace {

namespace ik = icetraj::kernel;

const double kA[3] = {30.0, -2.0, 0.5};
const double kG[3][3] = {{3, -7, 1}, {2, 1, -4}, {-5, 9, 2}};
const double kB[3] = {-12.0, 4.0, 1.5};
const double kH[3][3] = {{-1, 2, 0.5}, {0.3, -2, 1}, {4, 0, -1}};

RawMesh jitteredBlock() {
  BlockSpec s;
  s.nx = s.ny = s.nz = 5;
  s.jitter = 0.15;
  RawMesh raw = blockMesh(s);
  addLinearField(raw, "U", 3, kA, kG, false);
  return raw;
}

/// a + G x at every node of raw, interleaved, in the RawMesh's node order.
std::vector<double> linearAtNodes(const RawMesh& raw, const double* a, const double (*G)[3]) {
  std::vector<double> u(raw.points.size());
  for (std::size_t n = 0; n < raw.points.size() / 3; ++n)
    for (int c = 0; c < 3; ++c)
      u[3 * n + c] = a[c] + G[c][0] * raw.points[3 * n] + G[c][1] * raw.points[3 * n + 1] + G[c][2] * raw.points[3 * n + 2];
  return u;
}

TEST(NewSolution, TheVelocityIsReplacedInTheFilesNodeOrder) {
  const RawMesh raw = jitteredBlock();
  MeshFlowField flow(buildMesh(raw));  // (reordered: mesh nodes are not the RawMesh's)
  const CellLocator* locator = &flow.locator();
  const std::uint64_t id = flow.id();
  const std::vector<double> u = linearAtNodes(raw, kB, kH);
  flow.setNodeVelocity(u.data(), u.size());
  EXPECT_EQ(&flow.locator(), locator);
  EXPECT_NE(flow.id(), id);
  for (const Vec3 p : {Vec3{0.3, 0.4, 0.5}, Vec3{0.71, 0.12, 0.93}, Vec3{0.05, 0.95, 0.5}}) {
    std::uint8_t flag = 9;
    const Vec3 v = flow.velocityAt(p, -1, &flag);
    ASSERT_EQ(flag, ik::kFlowOk);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[c], kB[c] + kH[c][0] * p[0] + kH[c][1] * p[1] + kH[c][2] * p[2], 1e-10);
  }
}

TEST(NewSolution, ADensityCanBeAddedAndReplaced) {
  const RawMesh raw = jitteredBlock();
  MeshFlowField flow(buildMesh(raw));
  ASSERT_FALSE(flow.hasDensity());
  std::vector<double> rho(raw.points.size() / 3, 0.9);
  flow.setNodeDensity(rho.data(), rho.size());
  EXPECT_TRUE(flow.hasDensity());
  EXPECT_NEAR(ik::samplePoint(flow, {0.5, 0.5, 0.5}).rho, 0.9, 1e-14);
  EXPECT_NEAR(flow.freestreamDensity(), 0.9, 1e-14);
  for (double& r : rho) r = 1.3;
  flow.setNodeDensity(rho.data(), rho.size());
  EXPECT_NEAR(ik::samplePoint(flow, {0.5, 0.5, 0.5}).rho, 1.3, 1e-14);
}

TEST(NewSolution, BadArraysAreRefusedByIndexAndChangeNothing) {
  const RawMesh raw = jitteredBlock();
  MeshFlowField flow(buildMesh(raw));
  const Vec3 before = flow.velocityAt({0.5, 0.5, 0.5});
  std::vector<double> u = linearAtNodes(raw, kB, kH);
  try {
    flow.setNodeVelocity(u.data(), u.size() - 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("u: " + std::to_string(u.size() - 1) + " values for"), std::string::npos)
        << e.what();
  }
  u[3 * 17 + 1] = std::nan("");
  try {
    flow.setNodeVelocity(u.data(), u.size());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("u[52] = nan (node 17): not finite"), std::string::npos) << e.what();
  }
  std::vector<double> rho(raw.points.size() / 3, 1.0);
  rho[3] = -1;
  EXPECT_THROW(flow.setNodeDensity(rho.data(), rho.size()), InputError);
  EXPECT_FALSE(flow.hasDensity());
  EXPECT_EQ(flow.velocityAt({0.5, 0.5, 0.5}), before);
}

TEST(NewSolution, AFieldSharingItsMeshCannotChangeIt) {
  auto mesh = std::make_shared<const UnstructuredMesh>(buildMesh(jitteredBlock()));
  MeshFlowField flow(mesh);
  std::vector<double> u(3 * std::size_t(mesh->nodeCount()), 1.0);
  EXPECT_THROW(flow.setNodeVelocity(u.data(), u.size()), Error);
}

/// A batch stepped before the new solution follows the new air: the lane cache it filled holds the
/// old velocity of its cells, and must not be read again. It then flies exactly as a copy of it in
/// a field made with the new velocity from the start.
TEST(NewSolution, ABatchSteppedBeforeFollowsTheNewAir) {
  const RawMesh raw = jitteredBlock();
  MeshFlowField flow(buildMesh(raw));
  RawMesh raw_b = raw;
  raw_b.point_data.clear();
  addLinearField(raw_b, "U", 3, kB, kH, false);
  const MeshFlowField fresh(buildMesh(raw_b));
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::SphereDrag;
  cfg.gravity = {0, 0, 0};
  cfg.dt = 1e-4;
  ik::ParticleBatch b(ik::Model::Dof6, 12);
  for (std::size_t i = 0; i < b.size(); ++i) {
    ik::FragmentState s;
    s.position = {0.2 + 0.05 * double(i), 0.3, 0.6};
    ik::FragmentParams p;
    p.mass = 1e-3;
    p.area = 1e-3;
    b.set(i, s, p);
  }
  {
    const ik::Integrator in_old(cfg, flow);
    in_old.advance(b, 0.002);
  }
  ik::ParticleBatch copy = b;  // (its lane cache too)
  const std::vector<double> u = linearAtNodes(raw, kB, kH);
  flow.setNodeVelocity(u.data(), u.size());
  const ik::Integrator in_new(cfg, flow), in_fresh(cfg, fresh);
  in_new.advance(b, 0.004);
  in_fresh.advance(copy, 0.004);
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int c = 0; c < ik::col::kCount; ++c) {
      const double x = b.state(c)[i], y = copy.state(c)[i];
      EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << "lane " << i << " column " << c << ": " << x << " vs " << y;
    }
}

TEST(NewSolution, ScatteredSamplingSaysWhichPointsACellHolds) {
  MeshFlowOptions o;
  o.outside = OutsidePolicy::Freestream;
  o.freestream = {50, 0, 0};
  const MeshFlowField flow(buildMesh(jitteredBlock()), o);
  std::vector<double> x = {0.5, 1.5, 0.2, -3}, y = {0.5, 0.5, 0.2, 0.5}, z = {0.5, 0.5, 0.7, 0.5};
  std::vector<double> u(4), v(4), w(4);
  std::vector<std::uint8_t> flag(4), inside(4, 7);
  ik::FlowQuery q;
  q.n = 4;
  q.x = x.data(), q.y = y.data(), q.z = z.data();
  q.u = u.data(), q.v = v.data(), q.w = w.data();
  q.flag = flag.data();
  flow.sampleScattered(q, inside.data());
  EXPECT_EQ(inside, (std::vector<std::uint8_t>{1, 0, 1, 0}));
  EXPECT_EQ(flag, (std::vector<std::uint8_t>(4, ik::kFlowOk)));  // (the flag alone does not say)
  EXPECT_EQ(u[1], 50.0);
}

}  // namespace
}  // namespace icetraj::mesh
