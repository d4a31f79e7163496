#pragma once
// Monte Carlo inputs: a counter-based stream (Random123 Philox) keyed by (seed, parameter) and
// counted by sample index, so sample i gets the same inputs whatever the thread count, batch
// size or number of processes (one stream per sample, as pbrt-v4's SetSequence).
//
// monte_carlo.sampling picks the design of the unit hypercube that the distributions map:
// - random: independent deviates, uniform01(seed, sample, parameter).
// - lhs: Latin hypercube. Per parameter, a permutation of the N strata (N = monte_carlo.samples)
//   from a Fisher-Yates shuffle driven by Philox keyed by (seed, parameter); sample i falls in
//   stratum perm_j[i], jittered inside it by its own uniform01(seed, i, j).
// - sobol: the Sobol sequence with Joe and Kuo's direction numbers (new-joe-kuo-6.21201, the
//   first kSobolMaxDimensions dimensions), point index = sample, in Joe and Kuo's Gray-code
//   order. Each dimension gets a seeded Owen-style nested scramble (hash based, Burley 2020),
//   which keeps the net structure; the digits below 2^-32 come from uniform01(seed, i, j), as a
//   full nested scramble would make them.
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "io/case/case.hpp"

namespace icetraj::io {

/// A uniform deviate in (0, 1) for (seed, sample, parameter), 53 random bits.
double uniform01(std::uint64_t seed, std::uint64_t sample, std::uint64_t parameter);

/// The standard normal quantile (inverse CDF), |error| < 1e-15 (Acklam's rational start and one
/// Halley step on erfc).
double normalQuantile(double p);
/// The standard normal CDF.
double normalCdf(double x);

/// Draws distribution d (SI) with the deviate u in (0, 1).
double drawFrom(const Distribution& d, double u);

enum class SamplingMethod : std::uint8_t { Random, Lhs, Sobol };

/// "random" | "lhs" | "sobol"; throws InputError for anything else.
SamplingMethod samplingMethod(std::string_view name);

/// Dimensions (varied keys) that the shipped Sobol direction numbers cover.
inline constexpr int kSobolMaxDimensions = 40;
/// Points of the Sobol sequence available (32-bit direction numbers).
inline constexpr std::int64_t kSobolMaxPoints = std::int64_t{1} << 32;

/// Coordinate `dim` (0-based, < kSobolMaxDimensions) of unscrambled Sobol point `index` as a
/// 32-bit binary fraction (x = bits * 2^-32), Gray-code order: point 0 is the origin, then
/// 1/2, then (3/4, 1/4, 1/4), ... as Joe and Kuo's sobol.cc prints them.
std::uint32_t sobolBits(std::uint32_t index, int dim);
/// sobolBits(index, dim) * 2^-32, in [0, 1).
double sobolPoint(std::uint32_t index, int dim);

/// An Owen-style nested uniform scramble of a 32-bit binary fraction: digit k is flipped by a
/// seeded hash of the digits above it only, so every elementary interval maps onto one of the
/// same size (nets stay nets). Hash-based (Burley 2020, "Practical hash-based Owen scrambling").
std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed);

/**
 * The unit-hypercube design of one campaign: the deviate u in (0, 1) of each (sample,
 * parameter), shared read-only by all threads. A pure function of (method, seed, samples,
 * parameters, sample index, parameter index): the same on every thread, batch and process.
 * @warning LHS keeps its strata, 4 bytes per sample and parameter (60,000 samples x 5 keys:
 *   1.2 MB), built once on construction; the stratification holds for all N samples together,
 *   not for a prefix (an adaptive stop keeps the draws but loses that balance).
 */
class SampleDesign {
 public:
  /// Throws InputError when the method cannot serve that many samples or parameters.
  SampleDesign(SamplingMethod method, std::uint64_t seed, std::int64_t samples, std::size_t parameters);
  /// The deviate of (sample, parameter) a function serves (a Saltelli design's rows, subset
  /// simulation's points: io/campaign/analysis_campaign.cpp); it must be a pure function in (0, 1).
  /// `method` is what it reports (the design its points come from).
  using Points = std::function<double(std::int64_t sample, std::size_t parameter)>;
  SampleDesign(SamplingMethod method, std::int64_t samples, std::size_t parameters, Points points);

  SamplingMethod method() const { return method_; }
  std::int64_t samples() const { return n_; }
  std::size_t parameters() const { return d_; }

  /// The deviate of (sample, parameter), in the open interval (0, 1).
  double uniform(std::int64_t sample, std::size_t parameter) const;
  /// LHS: the stratum (0 .. samples-1) of (sample, parameter). Other methods: floor(u N).
  std::int64_t stratum(std::int64_t sample, std::size_t parameter) const;

 private:
  SamplingMethod method_;
  std::uint64_t seed_;
  std::int64_t n_;
  std::size_t d_;
  std::vector<std::uint32_t> strata_;         // LHS: d_ rows of n_ strata
  std::vector<std::uint32_t> scramble_seed_;  // Sobol: one per dimension
  Points points_;                             // set: every deviate comes from it
};

}  // namespace icetraj::io
