#include "kernel/aero_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace icetraj::kernel {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInvTwoPi = 1.0 / kTwoPi;
constexpr double kDeg = 180.0 / std::numbers::pi;
// Closing-row tolerances: a table written in degrees (0..360, -180..180) closes exactly only
// up to the rounding of the degree-to-radian conversion.
constexpr double kSeamTol = 1e-9;   // rad
constexpr double kValueTol = 1e-9;  // relative (absolute below 1)

std::string composeRowMessage(const std::string& who, int row, int other_row, const std::string& detail) {
  std::ostringstream os;
  os << who << ": ";
  if (row > 0) os << "row " << row << ": ";
  os << detail;
  if (other_row > 0) os << " (same as row " << other_row << ")";
  return os.str();
}

std::string deg(double rad) {
  std::ostringstream os;
  os.precision(10);
  os << rad * kDeg;
  return os.str();
}

bool nearlyEqual(double a, double b) {
  return std::fabs(a - b) <= kValueTol * std::max({1.0, std::fabs(a), std::fabs(b)});
}

}  // namespace

TableRowError::TableRowError(std::string who, int row, int other_row, std::string detail)
    : InputError(composeRowMessage(who, row, other_row, detail)),
      row_(row),
      other_row_(other_row),
      detail_(std::move(detail)) {}

AeroTable1D::AeroTable1D(std::vector<double> alpha_rad, std::vector<double> cl, std::vector<double> cd,
                         std::vector<double> cm, std::vector<double> csf) {
  const std::string who = "AeroTable1D";
  const std::size_t n = alpha_rad.size();
  if (cl.size() != n || cd.size() != n || cm.size() != n || csf.size() != n) {
    std::ostringstream os;
    os << "columns differ in length (alpha " << n << ", CL " << cl.size() << ", CD " << cd.size() << ", Cm "
       << cm.size() << ", CSF " << csf.size() << ")";
    throw TableRowError(who, 0, 0, os.str());
  }
  if (n < 2) throw TableRowError(who, 0, 0, "needs at least 2 rows (got " + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const int row = int(i) + 1;
    const double vals[5] = {alpha_rad[i], cl[i], cd[i], cm[i], csf[i]};
    const char* names[5] = {"alpha", "CL", "CD", "Cm", "CSF"};
    for (int k = 0; k < 5; ++k) {
      if (!std::isfinite(vals[k])) throw TableRowError(who, row, 0, std::string(names[k]) + " is not finite");
    }
    if (i > 0 && !(alpha_rad[i] > alpha_rad[i - 1])) {
      throw TableRowError(
          who, row, 0, "alpha not increasing (" + deg(alpha_rad[i]) + " deg after " + deg(alpha_rad[i - 1]) + " deg)");
    }
  }
  // One period exactly: the last row may repeat the first one a period on; then it must agree.
  std::size_t keep = n;
  const double seam = alpha_rad[0] + kTwoPi;
  const double last = alpha_rad[n - 1];
  if (last > seam + kSeamTol) {
    throw TableRowError(
        who, int(n), 0,
        "alpha spans more than 360 deg (" + deg(alpha_rad[0]) + " to " + deg(last) + " deg); give one period only");
  }
  if (std::fabs(last - seam) <= kSeamTol) {
    if (!nearlyEqual(cl[n - 1], cl[0]) || !nearlyEqual(cd[n - 1], cd[0]) || !nearlyEqual(cm[n - 1], cm[0]) ||
        !nearlyEqual(csf[n - 1], csf[0])) {
      throw TableRowError(who, int(n), 0,
                          "alpha = " + deg(last) +
                              " deg is the first row's alpha + 360 deg, so its coefficients "
                              "must equal row 1's");
    }
    keep = n - 1;
  }

  alpha0_ = alpha_rad[0];
  alpha_.assign(alpha_rad.begin(), alpha_rad.begin() + std::ptrdiff_t(keep));
  rows_.resize(keep);
  for (std::size_t i = 0; i < keep; ++i) rows_[i] = {cl[i], cd[i], cm[i], csf[i]};

  // Segments, the last one closing the period back to row 0.
  seg_.resize(keep);
  double min_dt = kTwoPi;
  for (std::size_t i = 0; i < keep; ++i) {
    const std::size_t j = i + 1 < keep ? i + 1 : 0;
    const double t0 = alpha_[i] - alpha0_;
    const double t1 = i + 1 < keep ? alpha_[j] - alpha0_ : kTwoPi;
    const double dt = t1 - t0;
    min_dt = std::min(min_dt, dt);
    Segment& s = seg_[i];
    s.t0 = t0;
    s.inv_dt = 1.0 / dt;
    const double a[4] = {rows_[i].cl, rows_[i].cd, rows_[i].cm, rows_[i].csf};
    const double b[4] = {rows_[j].cl, rows_[j].cd, rows_[j].cm, rows_[j].csf};
    for (int k = 0; k < 4; ++k) {
      s.v[k] = a[k];
      s.dv[k] = b[k] - a[k];
    }
  }
  // Buckets at most half the shortest segment: each bucket then meets at most two segments, so
  // eval steps forward at most once. Capped for tables with a few very close rows: there the
  // forward step is longer, but still bounded by the rows in one bucket.
  const double want = std::ceil(2.0 * kTwoPi / min_dt);
  const std::size_t cap = 16 * keep + 4096;
  const std::size_t m = std::clamp<std::size_t>(want > double(cap) ? cap : std::size_t(want), keep, cap);
  inv_h_ = double(m) / kTwoPi;
  bucket_.resize(m);
  std::size_t i = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double t = double(k) / inv_h_;
    while (i + 1 < keep && seg_[i + 1].t0 <= t) ++i;
    bucket_[k] = int(i);
  }
}

AeroCoeffs1 AeroTable1D::eval(double alpha_rad) const noexcept {
  double t = alpha_rad - alpha0_;
  t -= kTwoPi * std::floor(t * kInvTwoPi);
  // NaN and +-inf arrive here as NaN.
  if (t != t) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  // The wrap can land a rounding error outside [0, 2 pi]; both ends carry row 0's values.
  t = std::clamp(t, 0.0, kTwoPi);
  const int m = int(bucket_.size());
  int k = int(t * inv_h_);
  k = k < m ? k : m - 1;
  int i = bucket_[std::size_t(k)];
  const int last = int(seg_.size()) - 1;
  // t * inv_h_ may round across a bucket edge: step back as well as forward (once at most).
  while (i > 0 && seg_[std::size_t(i)].t0 > t) --i;
  while (i < last && seg_[std::size_t(i) + 1].t0 <= t) ++i;
  const Segment& s = seg_[std::size_t(i)];
  const double u = (t - s.t0) * s.inv_dt;
  return {s.v[0] + u * s.dv[0], s.v[1] + u * s.dv[1], s.v[2] + u * s.dv[2], s.v[3] + u * s.dv[3]};
}

AeroCoeffs1 AeroTable1D::row(std::size_t i) const { return rows_[i]; }

}  // namespace icetraj::kernel
