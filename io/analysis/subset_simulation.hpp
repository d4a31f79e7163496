#pragma once
// Rare-event probabilities by subset simulation (Au & Beck 2001), in standard normal space, as a
// pure algorithm: the limit state g(z) is a callback evaluated on batches of points, so that a
// campaign can integrate all of a step's trajectories at once. The event is g(z) <= 0.
//
// Level 0 is plain Monte Carlo with N points. Each level sorts its N points by g, sets the
// threshold b_j at the p0 quantile and keeps the N p0 best as seeds; each seed starts a Markov
// chain of 1/p0 states (modified Metropolis, component-wise, Au & Beck 2001 section 4) that stays
// in F_j = {g <= b_j}. Once a threshold reaches 0 the last level counts its points in {g <= 0}:
// P = p0^(m-1) P_m (Au & Beck 2001 eq 2, 17).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "kernel/error.hpp"

namespace icetraj::io {

struct SubsetOptions {
  double p0 = 0.1;                        // level probability, in (0, 0.5]; 1/p0 must be a whole number
  std::int64_t samples_per_level = 1000;  // N; N p0 must be a whole number
  int max_levels = 20;                    // levels including level 0
  std::uint64_t seed = 1;
  double proposal_width = 2;              // of the uniform component proposal, centred on the state
};

/// The points one call of the limit state evaluates: `count()` points of d standard normals
/// (z[k d + j]), each with the level, chain and step that made it (level 0: chain = the point's
/// index, step 0; level j > 0: chain c = the c-th best point of level j - 1, step 1 .. 1/p0 - 1).
struct SubsetBatch {
  int level = 0;
  std::size_t d = 0;
  std::vector<double> z;
  std::vector<std::int64_t> chain, step;
  std::size_t count() const { return chain.size(); }
};

/// Fills g (resized to batch.count()) with the limit state at the batch's points; g <= 0 is the
/// event. +inf is allowed (far from it); NaN is not.
using LimitStateBatch = std::function<void(const SubsetBatch& batch, std::vector<double>& g)>;

/// One level's population and what it says.
struct SubsetLevel {
  double threshold = 0;     // b_j (the last level: 0)
  double probability = 0;   // p_j: the fraction of the population in {g <= b_j}
  double acceptance = 0;    // moves accepted / moves proposed by the chains that made it (level 0: 1)
  double gamma = 0;         // the chains' correlation factor (Au & Beck 2001 eq 29; level 0: 0)
  double cov = 0;           // delta_j (Au & Beck 2001 eq 28)
  std::int64_t evaluations = 0;  // limit-state evaluations that made it
};

struct SubsetResult {
  double probability = 0;  // P = p_0 p_1 ... p_(m-1)
  double cov = 0;          // sqrt(sum delta_j^2): Au & Beck's estimate, levels taken as uncorrelated
  std::vector<SubsetLevel> levels;
  std::int64_t evaluations = 0;
  bool reached = false;    // a threshold reached 0 within max_levels (else P is an upper level's bound)
};

/// Thrown when a level has fewer than N p0 points with a finite limit state (its threshold would
/// be infinite): the event cannot be approached from there.
class SubsetUnreachable : public Error {
 public:
  using Error::Error;
};

/**
 * Runs subset simulation in d dimensions. Every random number comes from Philox keyed by
 * (seed, level, chain, step, dimension), and the chains of a level are advanced in lockstep, one
 * batch per step: the result depends on the seed only. Throws SubsetUnreachable when a level has
 * fewer than N p0 points with finite g, and InputError for options out of range.
 */
SubsetResult subsetSimulation(std::size_t d, const SubsetOptions& opt, const LimitStateBatch& g);

}  // namespace icetraj::io
