#pragma once
// What a campaign is before it runs (private to io/campaign/): the case as the options resolve
// it, its sample count, seed, chunks and stop rule, and which chunks each MPI rank integrates.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "io/campaign/campaign.hpp"

namespace icetraj::io::detail {

/// The case file, for messages: "cases/x.yaml".
std::string where(const Case& c);

/// The machine's physical memory in bytes (0 when unknown).
double physicalMemoryBytes();

/// monte_carlo.stop_when, evaluated on the in-order prefix at chunk boundaries.
struct StopRule {
  bool on = false;
  std::size_t target = 0;  // index into the case's targets
  double halfwidth = 0;
  std::int64_t min_samples = 0;
  /// stop_when.criterion: index into SampleResult::criteria (its (target, criterion) pair), so
  /// that the rule counts "hit and criterion"; -1: the target's hits.
  std::int64_t criterion = -1;
  /// What a row adds to the count the rule judges (0 or 1).
  std::int64_t counts(const SampleResult& r) const {
    return criterion < 0 ? r.hits.at(target) : r.criteria.at(static_cast<std::size_t>(criterion));
  }
  bool met(std::int64_t hits, std::int64_t n) const {
    return on && n >= min_samples && n > 0 && wilsonHalfWidth(hits, n) < halfwidth;
  }
};

/// A campaign's numbers, resolved from the case, and checked before any work starts.
struct CampaignPlan {
  std::int64_t n = 1;         // samples requested
  std::uint64_t seed = 0;
  SamplingMethod method = SamplingMethod::Random;
  std::string sampling;       // monte_carlo.sampling as written ("random" without monte_carlo)
  std::size_t varied = 0;     // design dimensions: monte_carlo.vary keys, then release.region's
  StopRule rule;
  // monte_carlo.sensitivity: sobol: a Saltelli design of sobol_base rows, n = sobol_base (varied + 2)
  std::int64_t sobol_base = 0;
  bool subset = false;        // monte_carlo.method: subset_simulation (runSubsetCampaign)
  std::int64_t chunk = 256;   // samples per chunk (chunkSize(n))
  std::int64_t chunks = 1;
  /// One past the last sample of chunk q.
  std::int64_t chunkEnd(std::int64_t q) const { return std::min(n, (q + 1) * chunk); }
};

/// The case with the options' overrides applied (--out, --samples, --seed).
Case resolvedCase(const Case& c, const CampaignOptions& opt);

/// The plan of a resolved case. Throws InputError for a sample count below 1 or past what the
/// machine's memory holds, a stop_when that names no target, or --resume without outputs.
CampaignPlan planCampaign(const Case& c, const CampaignOptions& opt);

/// The samples of [first, limit) that one rank integrates: chunk q goes to rank q mod ranks, and
/// the rank runs its chunks' samples as one list of positions (0 .. count()-1).
class ChunkShare {
 public:
  ChunkShare(const CampaignPlan& plan, int rank, int ranks, std::int64_t first, std::int64_t limit);
  int owner(std::int64_t chunk) const { return static_cast<int>(chunk % ranks_); }
  /// Whether sample i is integrated here (this rank's chunks, from first, before the limit).
  bool runsHere(std::int64_t i) const { return i >= first_ && i < limit_ && owner(i / chunk_) == rank_; }
  std::int64_t count() const { return count_; }
  /// The sample at a position (positions follow the samples' order).
  std::int64_t sampleAt(std::int64_t pos) const;
  /// This rank's chunks in order: index, first sample here (after `first`).
  struct Segment {
    std::int64_t chunk, start;
  };
  const std::vector<Segment>& segments() const { return segments_; }
  /// Samples of chunk q (one of this rank's) not finished yet.
  std::atomic<std::int32_t>& left(std::int64_t q) { return left_[static_cast<std::size_t>(q)]; }

 private:
  int rank_, ranks_;
  std::int64_t chunk_, first_, limit_;
  std::vector<Segment> segments_;
  std::vector<std::int64_t> positions_;  // per segment: its first position
  std::vector<std::atomic<std::int32_t>> left_;
  std::int64_t count_ = 0;
};

}  // namespace icetraj::io::detail
