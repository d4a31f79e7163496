// Closed triangle surfaces as walls (mesh/surface_walls.hpp): the ray-parity inside test against
// exact answers for a cube and a tessellated sphere, including points on the faces' planes and
// on grid lines through the edges (the degenerate directions of a structured surface).
#include "mesh/surface_walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "kernel/flowfield.hpp"

namespace icetraj::mesh {
namespace {

using kernel::TriangleSurface;

/// The unit cube [0, 1]^3, outward triangles.
TriangleSurface cube() {
  TriangleSurface s;
  for (int i = 0; i < 8; ++i) s.vertices.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    s.triangles.push_back({f[0], f[1], f[2]});
    s.triangles.push_back({f[0], f[2], f[3]});
  }
  return s;
}

/// An icosphere of radius r (4 subdivisions: 5120 triangles) and its inscribed radius.
TriangleSurface icosphere(double r, double* inscribed) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleSurface s;
  s.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto unit = [&](kernel::Vec3 v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return kernel::Vec3{r * v[0] / n, r * v[1] / n, r * v[2] / n};
  };
  for (auto& v : s.vertices) v = unit(v);
  for (int level = 0; level < 4; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto& p = s.vertices[a];
      const auto& q = s.vertices[b];
      s.vertices.push_back(unit({p[0] + q[0], p[1] + q[1], p[2] + q[2]}));
      return mid[key] = int(s.vertices.size()) - 1;
    };
    std::vector<std::array<std::int32_t, 3>> next;
    for (const auto& f : s.triangles) {
      const int a = middle(f[0], f[1]), b = middle(f[1], f[2]), c = middle(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    s.triangles = std::move(next);
  }
  double rin = r;
  for (const auto& f : s.triangles) {
    const auto& a = s.vertices[f[0]];
    const auto& b = s.vertices[f[1]];
    const auto& c = s.vertices[f[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    rin = std::min(rin, std::fabs(n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len);
  }
  *inscribed = rin;
  return s;
}

TEST(SurfaceWalls, CubeInsideOutsideIncludingItsFacePlanesAndEdgeLines) {
  const SurfaceWalls w(cube(), "cube");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    double p[3] = {U(rng), U(rng), U(rng)};
    // A third of the points on a face plane's extension or on a line through an edge, off the cube.
    if (i % 3 == 1) p[i % 2] = (i / 3) % 2;
    if (i % 3 == 2) p[0] = (i / 3) % 2, p[1] = (i / 7) % 2;
    bool in_box = true, interior = true;
    for (double x : p) in_box = in_box && x >= 0 && x <= 1, interior = interior && x > 1e-12 && x < 1 - 1e-12;
    if (in_box && !interior) continue;  // on the surface itself: either answer is right
    EXPECT_EQ(w.inside(p), interior) << p[0] << " " << p[1] << " " << p[2];
    ++checked;
  }
  EXPECT_GT(checked, 15000);
}

TEST(SurfaceWalls, SphereInsideTheInscribedAndOutsideTheCircumscribedSphere) {
  double rin = 0;
  const SurfaceWalls w(icosphere(0.7, &rin), "sphere");
  EXPECT_EQ(w.triangleCount(), 5120u);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int in = 0, out = 0;
  for (int i = 0; i < 40000; ++i) {
    const double p[3] = {U(rng), U(rng), U(rng)};
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (r < rin * (1 - 1e-9)) {
      EXPECT_TRUE(w.inside(p)) << r;
      ++in;
    } else if (r > 0.7 * (1 + 1e-9)) {
      EXPECT_FALSE(w.inside(p)) << r;
      ++out;
    }
  }
  EXPECT_GT(in, 4000);
  EXPECT_GT(out, 20000);
}

TEST(WalledFlowField, FlagsPointsInsideTheWallsAndKeepsTheAirElsewhere) {
  const WalledFlowField f(std::make_unique<kernel::UniformFlow>(kernel::Vec3{3, 0, 0}),
                          std::make_shared<const SurfaceWalls>(cube(), "cube"));
  const kernel::PointSample a = kernel::samplePoint(f, {0.5, 0.5, 0.5});
  EXPECT_EQ(a.flag, kernel::kFlowWall);
  EXPECT_EQ(a.velocity[0], 0.0);
  const kernel::PointSample b = kernel::samplePoint(f, {1.5, 0.5, 0.5});
  EXPECT_EQ(b.flag, kernel::kFlowOk);
  EXPECT_EQ(b.velocity[0], 3.0);
  EXPECT_FALSE(f.isUniform());
}

}  // namespace
}  // namespace icetraj::mesh
