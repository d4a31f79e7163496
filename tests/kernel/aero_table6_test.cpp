// AeroTable6 and its Delaunay triangulation: linear reproduction, the empty-circumcircle
// property (random and cocircular points), the symmetry folding, and the table of the
// six-component plate model against the model itself.
#include "kernel/aero_table6.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "kernel/flat_plate.hpp"

namespace icetraj::kernel {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * kPi;
using Values = AeroTable6::Values;

double rad(double deg) { return deg / 180.0 * kPi; }

// sin and cos in degrees, exact at multiples of 90 deg.
double sind(double d) {
  const double r = std::remainder(d, 360.0);
  if (r == 0.0 || r == 180.0 || r == -180.0) return 0.0;
  if (r == 90.0) return 1.0;
  if (r == -90.0) return -1.0;
  return std::sin(rad(d));
}
double cosd(double d) { return sind(d + 90.0); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// A linear function of (alpha, beta) per coefficient.
Values linearValues(double a, double b) {
  Values v;
  for (std::size_t k = 0; k < 6; ++k)
    v[k] = 0.3 * double(k) - 1.0 + (0.7 + 0.1 * double(k)) * a - (0.2 * double(k) - 0.5) * b;
  return v;
}

struct Points {
  std::vector<double> a, b;
  std::vector<Values> v;
  void add(double x, double y, const Values& val) {
    a.push_back(x);
    b.push_back(y);
    v.push_back(val);
  }
};

/// Regular grid over [a0, a1] x [b0, b1] (degrees), values from f(alpha_rad, beta_rad).
Points grid(double a0, double a1, double da, double b0, double b1, double db,
            const std::function<Values(double, double)>& f) {
  Points p;
  const int na = int(std::lround((a1 - a0) / da)), nb = int(std::lround((b1 - b0) / db));
  for (int j = 0; j <= nb; ++j)
    for (int i = 0; i <= na; ++i) {
      const double a = rad(i == na ? a1 : a0 + i * da), b = rad(j == nb ? b1 : b0 + j * db);
      p.add(a, b, f(a, b));
    }
  return p;
}

double triArea(const std::vector<double>& x, const std::vector<double>& y, const std::array<int, 3>& t) {
  const auto i = std::size_t(t[0]), j = std::size_t(t[1]), k = std::size_t(t[2]);
  return 0.5 * ((x[j] - x[i]) * (y[k] - y[i]) - (y[j] - y[i]) * (x[k] - x[i]));
}

/// Every triangle counter-clockwise and no point strictly inside any circumcircle (exact tests).
void expectDelaunay(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<std::array<int, 3>>& tris) {
  int bad_orient = 0, bad_circle = 0;
  for (const auto& t : tris) {
    const double pa[2] = {x[std::size_t(t[0])], y[std::size_t(t[0])]};
    const double pb[2] = {x[std::size_t(t[1])], y[std::size_t(t[1])]};
    const double pc[2] = {x[std::size_t(t[2])], y[std::size_t(t[2])]};
    if (!(orient2dExact(pa, pb, pc) > 0.0)) ++bad_orient;
    for (std::size_t p = 0; p < x.size(); ++p) {
      if (int(p) == t[0] || int(p) == t[1] || int(p) == t[2]) continue;
      const double pd[2] = {x[p], y[p]};
      if (inCircleExact(pa, pb, pc, pd) > 0.0) ++bad_circle;
    }
  }
  EXPECT_EQ(bad_orient, 0);
  EXPECT_EQ(bad_circle, 0);
}

/// Convex hull area (monotone chain).
double hullArea(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  std::vector<std::array<double, 2>> h(2 * p.size());
  const auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  double a = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& u = h[i];
    const auto& v = h[(i + 1) % h.size()];
    a += u[0] * v[1] - u[1] * v[0];
  }
  return 0.5 * a;
}

TEST(Delaunay, EmptyCircumcirclesOnRandomPoints) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x, y;
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i < 400; ++i) {
    x.push_back(u(rng));
    y.push_back(u(rng));
    p.push_back({x.back(), y.back()});
  }
  const auto tris = delaunayTriangulation(x, y);
  expectDelaunay(x, y, tris);
  double area = 0;
  for (const auto& t : tris) area += triArea(x, y, t);
  EXPECT_NEAR(area, hullArea(p), 1e-12);
}

TEST(Delaunay, CocircularGridCoversTheSquare) {
  // Fig 3.44's pattern: a regular grid, every cell's four corners cocircular. In degrees the
  // coordinates are integers, so the degeneracy is exact.
  std::vector<double> x, y;
  for (int j = 0; j <= 9; ++j)
    for (int i = 0; i <= 9; ++i) {
      x.push_back(10.0 * i);
      y.push_back(10.0 * j);
    }
  const auto tris = delaunayTriangulation(x, y);
  EXPECT_EQ(tris.size(), 2u * 9u * 9u);
  double area = 0;
  for (const auto& t : tris) {
    const double a = triArea(x, y, t);
    EXPECT_EQ(a, 50.0);  // every triangle is half a cell
    area += a;
  }
  EXPECT_EQ(area, 90.0 * 90.0);
  expectDelaunay(x, y, tris);
  // Positive areas summing to the square's: the triangles tile it without overlap. Spot-check
  // that random points fall in exactly one triangle.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 90.0);
  for (int s = 0; s < 2000; ++s) {
    const double q[2] = {u(rng), u(rng)};
    int inside = 0;
    for (const auto& t : tris) {
      const double pa[2] = {x[std::size_t(t[0])], y[std::size_t(t[0])]};
      const double pb[2] = {x[std::size_t(t[1])], y[std::size_t(t[1])]};
      const double pc[2] = {x[std::size_t(t[2])], y[std::size_t(t[2])]};
      if (orient2dExact(pa, pb, q) > 0 && orient2dExact(pb, pc, q) > 0 && orient2dExact(pc, pa, q) > 0) ++inside;
    }
    EXPECT_EQ(inside, 1);
  }
}

TEST(Delaunay, NearlyCocircularGridInRadians) {
  // The same grid in radians is cocircular only up to rounding: exact predicates keep the
  // triangulation valid. 2n - 2 - h triangles, the hull keeping its collinear points.
  const Points p = grid(0, 90, 5, 0, 90, 10, linearValues);
  const AeroTable6 t(p.a, p.b, p.v, true);
  const std::size_t n = p.a.size(), h = 2 * (18 + 9);
  EXPECT_EQ(t.triangles().size(), 2 * n - 2 - h);
  EXPECT_EQ(t.hullEdges().size(), h);
  double area = 0;
  for (const auto& tri : t.triangles()) {
    const double a = triArea(p.a, p.b, tri);
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, kHalfPi * kHalfPi, 1e-13);
  expectDelaunay(p.a, p.b, t.triangles());
}

TEST(Delaunay, PointsOnACircleAndItsCentre) {
  std::vector<double> x{0.0}, y{0.0};
  const int m = 64;
  for (int i = 0; i < m; ++i) {
    x.push_back(std::cos(2 * kPi * i / m));
    y.push_back(std::sin(2 * kPi * i / m));
  }
  const auto tris = delaunayTriangulation(x, y);
  EXPECT_EQ(tris.size(), std::size_t(2 * (m + 1) - 2 - m));
  double area = 0;
  for (const auto& t : tris) {
    EXPECT_GT(triArea(x, y, t), 0.0);
    area += triArea(x, y, t);
  }
  EXPECT_NEAR(area, 0.5 * m * std::sin(2 * kPi / m), 1e-13);
  expectDelaunay(x, y, tris);
}

TEST(Delaunay, RejectsDegenerateInput) {
  EXPECT_NE(messageOf([] { delaunayTriangulation({0, 1}, {0, 1}); }).find("at least 3"), std::string::npos);
  EXPECT_NE(messageOf([] { delaunayTriangulation({0, 1, 2, 3}, {0, 1, 2, 3}); }).find("collinear"), std::string::npos);
  EXPECT_NE(messageOf([] { delaunayTriangulation({0, 1, 0, 1}, {0, 0, 1, 0}); }).find("coincide"), std::string::npos);
}

TEST(AeroTable6, ReproducesLinearFunctionsExactly) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, kHalfPi);
  Points p;
  for (double a : {0.0, kHalfPi})
    for (double b : {0.0, kHalfPi}) p.add(a, b, linearValues(a, b));
  for (int i = 0; i < 300; ++i) {
    const double a = u(rng), b = u(rng);
    p.add(a, b, linearValues(a, b));
  }
  const AeroTable6 t(p.a, p.b, p.v, true);
  for (int s = 0; s < 5000; ++s) {
    const double a = u(rng), b = u(rng);
    const Values got = t.eval(a, b), want = linearValues(a, b);
    for (std::size_t k = 0; k < 6; ++k) ASSERT_NEAR(got[k], want[k], 1e-12) << a << " " << b;
  }
  // On the boundary and at the data points.
  for (double s : {0.0, 0.3, 1.0, kHalfPi}) {
    for (const auto& [a, b] : {std::pair{s, 0.0}, {s, kHalfPi}, {0.0, s}, {kHalfPi, s}}) {
      const Values got = t.eval(a, b), want = linearValues(a, b);
      for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], 1e-12);
    }
  }
  for (std::size_t i = 0; i < p.a.size(); ++i) {
    const Values got = t.eval(p.a[i], p.b[i]);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(got[k], p.v[i][k], 1e-12);
  }
}

TEST(AeroTable6, ReproducesLinearFunctionsOnAGrid) {
  // Fig 3.41's layout: pitch every 10 deg, yaw at 0, 30, 60, 90 deg.
  const Points p = grid(0, 90, 10, 0, 90, 30, linearValues);
  const AeroTable6 t(p.a, p.b, p.v, true);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, kHalfPi);
  for (int s = 0; s < 5000; ++s) {
    const double a = u(rng), b = u(rng);
    const Values got = t.eval(a, b), want = linearValues(a, b);
    for (std::size_t k = 0; k < 6; ++k) ASSERT_NEAR(got[k], want[k], 1e-12);
  }
}

TEST(AeroTable6, MatchesBruteForceTriangleSearch) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points p;
  for (int i = 0; i < 2000; ++i) {
    Values v;
    for (double& c : v) c = u(rng);
    p.add(2.5 * u(rng), 1.2 * u(rng), v);
  }
  const AeroTable6 t(p.a, p.b, p.v, false);
  int outside = 0;
  for (int s = 0; s < 3000; ++s) {
    const double q[2] = {2.5 * u(rng), 1.2 * u(rng)};
    bool found = false;
    for (const auto& tri : t.triangles()) {
      const auto i = std::size_t(tri[0]), j = std::size_t(tri[1]), k = std::size_t(tri[2]);
      const double d = (p.a[j] - p.a[i]) * (p.b[k] - p.b[i]) - (p.b[j] - p.b[i]) * (p.a[k] - p.a[i]);
      const double l1 = ((q[0] - p.a[i]) * (p.b[k] - p.b[i]) - (q[1] - p.b[i]) * (p.a[k] - p.a[i])) / d;
      const double l2 = ((p.a[j] - p.a[i]) * (q[1] - p.b[i]) - (p.b[j] - p.b[i]) * (q[0] - p.a[i])) / d;
      const double l0 = 1 - l1 - l2;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      found = true;
      const Values got = t.eval(q[0], q[1]);
      for (std::size_t c = 0; c < 6; ++c) ASSERT_NEAR(got[c], l0 * p.v[i][c] + l1 * p.v[j][c] + l2 * p.v[k][c], 1e-12);
      break;
    }
    if (!found) ++outside;
  }
  EXPECT_LT(outside, 100);  // a thin band between the square and the random points' hull
}

TEST(AeroTable6, ClampsOutsideTheHullToTheNearestHullPoint) {
  const Points p = grid(-40, 40, 10, -20, 20, 10, linearValues);
  const AeroTable6 t(p.a, p.b, p.v, false);
  const auto expectValue = [&](double qa, double qb, double ha, double hb) {
    const Values got = t.eval(rad(qa), rad(qb)), want = linearValues(rad(ha), rad(hb));
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << qa << " " << qb;
  };
  expectValue(60, 0, 40, 0);
  expectValue(60, 5, 40, 5);
  expectValue(-90, -3, -40, -3);
  expectValue(7, 70, 7, 20);
  expectValue(60, 30, 40, 20);
  expectValue(-170, -80, -40, -20);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(t.eval(nan, 0.0)[0]));
  EXPECT_TRUE(std::isnan(t.eval(0.0, std::numeric_limits<double>::infinity())[3]));
}

TEST(AeroTable6, AnglesFollowEqs364And365) {
  const Points p = grid(0, 90, 10, 0, 90, 10, linearValues);
  const AeroTable6 folded(p.a, p.b, p.v, true);
  const Points q = grid(-180, 180, 20, -90, 90, 15, linearValues);
  const AeroTable6 plain(q.a, q.b, q.v, false);
  double a = 0, b = 0;
  const double v1[3] = {2.0, 1.0, 0.5};  // positive octant: alpha = atan(vz / vx), beta = asin(vy / V)
  folded.angles(v1, a, b);
  EXPECT_DOUBLE_EQ(a, std::atan(0.25));
  EXPECT_DOUBLE_EQ(b, std::asin(1.0 / std::sqrt(5.25)));
  const double v2[3] = {-2.0, -1.0, -0.5};
  folded.angles(v2, a, b);
  EXPECT_DOUBLE_EQ(a, std::atan(0.25));
  EXPECT_DOUBLE_EQ(b, std::asin(1.0 / std::sqrt(5.25)));
  plain.angles(v2, a, b);
  EXPECT_DOUBLE_EQ(a, std::atan2(-0.5, -2.0));
  EXPECT_DOUBLE_EQ(b, -std::asin(1.0 / std::sqrt(5.25)));
  const double v3[3] = {-1.0, 0.0, -0.0};  // straight back: alpha = +180 deg, not -180
  plain.angles(v3, a, b);
  EXPECT_EQ(a, kPi);
  const double v0[3] = {0, 0, 0};
  double cf[3] = {1, 1, 1}, cm[3] = {1, 1, 1};
  folded.bodyCoefficients(v0, cf, cm);
  plain.bodyCoefficients(v0, cf, cm);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cf[i], 0.0);
    EXPECT_EQ(cm[i], 0.0);
  }
}

TEST(AeroTable6, UnfoldedBodyCoefficientsUseSignedAngles) {
  const Points q = grid(-180, 180, 10, -90, 90, 10, linearValues);
  const AeroTable6 t(q.a, q.b, q.v, false);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 3.0);
  for (int s = 0; s < 1000; ++s) {
    const double v[3] = {n(rng), n(rng), n(rng)};
    double cf[3], cm[3];
    t.bodyCoefficients(v, cf, cm);
    const double vm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const Values w = linearValues(std::atan2(v[2], v[0]), std::asin(v[1] / vm));
    EXPECT_NEAR(cf[0], -w[AeroTable6::kCA], 1e-12);
    EXPECT_NEAR(cf[1], w[AeroTable6::kCY], 1e-12);
    EXPECT_NEAR(cf[2], -w[AeroTable6::kCN], 1e-12);
    EXPECT_NEAR(cm[0], w[AeroTable6::kCl], 1e-12);
    EXPECT_NEAR(cm[1], w[AeroTable6::kCm], 1e-12);
    EXPECT_NEAR(cm[2], w[AeroTable6::kCn], 1e-12);
  }
}

TEST(AeroTable6, FoldingReflectsForcesAsVectorsAndMomentsAsPseudovectors) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points p = grid(0, 90, 10, 0, 90, 15, [&](double, double) {
    Values v;
    for (double& c : v) c = u(rng);
    return v;
  });
  const AeroTable6 t(p.a, p.b, p.v, true);
  for (int s = 0; s < 500; ++s) {
    const double v[3] = {u(rng), u(rng), u(rng)};
    double f0[3], m0[3];
    t.bodyCoefficients(v, f0, m0);
    for (int mask = 0; mask < 8; ++mask) {
      const double sg[3] = {mask & 1 ? -1.0 : 1.0, mask & 2 ? -1.0 : 1.0, mask & 4 ? -1.0 : 1.0};
      const double det = sg[0] * sg[1] * sg[2];
      const double w[3] = {sg[0] * v[0], sg[1] * v[1], sg[2] * v[2]};
      double f[3], m[3];
      t.bodyCoefficients(w, f, m);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(f[i], sg[i] * f0[i]);
        EXPECT_EQ(m[i], det * sg[i] * m0[i]);
      }
    }
  }
  // The reflected frame: in the positive octant F = (-CA, CY, -CN), M = (Cl, Cm, Cn).
  const double v[3] = {0.8, 0.3, 0.4};
  double f[3], m[3], a, b;
  t.bodyCoefficients(v, f, m);
  t.angles(v, a, b);
  const Values c = t.eval(a, b);
  EXPECT_EQ(f[0], -c[AeroTable6::kCA]);
  EXPECT_EQ(f[1], c[AeroTable6::kCY]);
  EXPECT_EQ(f[2], -c[AeroTable6::kCN]);
  EXPECT_EQ(m[0], c[AeroTable6::kCl]);
  EXPECT_EQ(m[1], c[AeroTable6::kCm]);
  EXPECT_EQ(m[2], c[AeroTable6::kCn]);
}

/// Table of the six-component plate model on an h x h deg grid, folded.
AeroTable6 plateTable(double h) {
  Points p;
  const int n = int(std::lround(90.0 / h));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double a = i == n ? 90.0 : i * h, b = j == n ? 90.0 : j * h;
      const double v[3] = {cosd(b) * cosd(a), sind(b), cosd(b) * sind(a)};
      double cf[3], cm[3], cl, cd, cmm;
      flat_plate::coefficients6(flat_plate::piece6(std::fabs(v[2]), std::hypot(v[0], v[1])), v, cf, cm, cl, cd, cmm);
      p.add(rad(a), rad(b), {-cf[2], -cf[0], cf[1], cm[0], cm[1], cm[2]});
    }
  return AeroTable6(p.a, p.b, p.v, true);
}

TEST(AeroTable6, PlateTableConvergesToThePlateModel) {
  // Directions in all octants, away from the 35-deg incidence jump and from broadside (where the
  // moment direction is undefined) by more than the coarsest cell's diagonal: the incidence
  // asin(cos b sin a) changes by at most 1 deg per deg of (a, b).
  std::mt19937_64 rng(10);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::array<double, 3>> dirs;
  while (dirs.size() < 3000) {
    const std::array<double, 3> v{n(rng), n(rng), n(rng)};
    const double inc = std::atan2(std::fabs(v[2]), std::hypot(v[0], v[1])) * 180.0 / kPi;
    if (std::fabs(inc - 35.0) > 15.0 && inc < 70.0) dirs.push_back(v);
  }
  const auto maxError = [&](double h) {
    const AeroTable6 t = plateTable(h);
    double err = 0;
    for (const auto& v : dirs) {
      double cf[3], cm[3], mf[3], mm[3], cl, cd, cmm;
      t.bodyCoefficients(v.data(), cf, cm);
      flat_plate::coefficients6(flat_plate::piece6(std::fabs(v[2]), std::hypot(v[0], v[1])), v.data(), mf, mm, cl, cd,
                                cmm);
      for (int i = 0; i < 3; ++i) err = std::max({err, std::fabs(cf[i] - mf[i]), std::fabs(cm[i] - mm[i])});
    }
    return err;
  };
  const double e10 = maxError(10.0), e5 = maxError(5.0), e25 = maxError(2.5);
  EXPECT_LT(e5, e10 / 3.0) << e10 << " " << e5;
  EXPECT_LT(e25, e5 / 3.0) << e5 << " " << e25;
  EXPECT_LT(e25, 5e-3);
}

TEST(AeroTable6, PlateTableReproducesTheModelAtItsPoints) {
  const AeroTable6 t = plateTable(5.0);
  for (double a = 0; a <= 90; a += 5)
    for (double b = 0; b <= 90; b += 5) {
      const double v[3] = {cosd(b) * cosd(a), sind(b), cosd(b) * sind(a)};
      double cf[3], cm[3], mf[3], mm[3], cl, cd, cmm;
      t.bodyCoefficients(v, cf, cm);
      flat_plate::coefficients6(flat_plate::piece6(std::fabs(v[2]), std::hypot(v[0], v[1])), v, mf, mm, cl, cd, cmm);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(cf[i], mf[i], 1e-12) << a << " " << b;
        EXPECT_NEAR(cm[i], mm[i], 1e-12) << a << " " << b;
      }
    }
}

TEST(AeroTable6, RejectsBadInputNamingRows) {
  const Points good = grid(0, 90, 30, 0, 90, 45, linearValues);
  {
    Points p = good;
    p.add(p.a[1], p.b[1], linearValues(0, 0));
    try {
      AeroTable6(p.a, p.b, p.v, true);
      FAIL() << "no throw";
    } catch (const TableRowError& e) {
      EXPECT_EQ(e.row(), int(p.a.size()));
      EXPECT_EQ(e.otherRow(), 2);
      EXPECT_NE(std::string(e.what()).find("duplicate point (alpha, beta) = (30, 0) deg (same as row 2)"),
                std::string::npos)
          << e.what();
    }
  }
  {
    Points p = good;
    p.add(p.a[3] + 1e-13, p.b[3], linearValues(0, 0));  // a near-duplicate would make a sliver
    EXPECT_NE(messageOf([&] { AeroTable6(p.a, p.b, p.v, true); }).find("duplicate point"), std::string::npos);
  }
  {
    Points p = good;
    p.v[4][2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(messageOf([&] { AeroTable6(p.a, p.b, p.v, true); }).find("row 5: CY is not finite"), std::string::npos);
  }
  {
    Points p = good;
    p.a[2] = rad(95);
    EXPECT_NE(
        messageOf([&] { AeroTable6(p.a, p.b, p.v, true); }).find("row 3: (alpha, beta) = (95, 0) deg lies outside"),
        std::string::npos);
    EXPECT_EQ(messageOf([&] { AeroTable6(p.a, p.b, p.v, false); }), "(no InputError)");
  }
  {
    Points p = good;
    p.a.pop_back();  // drops the (90, 90) corner
    p.b.pop_back();
    p.v.pop_back();
    EXPECT_NE(messageOf([&] { AeroTable6(p.a, p.b, p.v, true); }).find("corner (alpha, beta) = (90, 90) deg"),
              std::string::npos);
  }
  EXPECT_NE(messageOf([] {
              AeroTable6({0, 0.1, 0.2}, {0, 0.1, 0.2}, {Values{}, Values{}, Values{}}, false);
            }).find("all points lie on one line"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              AeroTable6({0, 1}, {0, 1}, {Values{}, Values{}}, false);
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              AeroTable6({0, 1, 0}, {0, 1}, {Values{}, Values{}, Values{}}, false);
            }).find("differ in length"),
            std::string::npos);
}

}  // namespace
}  // namespace icetraj::kernel
