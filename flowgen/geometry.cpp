#include "flowgen/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "kernel/error.hpp"

namespace icetraj::flowgen {
namespace detail {
// The published GLC-305 coordinates (glc305_coordinates.cpp, with their source and licence).
std::span<const Point2> glc305Upper();
std::span<const Point2> glc305Lower();
}  // namespace detail

namespace {
constexpr double kPi = std::numbers::pi;
double radians(double deg) { return deg * kPi / 180; }
double degrees(double rad) { return rad * 180 / kPi; }

// ---- NACA 23012 (docs/geometry.md; Abbott & von Doenhoff, "Theory of Wing Sections") --------
// Five-digit "230" mean line: design CL 0.3, maximum camber at 15% chord.
constexpr double kMeanLineR = 0.2025;
constexpr double kMeanLineK1 = 15.957;
constexpr double kThicknessRatio = 0.12;

double camber230(double x) {
  const double r = kMeanLineR, k1 = kMeanLineK1;
  if (x < r) return k1 / 6 * (x * x * x - 3 * r * x * x + r * r * (3 - r) * x);
  return k1 * r * r * r / 6 * (1 - x);
}
double camberSlope230(double x) {
  const double r = kMeanLineR, k1 = kMeanLineK1;
  if (x < r) return k1 / 6 * (3 * x * x - 6 * r * x + r * r * (3 - r));
  return -k1 * r * r * r / 6;
}
// Half thickness of the four-digit family, last coefficient -0.1036 so that yt(1) = 0 (closed TE).
double halfThickness(double x) {
  return 5 * kThicknessRatio *
         (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
}

struct SurfacePair {
  Point2 upper, lower;
};
// Thickness laid normal to the mean line (the NACA construction), at chord station x.
SurfacePair nacaSurfaces(double x) {
  const double yc = camber230(x), yt = halfThickness(x);
  const double theta = std::atan(camberSlope230(x));
  const double s = std::sin(theta), c = std::cos(theta);
  return {{x - yt * s, yc + yt * c}, {x + yt * s, yc - yt * c}};
}

int smallestXIndex(const std::vector<Point2>& p) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(p.size()); ++i)
    if (p[i][0] < p[best][0]) best = i;
  return best;
}

// ---- a natural cubic spline through contour points, parametrised by chord length ------------
// Used to lay the ice along smooth normals: the clean polygon's own normals jump at every vertex.
class ContourSpline {
 public:
  explicit ContourSpline(const std::vector<Point2>& pts) : p_(pts), t_(pts.size(), 0.0) {
    for (std::size_t i = 1; i < p_.size(); ++i)
      t_[i] = t_[i - 1] + std::hypot(p_[i][0] - p_[i - 1][0], p_[i][1] - p_[i - 1][1]);
    for (int k = 0; k < 2; ++k) m_[k] = secondDerivatives(k);
  }
  double begin() const { return t_.front(); }
  double end() const { return t_.back(); }
  double param(std::size_t i) const { return t_[i]; }
  Point2 at(double t) const { return eval(t, false); }
  Point2 tangent(double t) const { return eval(t, true); }

 private:
  // Natural end conditions (zero curvature): the window ends lie well away from the ice.
  std::vector<double> secondDerivatives(int k) const {
    const std::size_t n = p_.size();
    std::vector<double> m(n, 0.0), a(n, 0.0), b(n, 1.0), c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      a[i] = h0 / 6;
      b[i] = (h0 + h1) / 3;
      c[i] = h1 / 6;
      d[i] = (p_[i + 1][k] - p_[i][k]) / h1 - (p_[i][k] - p_[i - 1][k]) / h0;
    }
    for (std::size_t i = 1; i < n; ++i) {  // Thomas algorithm
      const double w = a[i] / b[i - 1];
      b[i] -= w * c[i - 1];
      d[i] -= w * d[i - 1];
    }
    m[n - 1] = d[n - 1] / b[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
    return m;
  }
  Point2 eval(double t, bool derivative) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    std::size_t i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - t_.begin() - 1, 0, t_.size() - 2));
    const double h = t_[i + 1] - t_[i];
    const double A = (t_[i + 1] - t) / h, B = (t - t_[i]) / h;
    Point2 r{};
    for (int k = 0; k < 2; ++k) {
      const double y0 = p_[i][k], y1 = p_[i + 1][k], m0 = m_[k][i], m1 = m_[k][i + 1];
      if (!derivative)
        r[k] = A * y0 + B * y1 + ((A * A * A - A) * m0 + (B * B * B - B) * m1) * h * h / 6;
      else
        r[k] = (y1 - y0) / h + (-(3 * A * A - 1) * m0 + (3 * B * B - 1) * m1) * h / 6;
    }
    return r;
  }
  std::vector<Point2> p_;
  std::vector<double> t_;
  std::vector<double> m_[2];
};

// Outward unit normal of a counterclockwise contour: the tangent turned clockwise.
Point2 outwardNormal(const Point2& tangent) {
  const double len = std::hypot(tangent[0], tangent[1]);
  return {tangent[1] / len, -tangent[0] / len};
}
// Direction of the outward normal measured from the upstream direction (-x), positive upwards.
double normalAngleFromUpstream(const Point2& tangent) {
  const Point2 n = outwardNormal(tangent);
  return std::atan2(n[1], -n[0]);
}

// Root of f on [a, b] by bisection; f(a) and f(b) must differ in sign.
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && b - a > 1e-14; ++it) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// C2 smooth step: 0 at u <= 0, 1 at u >= 1, zero first and second derivatives at both ends.
double smoothStep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (u * (6 * u - 15) + 10);
}

void checkIce(const GlazeIce& ice) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("glaze ice: " + what);
  };
  need(ice.horn_height >= 0 && ice.horn_height <= 0.2, "horn_height must be in [0, 0.2] chords, got " + std::to_string(ice.horn_height));
  need(ice.lower_horn_height >= 0 && ice.lower_horn_height <= 0.2,
       "lower_horn_height must be in [0, 0.2] chords, got " + std::to_string(ice.lower_horn_height));
  need(ice.horn_angle_deg > 0 && ice.horn_angle_deg < 80, "horn_angle_deg must be in (0, 80), got " + std::to_string(ice.horn_angle_deg));
  need(ice.lower_horn_angle_deg > 0 && ice.lower_horn_angle_deg < 80,
       "lower_horn_angle_deg must be in (0, 80), got " + std::to_string(ice.lower_horn_angle_deg));
  need(ice.spread > 0 && ice.spread <= 0.3, "spread must be in (0, 0.3] chords, got " + std::to_string(ice.spread));
  need(ice.horn_width > 0 && ice.horn_width <= ice.spread, "horn_width must be in (0, spread], got " + std::to_string(ice.horn_width));
  need(ice.base_thickness >= 0 && ice.base_thickness <= 0.1,
       "base_thickness must be in [0, 0.1] chords, got " + std::to_string(ice.base_thickness));
}

// Proper intersection of segments ab and cd (touching at shared end points does not count).
bool segmentsCross(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  };
  const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
bool selfIntersects(const std::vector<Point2>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours across the closing point
      if (segmentsCross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return true;
    }
  return false;
}
}  // namespace

Section naca23012(int points_per_side) {
  if (points_per_side < 8)
    throw InputError("naca23012: points_per_side must be >= 8, got " + std::to_string(points_per_side));
  const int n = points_per_side;
  // Cosine spacing x = (1 - cos beta) / 2 clusters points at the leading and trailing edges.
  std::vector<SurfacePair> at(n + 1);
  for (int i = 0; i <= n; ++i) at[i] = nacaSurfaces(0.5 * (1 - std::cos(kPi * i / n)));
  Section s;
  s.points.reserve(2 * n);
  s.points.push_back({1.0, 0.0});  // closed trailing edge: yt(1) = 0, yc(1) = 0
  for (int i = n - 1; i >= 1; --i) s.points.push_back(at[i].upper);
  s.points.push_back({0.0, 0.0});  // leading edge: yt(0) = yc(0) = 0
  for (int i = 1; i <= n - 1; ++i) s.points.push_back(at[i].lower);
  s.trailing_edge = 0;
  s.leading_edge = n;
  return s;
}

Section glc305() {
  const auto upper = detail::glc305Upper(), lower = detail::glc305Lower();
  // Both surfaces start at the leading edge (the two published points differ by 2e-6): merge them.
  const Point2 le{0.5 * (upper.front()[0] + lower.front()[0]), 0.5 * (upper.front()[1] + lower.front()[1])};
  // The upper surface ends at x/c = 1, the lower one at x/c = 0.99981: extend the lower surface
  // linearly to x/c = 1 and close the trailing edge at the mid point of the 2e-6 gap.
  const Point2 l1 = lower[lower.size() - 2], l2 = lower.back();
  const double ylower1 = l2[1] + (l2[1] - l1[1]) / (l2[0] - l1[0]) * (1 - l2[0]);
  const Point2 te{1.0, 0.5 * (upper.back()[1] + ylower1)};
  Section s;
  s.points.push_back(te);
  for (std::size_t i = upper.size() - 2; i >= 1; --i) s.points.push_back(upper[i]);
  s.leading_edge = static_cast<int>(s.points.size());
  s.points.push_back(le);
  for (std::size_t i = 1; i < lower.size(); ++i) s.points.push_back(lower[i]);
  s.trailing_edge = 0;
  return s;
}

double signedArea(const Section& section) {
  const auto& p = section.points;
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2& q = p[i];
    const Point2& r = p[(i + 1) % p.size()];
    a += q[0] * r[1] - r[0] * q[1];
  }
  return 0.5 * a;
}

/*
 * The synthetic glaze ice: an ice thickness h(s) laid along the outward normals of a smooth spline
 * through the clean contour near the leading edge, s being the arc parameter. Along the outward
 * normal of a convex curve the offset curve p + h n cannot fold (its tangent keeps a positive
 * component (1 + kappa h) along the clean tangent), so a thickness profile gives one simple
 * contour that contains the clean section: the "union of the clean section and the cap".
 *
 * h(s) = w(s) [base + (H_u - base) g_u(s) + (H_l - base) g_l(s)]: Gaussian horns g of full width
 * at half height horn_width centred where the clean surface's outward normal points at
 * +-horn_angle from the upstream chord line, so each horn grows in its requested direction; the
 * base thickness between the horns; w = 1 between the horn centres, falling smoothly (C2) to zero
 * at x/c = spread on each surface. Glaze ice on the NACA 23012 at 2.5 deg (thesis 3.1.2) has its
 * horns a few percent of chord long; the defaults are of that size. This is NOT LEWICE output.
 */
Section addGlazeIce(const Section& clean, const GlazeIce& ice) {
  checkIce(ice);
  const auto& p = clean.points;
  const int n = static_cast<int>(p.size());
  if (n < 16) throw InputError("glaze ice: the clean section has only " + std::to_string(n) + " points");
  const int le = smallestXIndex(p);
  const double xle = p[le][0];
  if (ice.spread <= xle + 2 * ice.horn_width)
    throw InputError("glaze ice: spread " + std::to_string(ice.spread) + " is too short for the horns");

  // A window of clean points around the leading edge, reaching well beyond the ice.
  const double xwindow = std::min(0.8, xle + 2 * ice.spread + 0.05);
  int ia = le, ib = le;
  while (ia > 1 && p[ia - 1][0] <= xwindow) --ia;
  while (ib < n - 2 && p[ib + 1][0] <= xwindow) ++ib;
  ia = std::max(1, ia - 1);
  ib = std::min(n - 2, ib + 1);
  const std::vector<Point2> window(p.begin() + ia, p.begin() + ib + 1);
  const ContourSpline spline(window);
  const double sle = spline.param(le - ia);

  // Ice ends where each surface reaches x/c = spread.
  auto xminus = [&](double s) { return spline.at(s)[0] - (xle + ice.spread); };
  if (xminus(spline.begin()) <= 0 || xminus(spline.end()) <= 0)
    throw InputError("glaze ice: the section has too few points near the leading edge for spread " + std::to_string(ice.spread));
  const double s_up_end = bisect(xminus, spline.begin(), sle);
  const double s_lo_end = bisect(xminus, sle, spline.end());

  // Horn centres: where the outward normal points at the requested angle from upstream.
  auto hornAt = [&](double angle, double a, double b, const char* which) {
    auto f = [&](double s) { return normalAngleFromUpstream(spline.tangent(s)) - angle; };
    if ((f(a) < 0) == (f(b) < 0))
      throw InputError(std::string("glaze ice: no point of the clean ") + which + " surface within spread " +
                       std::to_string(ice.spread) + " faces " + std::to_string(degrees(std::abs(angle))) +
                       " deg from upstream (widen spread or change the horn angle)");
    return bisect(f, a, b);
  };
  const double s_hu = hornAt(radians(ice.horn_angle_deg), s_up_end, sle, "upper");
  const double s_hl = hornAt(-radians(ice.lower_horn_angle_deg), sle, s_lo_end, "lower");
  const double sigma = ice.horn_width / (2 * std::sqrt(2 * std::log(2.0)));

  auto thickness = [&](double s) {
    double w = 1;
    if (s < s_hu) w = 1 - smoothStep((s_hu - s) / (s_hu - s_up_end));
    if (s > s_hl) w = 1 - smoothStep((s - s_hl) / (s_lo_end - s_hl));
    const double gu = std::exp(-0.5 * std::pow((s - s_hu) / sigma, 2));
    const double gl = std::exp(-0.5 * std::pow((s - s_hl) / sigma, 2));
    const double base = ice.base_thickness;
    return std::max(0.0, w * (base + (ice.horn_height - base) * gu + (ice.lower_horn_height - base) * gl));
  };
  auto iced = [&](double s) {
    const Point2 q = spline.at(s), nn = outwardNormal(spline.tangent(s));
    const double h = thickness(s);
    return Point2{q[0] + h * nn[0], q[1] + h * nn[1]};
  };

  // Resample the iced arc evenly along its own length (the horn flanks are long).
  constexpr int kDense = 6000;
  std::vector<Point2> dense(kDense + 1);
  std::vector<double> len(kDense + 1, 0.0);
  for (int k = 0; k <= kDense; ++k) {
    dense[k] = iced(s_up_end + (s_lo_end - s_up_end) * k / kDense);
    if (k > 0) len[k] = len[k - 1] + std::hypot(dense[k][0] - dense[k - 1][0], dense[k][1] - dense[k - 1][1]);
  }
  const double spacing = std::min(ice.horn_width / 6, 0.002);
  const int m = std::max(40, static_cast<int>(std::ceil(len.back() / spacing)));
  std::vector<Point2> cap;
  for (int j = 0, k = 0; j <= m; ++j) {
    const double target = len.back() * j / m;
    while (k < kDense - 1 && len[k + 1] < target) ++k;
    const double f = (target - len[k]) / std::max(1e-300, len[k + 1] - len[k]);
    cap.push_back({dense[k][0] + f * (dense[k + 1][0] - dense[k][0]), dense[k][1] + f * (dense[k + 1][1] - dense[k][1])});
  }

  // Clean points before and after the cap, keeping clear of its end points.
  const double gap = 0.3 * spacing;
  Section out;
  for (int i = 0; i < ia; ++i) out.points.push_back(p[i]);
  for (int i = ia; i <= ib && spline.param(i - ia) < s_up_end - gap; ++i) out.points.push_back(p[i]);
  out.points.insert(out.points.end(), cap.begin(), cap.end());
  for (int i = ia; i <= ib; ++i)
    if (spline.param(i - ia) > s_lo_end + gap) out.points.push_back(p[i]);
  for (int i = ib + 1; i < n; ++i) out.points.push_back(p[i]);
  out.trailing_edge = 0;
  out.leading_edge = smallestXIndex(out.points);

  if (selfIntersects(out.points))
    throw InputError("glaze ice: the iced contour intersects itself (horns too long or too wide for this section)");
  if (signedArea(out) <= signedArea(clean))
    throw InputError("glaze ice: the iced contour is not larger than the clean one");
  return out;
}

// ---- the GLC-305 swept-wing planform (thesis 3.1.3) -------------------------------------------
std::array<double, 3> Planform::leadingEdge(double z) const {
  return {z * std::tan(radians(le_sweep_deg)), 0.0, z};
}
double Planform::chord(double z) const { return root_chord + (tip_chord - root_chord) * z / semispan; }
double Planform::twistDeg(double z) const { return root_twist_deg + (tip_twist_deg - root_twist_deg) * z / semispan; }

std::array<double, 3> Planform::sectionPoint(double z, const Point2& p) const {
  const auto le = leadingEdge(z);
  const double c = chord(z), a = radians(twistDeg(z));
  // Nose-up rotation by a in the x-y plane (x downstream, y up) moves the trailing edge down.
  const double x = c * (p[0] * std::cos(a) + p[1] * std::sin(a));
  const double y = c * (-p[0] * std::sin(a) + p[1] * std::cos(a));
  return {le[0] + x, le[1] + y, z};
}

double Planform::trailingEdgeSweepDeg() const {
  const double xte_root = root_chord, xte_tip = leadingEdge(semispan)[0] + tip_chord;
  return degrees(std::atan((xte_tip - xte_root) / semispan));
}
double Planform::area() const { return 0.5 * (root_chord + tip_chord) * semispan; }
double Planform::meanAerodynamicChord() const {
  const double taper = tip_chord / root_chord;
  return 2.0 / 3.0 * root_chord * (1 + taper + taper * taper) / (1 + taper);
}
double Planform::meanAerodynamicChordStation() const {
  const double taper = tip_chord / root_chord;
  return semispan / 3 * (1 + 2 * taper) / (1 + taper);
}

}  // namespace icetraj::flowgen
