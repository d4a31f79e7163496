// Sections and planform of flowgen/geometry.hpp against the published facts (docs/geometry.md,
// thesis 3.1.2 and 3.1.3), computed here independently of the implementation where possible.
#include "flowgen/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "kernel/error.hpp"

namespace icetraj::flowgen {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kInch = 0.0254;

// y of a polyline (monotone in x over the range) at x, by linear interpolation.
double yAt(const std::vector<Point2>& side, double x) {
  for (std::size_t i = 0; i + 1 < side.size(); ++i) {
    const Point2 &a = side[i], &b = side[i + 1];
    if ((a[0] - x) * (b[0] - x) <= 0 && a[0] != b[0]) return a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
  }
  ADD_FAILURE() << "x = " << x << " outside the side";
  return 0;
}

// Upper side from the LE to the TE and lower side from the LE to the TE, both with increasing x.
std::vector<Point2> upperSide(const Section& s) {
  std::vector<Point2> u(s.points.begin(), s.points.begin() + s.leading_edge + 1);
  std::reverse(u.begin(), u.end());
  return u;
}
std::vector<Point2> lowerSide(const Section& s) {
  std::vector<Point2> l(s.points.begin() + s.leading_edge, s.points.end());
  l.push_back(s.points[0]);
  return l;
}

double shoelace(const std::vector<Point2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2 &q = p[i], &r = p[(i + 1) % p.size()];
    a += q[0] * r[1] - r[0] * q[1];
  }
  return 0.5 * a;
}

// Does any pair of non-adjacent segments of the closed polygon cross or touch?
bool selfIntersecting(const std::vector<Point2>& p) {
  auto orient = [](const Point2& a, const Point2& b, const Point2& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Point2 &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
      if (d1 * d2 <= 0 && d3 * d4 <= 0) return true;
    }
  return false;
}

double distanceToPolygon(const Point2& q, const std::vector<Point2>& p, Point2* nearest) {
  double best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2 &a = p[i], &b = p[(i + 1) % p.size()];
    const double ux = b[0] - a[0], uy = b[1] - a[1];
    const double t = std::clamp(((q[0] - a[0]) * ux + (q[1] - a[1]) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
    const Point2 f{a[0] + t * ux, a[1] + t * uy};
    const double d = std::hypot(q[0] - f[0], q[1] - f[1]);
    if (d < best) {
      best = d;
      *nearest = f;
    }
  }
  return best;
}

// ---- NACA 23012 --------------------------------------------------------------------------------

TEST(GeometryNaca23012, ContourIsClosedOrderedAndCounterclockwise) {
  const Section s = naca23012(120);
  ASSERT_EQ(s.points.size(), 240u);
  EXPECT_EQ(s.trailing_edge, 0);
  EXPECT_EQ(s.leading_edge, 120);
  EXPECT_DOUBLE_EQ(s.points[0][0], 1.0);
  EXPECT_NEAR(s.points[0][1], 0.0, 1e-12);  // closed trailing edge (-0.1036)
  EXPECT_NEAR(s.points[120][0], 0.0, 1e-12);
  EXPECT_NEAR(s.points[120][1], 0.0, 1e-12);
  // Upper TE -> LE, lower LE -> TE. (The cambered nose dips 0.0007 chord ahead of the mean line's
  // origin on the upper side: x is monotone from there on.)
  for (int i = 1; i <= 120; ++i)
    if (s.points[i][0] > 0.002) {
      EXPECT_LT(s.points[i][0], s.points[i - 1][0]) << i;
    }
  for (int i = 121; i < 240; ++i) EXPECT_GT(s.points[i][0], s.points[i - 1][0]) << i;
  for (int i = 0; i < 240; ++i) EXPECT_GT(s.points[i][0], -0.001) << i;
  for (int i = 1; i < 120; ++i) EXPECT_GT(s.points[i][1], s.points[240 - i][1]) << i;  // upper above lower
  EXPECT_GT(shoelace(s.points), 0.0);
  EXPECT_NEAR(signedArea(s), shoelace(s.points), 1e-15);
  EXPECT_FALSE(selfIntersecting(s.points));
  // Cross-section area of a 12% four-digit thickness form is about 0.685 t c^2.
  EXPECT_NEAR(shoelace(s.points), 0.685 * 0.12, 0.002);
}

TEST(GeometryNaca23012, MaximumThicknessIsTwelvePercentNearThirtyPercentChord) {
  const Section s = naca23012(200);
  const auto up = upperSide(s), lo = lowerSide(s);
  double tmax = 0, xmax = 0;
  for (double x = 0.01; x < 0.99; x += 0.0005) {
    const double t = yAt(up, x) - yAt(lo, x);
    if (t > tmax) {
      tmax = t;
      xmax = x;
    }
  }
  EXPECT_NEAR(tmax, 0.12, 0.0008);
  EXPECT_NEAR(xmax, 0.30, 0.02);
}

TEST(GeometryNaca23012, CamberLineHasItsMaximumOfAbout1Point8PercentNear15PercentChord) {
  const Section s = naca23012(200);
  // The 230 mean line: dyc/dx = 0 at x = r (1 - sqrt(r / 3)); yc there from the formula.
  const double r = 0.2025, k1 = 15.957;
  const double xm = r * (1 - std::sqrt(r / 3));
  const double ycm = k1 / 6 * (xm * xm * xm - 3 * r * xm * xm + r * r * (3 - r) * xm);
  EXPECT_NEAR(xm, 0.15, 0.001);
  EXPECT_NEAR(ycm, 0.0184, 0.0002);
  const auto up = upperSide(s), lo = lowerSide(s);
  double cmax = 0, xc = 0;
  for (double x = 0.01; x < 0.99; x += 0.0005) {
    const double c = 0.5 * (yAt(up, x) + yAt(lo, x));
    if (c > cmax) {
      cmax = c;
      xc = x;
    }
  }
  EXPECT_NEAR(cmax, ycm, 3e-4);
  EXPECT_NEAR(xc, xm, 0.02);
}

TEST(GeometryNaca23012, SurfacePointsAreNormalToTheMeanLine) {
  // The i-th upper and lower points straddle the mean line at the same station: their mid point
  // is (x, yc(x)) and the segment joining them is normal to the mean line there.
  const int n = 60;
  const Section s = naca23012(n);
  const double r = 0.2025, k1 = 15.957;
  for (int i = 1; i < n; ++i) {
    const Point2 u = s.points[n - i], l = s.points[n + i];
    const double x = 0.5 * (1 - std::cos(kPi * i / n));
    const double yc = x < r ? k1 / 6 * (x * x * x - 3 * r * x * x + r * r * (3 - r) * x) : k1 * r * r * r / 6 * (1 - x);
    const double slope = x < r ? k1 / 6 * (3 * x * x - 6 * r * x + r * r * (3 - r)) : -k1 * r * r * r / 6;
    EXPECT_NEAR(0.5 * (u[0] + l[0]), x, 1e-12) << i;
    EXPECT_NEAR(0.5 * (u[1] + l[1]), yc, 1e-12) << i;
    EXPECT_NEAR((u[0] - l[0]) * 1 + (u[1] - l[1]) * slope, 0.0, 1e-12) << i;  // normal to (1, slope)
  }
}

TEST(GeometryNaca23012, RefusesTooFewPoints) { EXPECT_THROW(naca23012(3), InputError); }

// ---- GLC-305 -----------------------------------------------------------------------------------

TEST(GeometryGlc305, PublishedPointsWithMergedLeadingEdgeAndClosedTrailingEdge) {
  const Section s = glc305();
  // 116 upper + 115 lower published points, the two leading-edge points merged, the upper
  // trailing-edge point replaced by the closed trailing edge: 230.
  ASSERT_EQ(s.points.size(), 230u);
  EXPECT_EQ(s.trailing_edge, 0);
  EXPECT_EQ(s.leading_edge, 115);
  EXPECT_DOUBLE_EQ(s.points[0][0], 1.0);
  EXPECT_NEAR(s.points[0][1], 3.29e-4, 0.02e-4);  // between the upper (3.306e-4) and lower surfaces
  EXPECT_DOUBLE_EQ(s.points[115][0], 0.0);
  EXPECT_NEAR(s.points[115][1], -3.919e-3, 0.002e-3);
  EXPECT_NEAR(s.points[1][0], 9.998134e-01, 1e-9);  // the published points follow unchanged
  EXPECT_NEAR(s.points[1][1], 3.516357e-04, 1e-12);
  EXPECT_NEAR(s.points.back()[0], 9.998134e-01, 1e-9);
  EXPECT_NEAR(s.points.back()[1], 3.091867e-04, 1e-12);
  for (std::size_t i = 0; i < s.points.size(); ++i) EXPECT_GE(s.points[i][0], 0.0) << i;
  EXPECT_GT(signedArea(s), 0.0);
  EXPECT_FALSE(selfIntersecting(s.points));
}

// ---- glaze ice ---------------------------------------------------------------------------------

struct HornTip {
  double height = 0, angle_deg = 0;
};
// The iced point farthest from the clean contour above (upper) or below (lower) the leading edge,
// and the direction from its nearest clean point, measured from upstream (-x), positive up.
HornTip hornTip(const Section& iced, const Section& clean, bool upper) {
  const double yle = clean.points[clean.leading_edge][1];
  HornTip best;
  for (const Point2& q : iced.points) {
    if ((q[1] > yle) != upper) continue;
    Point2 f{};
    const double d = distanceToPolygon(q, clean.points, &f);
    if (d > best.height) best = {d, std::atan2(q[1] - f[1], f[0] - q[0]) * 180 / kPi};
  }
  return best;
}

TEST(GeometryGlazeIce, IcedContoursAreSimpleLargerAndUnchangedAwayFromTheLeadingEdge) {
  for (const Section& clean : {naca23012(120), glc305()}) {
    const GlazeIce ice;
    const Section iced = addGlazeIce(clean, ice);
    EXPECT_FALSE(selfIntersecting(iced.points));
    EXPECT_GT(shoelace(iced.points), shoelace(clean.points) + 1e-3);
    EXPECT_EQ(iced.trailing_edge, 0);
    EXPECT_EQ(iced.points[0], clean.points[0]);
    // Leading edge = smallest x, now on the ice ahead of the clean nose.
    for (const Point2& q : iced.points) EXPECT_GE(q[0], iced.points[iced.leading_edge][0]);
    EXPECT_LT(iced.points[iced.leading_edge][0], -0.01);
    // Aft of the iced region every point is a clean point.
    for (const Point2& q : iced.points)
      if (q[0] > ice.spread + 0.01) {
        Point2 f{};
        EXPECT_LT(distanceToPolygon(q, clean.points, &f), 1e-12);
      }
    // Nothing of the ice extends aft of x/c = spread.
    for (const Point2& q : iced.points) {
      Point2 f{};
      if (distanceToPolygon(q, clean.points, &f) > 1e-6) {
        EXPECT_LT(q[0], ice.spread + 1e-9);
      }
    }
  }
}

TEST(GeometryGlazeIce, HornsHaveTheRequestedHeightsAndDirections) {
  const Section clean = naca23012(120);
  GlazeIce ice;
  ice.horn_height = 0.04;
  ice.lower_horn_height = 0.02;
  ice.horn_angle_deg = 40;
  ice.lower_horn_angle_deg = 25;
  const Section iced = addGlazeIce(clean, ice);
  const HornTip up = hornTip(iced, clean, true), lo = hornTip(iced, clean, false);
  // The tip stands on the clean surface point that faces the horn direction, so its height and
  // direction are those asked for, to the resampling of the contour.
  EXPECT_NEAR(up.height, 0.04, 0.002);
  EXPECT_NEAR(up.angle_deg, 40, 4);
  EXPECT_NEAR(lo.height, 0.02, 0.002);
  EXPECT_NEAR(lo.angle_deg, -25, 4);
}

TEST(GeometryGlazeIce, RefusesParametersThatGiveNoSensibleShape) {
  const Section clean = naca23012(120);
  auto with = [](auto set) {
    GlazeIce ice;
    set(ice);
    return ice;
  };
  EXPECT_THROW(addGlazeIce(clean, with([](GlazeIce& i) { i.horn_height = -0.01; })), InputError);
  EXPECT_THROW(addGlazeIce(clean, with([](GlazeIce& i) { i.horn_angle_deg = 85; })), InputError);
  EXPECT_THROW(addGlazeIce(clean, with([](GlazeIce& i) { i.spread = 0.005; })), InputError);
  EXPECT_THROW(addGlazeIce(clean, with([](GlazeIce& i) { i.horn_width = 0; })), InputError);
  // A horn facing further aft than the surface turns within `spread` cannot be placed.
  EXPECT_THROW(addGlazeIce(clean, with([](GlazeIce& i) { i.horn_angle_deg = 75; })), InputError);
}

TEST(GeometryGlazeIce, LargeHornsEitherStaySimpleOrAreRefused) {
  const Section clean = glc305();
  for (double h : {0.01, 0.05, 0.08, 0.12})
    for (double w : {0.006, 0.012, 0.02}) {
      GlazeIce ice;
      ice.horn_height = h;
      ice.lower_horn_height = 0.7 * h;
      ice.horn_width = w;
      try {
        const Section iced = addGlazeIce(clean, ice);
        EXPECT_FALSE(selfIntersecting(iced.points)) << h << " " << w;
      } catch (const InputError&) {
      }
    }
}

// ---- the GLC-305 swept-wing planform (thesis 3.1.3) ---------------------------------------------

TEST(GeometryPlanform, ThesisFactsOfTheGlc305Wing) {
  const Planform p;
  const double b = p.semispan;
  EXPECT_NEAR(p.chord(0) / kInch, 25.2, 1e-12);
  EXPECT_NEAR(p.chord(b) / kInch, 10.08, 1e-12);
  EXPECT_NEAR(p.chord(b) / p.chord(0), 0.4, 1e-12);  // taper ratio
  EXPECT_NEAR(p.leadingEdge(0)[0], 0.0, 1e-15);
  EXPECT_NEAR(std::atan2(p.leadingEdge(b)[0], b) * 180 / kPi, 28.0, 1e-9);  // LE sweep
  // TE sweep implied by the chords and the LE sweep: thesis 15.6 deg.
  const double te_sweep = std::atan2(p.leadingEdge(b)[0] + p.chord(b) - p.chord(0), b) * 180 / kPi;
  EXPECT_NEAR(te_sweep, 15.6, 0.1);
  EXPECT_NEAR(p.trailingEdgeSweepDeg(), te_sweep, 1e-9);
  // Half-wing area 7.3 ft^2 (1% : the quoted figure is rounded), aspect ratio 6.8.
  const double ft2 = 0.3048 * 0.3048;
  const double area = 0.5 * (p.chord(0) + p.chord(b)) * b;
  EXPECT_NEAR(area / ft2, 7.3, 0.073);
  EXPECT_NEAR(p.area(), area, 1e-12);
  EXPECT_NEAR(4 * b * b / (2 * area), 6.8, 0.01);
  // Mean aerodynamic chord 18.72 in, 25.74 in from the root: by quadrature of c^2 and c z.
  double s2 = 0, sz = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) * b / n, c = p.chord(z);
    s2 += c * c * b / n;
    sz += c * z * b / n;
  }
  EXPECT_NEAR(s2 / area / kInch, 18.72, 0.01);
  EXPECT_NEAR(p.meanAerodynamicChord() / kInch, s2 / area / kInch, 1e-6);
  EXPECT_NEAR(p.meanAerodynamicChordStation() / kInch, sz / area / kInch, 1e-6);
  EXPECT_NEAR(p.meanAerodynamicChordStation() / kInch, 25.74, 0.05);
}

TEST(GeometryPlanform, LinearWashoutAboutTheLeadingEdge) {
  const Planform p;
  const double b = p.semispan;
  EXPECT_DOUBLE_EQ(p.twistDeg(0), 0.0);
  EXPECT_DOUBLE_EQ(p.twistDeg(b), -4.0);
  EXPECT_NEAR(p.twistDeg(0.5 * b), -2.0, 1e-12);
  // The leading edge does not move with the twist; washout (nose down) lifts the trailing edge.
  const auto le = p.sectionPoint(b, {0, 0});
  const auto te = p.sectionPoint(b, {1, 0});
  EXPECT_NEAR(le[0], p.leadingEdge(b)[0], 1e-12);
  EXPECT_NEAR(le[1], 0.0, 1e-12);
  EXPECT_NEAR(te[0] - le[0], p.chord(b) * std::cos(4 * kPi / 180), 1e-12);
  EXPECT_NEAR(te[1], p.chord(b) * std::sin(4 * kPi / 180), 1e-12);
  EXPECT_DOUBLE_EQ(te[2], b);
  const auto root_te = p.sectionPoint(0, {1, 0});
  EXPECT_NEAR(root_te[0], p.chord(0), 1e-12);
  EXPECT_NEAR(root_te[1], 0.0, 1e-12);
}

}  // namespace
}  // namespace icetraj::flowgen
