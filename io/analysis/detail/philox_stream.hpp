#pragma once
// The analysis estimators' random numbers (private to io/analysis/; not installed): Philox4x64 keyed by
// (seed, stream), counted by what the number is for, so that a result depends on the seed only.
#include <Random123/philox.h>

#include <array>
#include <cstdint>

namespace icetraj::io::detail {

// Streams of the analysis estimators (the campaign's own are in io/campaign/sampling.cpp).
inline constexpr std::uint64_t kBootstrapStream = 0x1CE7AA15E0ULL;
inline constexpr std::uint64_t kSubsetStream = 0x1CE7AA15E1ULL;

/// Four 64-bit words for the counter (c0, c1, c2, c3) of (seed, stream).
inline std::array<std::uint64_t, 4> philoxWords(std::uint64_t seed, std::uint64_t stream, std::uint64_t c0,
                                                std::uint64_t c1, std::uint64_t c2, std::uint64_t c3) {
  r123::Philox4x64 rng;
  const r123::Philox4x64::ctr_type ctr = {{c0, c1, c2, c3}};
  const r123::Philox4x64::key_type key = {{seed, stream}};
  const auto r = rng(ctr, key);
  return {r[0], r[1], r[2], r[3]};
}

/// A 64-bit word as a deviate in the open interval (0, 1) (53 bits, offset by half an ulp).
inline double unitOpen(std::uint64_t w) { return (static_cast<double>(w >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace icetraj::io::detail
