#pragma once
// Monte Carlo inputs: a counter-based stream (Random123 Philox) keyed by (seed, parameter) and
// counted by sample index, so sample i gets the same inputs whatever the thread count, batch
// size or number of processes (STYLE.md: one stream per sample, as pbrt-v4's SetSequence).
#include <cstdint>

#include "io/case.hpp"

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

}  // namespace icetraj::io
