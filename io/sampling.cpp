#include "io/sampling.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>

#include "kernel/error.hpp"

namespace icetraj::io {

double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t parameter) {
  r123::Philox4x64 rng;
  const r123::Philox4x64::ctr_type ctr = {{sample, parameter, 0, 0}};
  const r123::Philox4x64::key_type key = {{seed, 0x1CE7AA15D0ULL}};
  const auto r = rng(ctr, key);
  // 53 bits, offset by half an ulp: never exactly 0 or 1 (quantiles stay finite).
  return (static_cast<double>(r[0] >> 11) + 0.5) * 0x1.0p-53;
}

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double normalQuantile(double p) {
  if (!(p > 0 && p < 1)) return p == 0 ? -INFINITY : (p == 1 ? INFINITY : NAN);
  // Acklam's rational approximation (relative error 1.15e-9) ...
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // ... refined by one Halley step to full double precision.
  const double e = normalCdf(x) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double drawFrom(const Distribution& dist, double u) {
  const auto& p = dist.params;
  switch (dist.kind) {
    case DistKind::Uniform: return p[0] + (p[1] - p[0]) * u;
    case DistKind::Normal: return p[0] + p[1] * normalQuantile(u);
    case DistKind::TruncatedNormal: {
      // Inverse-CDF sampling between the bounds: exact, one deviate per draw.
      const double a = normalCdf((p[2] - p[0]) / p[1]), b = normalCdf((p[3] - p[0]) / p[1]);
      const double x = p[0] + p[1] * normalQuantile(a + (b - a) * u);
      return std::clamp(x, p[2], p[3]);
    }
    case DistKind::Lognormal: return std::exp(p[0] + p[1] * normalQuantile(u));
    case DistKind::Choice: {
      const std::size_t k = std::min(p.size() - 1, static_cast<std::size_t>(u * static_cast<double>(p.size())));
      return p[k];
    }
  }
  throw Error("unknown distribution");
}

}  // namespace icetraj::io
