// AeroTable1D: periodic linear interpolation of CL, CD, Cm, CSF versus alpha.
#include "kernel/aero_table.hpp"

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
constexpr double kTwoPi = 2.0 * kPi;

double rad(double deg) { return deg / 180.0 * kPi; }

struct Columns {
  std::vector<double> a, cl, cd, cm, csf;
};

/// Rows at the given alphas with smooth arbitrary values.
Columns makeColumns(const std::vector<double>& alphas) {
  Columns c;
  c.a = alphas;
  for (double a : alphas) {
    c.cl.push_back(std::sin(a) + 0.1 * a);
    c.cd.push_back(1.0 + std::cos(2 * a));
    c.cm.push_back(0.3 * std::sin(3 * a + 0.2));
    c.csf.push_back(0.0125 + 0.001 * a);
  }
  return c;
}

AeroTable1D makeTable(const Columns& c) { return AeroTable1D(c.a, c.cl, c.cd, c.cm, c.csf); }

/// Brute-force reference: periodic linear interpolation by linear search.
AeroCoeffs1 reference(const Columns& c, double alpha) {
  const std::size_t n = c.a.size();
  double t = alpha - c.a[0];
  t -= kTwoPi * std::floor(t / kTwoPi);
  const double x = c.a[0] + t;
  std::size_t i = n - 1;
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (x >= c.a[k] && x < c.a[k + 1]) i = k;
  const std::size_t j = (i + 1) % n;
  const double x1 = i + 1 < n ? c.a[j] : c.a[0] + kTwoPi;
  const double u = (x - c.a[i]) / (x1 - c.a[i]);
  const auto lerp = [&](const std::vector<double>& v) { return v[i] + u * (v[j] - v[i]); };
  return {lerp(c.cl), lerp(c.cd), lerp(c.cm), lerp(c.csf)};
}

void expectNear(const AeroCoeffs1& a, const AeroCoeffs1& b, double tol) {
  EXPECT_NEAR(a.cl, b.cl, tol);
  EXPECT_NEAR(a.cd, b.cd, tol);
  EXPECT_NEAR(a.cm, b.cm, tol);
  EXPECT_NEAR(a.csf, b.csf, tol);
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(AeroTable1D, ReproducesRowsExactly) {
  std::vector<double> alphas;
  for (int d = -180; d < 180; d += 10) alphas.push_back(rad(d));
  const Columns c = makeColumns(alphas);
  const AeroTable1D t = makeTable(c);
  ASSERT_EQ(t.size(), alphas.size());
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    const AeroCoeffs1 k = t.eval(alphas[i]);
    EXPECT_EQ(k.cl, c.cl[i]);
    EXPECT_EQ(k.cd, c.cd[i]);
    EXPECT_EQ(k.cm, c.cm[i]);
    EXPECT_EQ(k.csf, c.csf[i]);
  }
}

TEST(AeroTable1D, InterpolatesLinearlyOnNonUniformRows) {
  // Irregular spacing, with a cluster of very close rows, against a brute-force reference.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, kTwoPi);
  std::vector<double> alphas;
  for (int i = 0; i < 40; ++i) alphas.push_back(-1.0 + u(rng));
  for (int i = 0; i < 10; ++i) alphas.push_back(2.0 + 1e-7 * i);
  std::sort(alphas.begin(), alphas.end());
  alphas.erase(std::unique(alphas.begin(), alphas.end()), alphas.end());
  const Columns c = makeColumns(alphas);
  const AeroTable1D t = makeTable(c);
  std::uniform_real_distribution<double> q(-20.0, 20.0);
  for (int i = 0; i < 20000; ++i) {
    const double a = q(rng);
    expectNear(t.eval(a), reference(c, a), 1e-11);
  }
  for (double a : alphas) expectNear(t.eval(a), reference(c, a), 1e-12);
  // Across the seam: between the last row and the first row one period on.
  const double mid = 0.5 * (alphas.back() + alphas.front() + kTwoPi);
  expectNear(t.eval(mid), reference(c, mid), 1e-12);
}

TEST(AeroTable1D, PeriodicWrap) {
  std::vector<double> alphas;
  for (int d = -180; d < 180; d += 7) alphas.push_back(rad(d));
  const AeroTable1D t = makeTable(makeColumns(alphas));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 2000; ++i) {
    const double a = u(rng);
    const AeroCoeffs1 k0 = t.eval(a);
    for (int k : {-1000, -17, -3, -1, 1, 2, 5, 100, 1000}) {
      // a + 2 pi k carries a rounding error of a few |a + 2 pi k| * 1e-16, times slopes up to 5.
      expectNear(t.eval(a + kTwoPi * k), k0, 5e-11);
    }
  }
  // Exactly at the seam and just either side of it.
  const double a0 = alphas.front();
  expectNear(t.eval(a0 + kTwoPi), t.eval(a0), 1e-14);
  expectNear(t.eval(std::nextafter(a0, -10.0)), t.eval(a0), 1e-12);
  expectNear(t.eval(std::nextafter(a0 + kTwoPi, 10.0)), t.eval(a0), 1e-12);
  expectNear(t.eval(std::nextafter(a0 + kTwoPi, -10.0)), t.eval(a0), 1e-12);
}

TEST(AeroTable1D, FarOutsideThePeriod) {
  std::vector<double> alphas;
  for (int d = 0; d < 360; d += 15) alphas.push_back(rad(d));
  const Columns c = makeColumns(alphas);
  const AeroTable1D t = makeTable(c);
  for (double a : {1e6, -1e6, 12345.678, -98765.4321, 1e12}) {
    const AeroCoeffs1 k = t.eval(a);
    EXPECT_TRUE(std::isfinite(k.cl) && std::isfinite(k.cd) && std::isfinite(k.cm) && std::isfinite(k.csf));
    expectNear(k, reference(c, a), 1e-9);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double a : {nan, inf, -inf}) {
    const AeroCoeffs1 k = t.eval(a);
    EXPECT_TRUE(std::isnan(k.cl) && std::isnan(k.cd) && std::isnan(k.cm) && std::isnan(k.csf));
  }
}

TEST(AeroTable1D, ClosingRowIsDropped) {
  std::vector<double> alphas;
  for (int d = -180; d <= 180; d += 30) alphas.push_back(rad(d));
  Columns c = makeColumns(alphas);
  // Make the row at +180 repeat the one at -180.
  c.cl.back() = c.cl.front();
  c.cd.back() = c.cd.front();
  c.cm.back() = c.cm.front();
  c.csf.back() = c.csf.front();
  const AeroTable1D t = makeTable(c);
  EXPECT_EQ(t.size(), alphas.size() - 1);
  expectNear(t.eval(kPi), t.eval(-kPi), 1e-15);
  // 0..360 deg closes too, though 360 deg in radians is 2 pi only up to rounding.
  std::vector<double> b;
  for (int d = 0; d <= 360; d += 45) b.push_back(d * (kPi / 180.0));
  Columns cb = makeColumns(b);
  cb.cl.back() = cb.cl.front();
  cb.cd.back() = cb.cd.front();
  cb.cm.back() = cb.cm.front();
  cb.csf.back() = cb.csf.front();
  EXPECT_EQ(makeTable(cb).size(), b.size() - 1);
}

TEST(AeroTable1D, RejectsBadRowsNamingTheRow) {
  std::vector<double> alphas;
  for (int d = 0; d < 360; d += 30) alphas.push_back(rad(d));
  const Columns good = makeColumns(alphas);
  {
    Columns c = good;
    std::swap(c.a[4], c.a[5]);
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("row 6: alpha not increasing (120 deg after 150 deg)"),
              std::string::npos)
        << messageOf([&] { makeTable(c); });
  }
  {
    Columns c = good;
    c.a[3] = c.a[2];
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("row 4: alpha not increasing"), std::string::npos);
  }
  {
    Columns c = good;
    c.cd[7] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("row 8: CD is not finite"), std::string::npos);
  }
  {
    Columns c = good;
    c.a.push_back(rad(370));
    for (auto* v : {&c.cl, &c.cd, &c.cm, &c.csf}) v->push_back(0.0);
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("row 13: alpha spans more than 360 deg"), std::string::npos);
  }
  {
    Columns c = good;
    c.a.push_back(rad(360));
    for (auto* v : {&c.cl, &c.cd, &c.cm, &c.csf}) v->push_back(5.0);  // differs from row 1
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("row 13: "), std::string::npos);
  }
  {
    Columns c = good;
    c.cm.pop_back();
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("columns differ in length"), std::string::npos);
  }
  {
    const Columns c = makeColumns({0.5});
    EXPECT_NE(messageOf([&] { makeTable(c); }).find("at least 2 rows"), std::string::npos);
  }
  // The error carries the row for file readers.
  try {
    Columns c = good;
    c.cl[2] = std::numeric_limits<double>::infinity();
    makeTable(c);
    FAIL() << "no throw";
  } catch (const TableRowError& e) {
    EXPECT_EQ(e.row(), 3);
    EXPECT_EQ(e.otherRow(), 0);
    EXPECT_EQ(e.detail(), "CL is not finite");
  }
}

TEST(AeroTable1D, TwoRowsAreEnough) {
  const AeroTable1D t({0.0, kPi}, {0.0, 1.0}, {1.0, 1.0}, {0.0, 0.0}, {0.0, 0.0});
  EXPECT_NEAR(t.eval(0.5 * kPi).cl, 0.5, 1e-15);
  EXPECT_NEAR(t.eval(1.5 * kPi).cl, 0.5, 1e-15);  // back down to row 1 across the seam
  EXPECT_NEAR(t.eval(-0.25 * kPi).cl, 0.25, 1e-15);
}

TEST(AeroTable1D, EmpiricalPlateTableConvergesAwayFromJumps) {
  // A table of flat_plate::at on an h grid matches the model to O(h^2) away from the jumps at
  // 35, 90 and 145 deg (mod 180).
  const auto maxError = [](double step_deg) {
    std::vector<double> a, cl, cd, cm, csf;
    for (double d = -180; d < 180 - 1e-9; d += step_deg) {
      const auto k = flat_plate::at(rad(d));
      a.push_back(rad(d));
      cl.push_back(k.cl);
      cd.push_back(k.cd);
      cm.push_back(k.cm);
      csf.push_back(0.0125);
    }
    const AeroTable1D t(a, cl, cd, cm, csf);
    double err = 0;
    for (double d = -179.9; d < 180; d += 0.37) {
      double f = std::fabs(std::remainder(d, 180.0));  // fold into [0, 90] by the plate symmetries
      f = std::min(f, 180.0 - f);
      if (std::fabs(f - 35.0) < 6.0 || f > 84.0) continue;
      const auto k = flat_plate::at(rad(d));
      const AeroCoeffs1 e = t.eval(rad(d));
      err = std::max({err, std::fabs(e.cl - k.cl), std::fabs(e.cd - k.cd), std::fabs(e.cm - k.cm)});
    }
    return err;
  };
  const double e4 = maxError(4.0), e2 = maxError(2.0), e1 = maxError(1.0);
  EXPECT_LT(e2, e4 / 3.0);
  EXPECT_LT(e1, e2 / 3.0);
  EXPECT_LT(e1, 1e-3);
}

}  // namespace
}  // namespace icetraj::kernel
