#include "io/campaign/sampling.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "kernel/error.hpp"

namespace icetraj::io {

namespace {

// Philox keys' second word separates the streams: per-sample deviates, LHS shuffles, Sobol
// scramble seeds. Changing one changes every campaign's samples.
constexpr std::uint64_t kSampleStream = 0x1CE7AA15D0ULL;
constexpr std::uint64_t kLhsStream = 0x1CE7AA15D1ULL;
constexpr std::uint64_t kSobolStream = 0x1CE7AA15D2ULL;

__extension__ typedef unsigned __int128 U128;  // for Lemire's bounded pick

std::array<std::uint64_t, 4> philox(std::uint64_t c0, std::uint64_t c1, std::uint64_t seed, std::uint64_t stream) {
  r123::Philox4x64 rng;
  const r123::Philox4x64::ctr_type ctr = {{c0, c1, 0, 0}};
  const r123::Philox4x64::key_type key = {{seed, stream}};
  const auto r = rng(ctr, key);
  return {r[0], r[1], r[2], r[3]};
}

/// Clamps a deviate into the open interval (0, 1): (s + jitter) / N can round to 1.
double openUnit(double u) {
  constexpr double kBelowOne = 1.0 - 0x1.0p-53;
  return std::clamp(u, 0x1.0p-60, kBelowOne);
}

}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t parameter) {
  const auto r = philox(sample, parameter, seed, kSampleStream);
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


SamplingMethod samplingMethod(std::string_view name) {
  if (name == "random") return SamplingMethod::Random;
  if (name == "lhs") return SamplingMethod::Lhs;
  if (name == "sobol") return SamplingMethod::Sobol;
  throw InputError("monte_carlo.sampling: unknown sampling \"" + std::string(name) + "\" (valid: random, lhs, sobol)");
}

// ---------------------------------------------------------------------------------------------
// Sobol

namespace {

/// Joe and Kuo's new-joe-kuo-6.21201, dimensions 2 .. 40: degree s of the primitive
/// polynomial, its coefficients a (the s-1 inner ones, most significant first), and the
/// initial direction numbers m_1 .. m_s. Dimension 1 (van der Corput) needs none.
struct JoeKuoRow {
  int s;
  std::uint32_t a;
  std::array<std::uint32_t, 8> m;
};
constexpr std::array<JoeKuoRow, kSobolMaxDimensions - 1> kJoeKuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
    {7, 50, {1, 3, 1, 3, 5, 53, 69}},
    {7, 55, {1, 1, 5, 5, 23, 33, 13}},
    {7, 56, {1, 1, 7, 7, 1, 61, 123}},
    {7, 59, {1, 1, 7, 9, 13, 61, 49}},
    {7, 62, {1, 3, 3, 5, 3, 55, 33}},
    {8, 14, {1, 3, 1, 15, 31, 13, 49, 245}},
    {8, 21, {1, 3, 5, 15, 31, 59, 63, 97}},
    {8, 22, {1, 3, 1, 11, 11, 11, 77, 249}},
}};

using Directions = std::array<std::array<std::uint32_t, 32>, kSobolMaxDimensions>;

/// V[d][k-1] = v_k of dimension d as a 32-bit fraction (Joe and Kuo's sobol.cc recurrence).
Directions makeDirections() {
  Directions v{};
  for (int k = 1; k <= 32; ++k) v[0][k - 1] = std::uint32_t{1} << (32 - k);
  for (int d = 1; d < kSobolMaxDimensions; ++d) {
    const JoeKuoRow& row = kJoeKuo[static_cast<std::size_t>(d - 1)];
    const int s = row.s;
    auto& V = v[static_cast<std::size_t>(d)];
    for (int k = 1; k <= std::min(s, 32); ++k) V[k - 1] = row.m[static_cast<std::size_t>(k - 1)] << (32 - k);
    for (int k = s + 1; k <= 32; ++k) {
      std::uint32_t x = V[k - s - 1] ^ (V[k - s - 1] >> s);
      for (int l = 1; l <= s - 1; ++l)
        if ((row.a >> (s - 1 - l)) & 1u) x ^= V[k - l - 1];
      V[k - 1] = x;
    }
  }
  return v;
}

const Directions& directions() {
  static const Directions v = makeDirections();
  return v;
}

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

}  // namespace

std::uint32_t sobolBits(std::uint32_t index, int dim) {
  ICETRAJ_CHECK(dim >= 0 && dim < kSobolMaxDimensions, "sobolBits: dimension out of range");
  const auto& V = directions()[static_cast<std::size_t>(dim)];
  std::uint32_t g = index ^ (index >> 1);  // Gray code: consecutive points differ in one v_k
  std::uint32_t x = 0;
  for (int k = 0; g != 0; ++k, g >>= 1)
    if (g & 1u) x ^= V[static_cast<std::size_t>(k)];
  return x;
}

double sobolPoint(std::uint32_t index, int dim) { return static_cast<double>(sobolBits(index, dim)) * 0x1.0p-32; }

std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed) {
  // In bit-reversed order the most significant digit is bit 0. Each operation below changes
  // bit k by a function of bits < k only (adding, multiplying by an odd number, xor with a
  // multiple by an even number): a nested uniform scramble's structure.
  x = reverseBits(x);
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return reverseBits(x);
}

// ---------------------------------------------------------------------------------------------
// SampleDesign

SampleDesign::SampleDesign(SamplingMethod method, std::uint64_t seed, std::int64_t samples, std::size_t parameters)
    : method_(method), seed_(seed), n_(samples), d_(parameters) {
  if (samples < 1) throw InputError("monte_carlo.samples must be >= 1");
  switch (method_) {
    case SamplingMethod::Random: break;
    case SamplingMethod::Lhs: {
      if (samples > std::int64_t{1} << 32)
        throw InputError("monte_carlo.sampling: lhs supports up to 2^32 samples (got " + std::to_string(samples) + ")");
      const auto n = static_cast<std::size_t>(samples);
      strata_.resize(n * d_);
      for (std::size_t j = 0; j < d_; ++j) {
        std::uint32_t* perm = strata_.data() + j * n;
        for (std::size_t k = 0; k < n; ++k) perm[k] = static_cast<std::uint32_t>(k);
        // Fisher-Yates, position k swapped with a uniform pick in [0, k]; the pick is the high
        // word of a 64 x 64-bit product (Lemire), biased by at most N / 2^64.
        for (std::size_t k = n - 1; k > 0; --k) {
          const std::uint64_t r = philox(k, j, seed_, kLhsStream)[0];
          const auto pick = static_cast<std::size_t>((static_cast<U128>(r) * (k + 1)) >> 64);
          std::swap(perm[k], perm[pick]);
        }
      }
      break;
    }
    case SamplingMethod::Sobol: {
      if (parameters > static_cast<std::size_t>(kSobolMaxDimensions))
        throw InputError("monte_carlo.sampling: sobol supports up to " + std::to_string(kSobolMaxDimensions) +
                         " dimensions: varied keys, and release.region's 1 or 2 (got " + std::to_string(parameters) +
                         "); use lhs or random");
      if (samples > kSobolMaxPoints)
        throw InputError("monte_carlo.sampling: sobol supports up to 2^32 samples (got " + std::to_string(samples) + ")");
      scramble_seed_.resize(d_);
      for (std::size_t j = 0; j < d_; ++j)
        scramble_seed_[j] = static_cast<std::uint32_t>(philox(j, 0, seed_, kSobolStream)[0] >> 32);
      break;
    }
  }
}

SampleDesign::SampleDesign(SamplingMethod method, std::int64_t samples, std::size_t parameters, Points points)
    : method_(method), seed_(0), n_(samples), d_(parameters), points_(std::move(points)) {}

double SampleDesign::uniform(std::int64_t sample, std::size_t parameter) const {
  if (points_) return points_(sample, parameter);
  const double jitter = uniform01(seed_, static_cast<std::uint64_t>(sample), parameter);
  switch (method_) {
    case SamplingMethod::Random: return jitter;
    case SamplingMethod::Lhs: {
      const std::uint32_t s = strata_[parameter * static_cast<std::size_t>(n_) + static_cast<std::size_t>(sample)];
      return openUnit((static_cast<double>(s) + jitter) / static_cast<double>(n_));
    }
    case SamplingMethod::Sobol: {
      const std::uint32_t bits =
          owenScramble(sobolBits(static_cast<std::uint32_t>(sample), static_cast<int>(parameter)), scramble_seed_[parameter]);
      return openUnit((static_cast<double>(bits) + jitter) * 0x1.0p-32);
    }
  }
  return jitter;
}

std::int64_t SampleDesign::stratum(std::int64_t sample, std::size_t parameter) const {
  if (method_ == SamplingMethod::Lhs && !points_)
    return strata_[parameter * static_cast<std::size_t>(n_) + static_cast<std::size_t>(sample)];
  const auto s = static_cast<std::int64_t>(uniform(sample, parameter) * static_cast<double>(n_));
  return std::min(s, n_ - 1);
}

}  // namespace icetraj::io
