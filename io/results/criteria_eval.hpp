#pragma once
// Damage criteria on a campaign's results (docs/case_files.md "targets[].criteria"): whether a
// sample meets a criterion, its signed margin (the limit state a rare-event method drives), the
// flat list of (target, criterion) pairs that samples.csv and summary.json follow, their tallies,
// and the exceedance curves of kinetic energy and mass. Pure functions of SampleResults.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/case/case.hpp"
#include "io/results/results.hpp"

namespace icetraj::io {

/// The value of a criterion's quantity for one sample (SI; NaN where the sample has none, e.g. a
/// sample whose drawn inputs were invalid): kinetic_energy r.kinetic_energy; mass r.mass;
/// momentum r.mass |r.velocity|; speed |r.velocity| (airplane frame: the impact speed on the body).
double criterionValue(CriterionQuantity q, const SampleResult& r);

/**
 * The signed margin of one condition: its normalised violation, <= 0 when it holds.
 * For ">= a" and "> a": (a - x) / s; for "<= a" and "< a": (x - a) / s, with s = |a|, or 1 (SI
 * unit) when a = 0. So ">= 40 J" at 30 J gives +0.25 and at 50 J -0.25. A non-finite x gives +inf.
 */
double conditionMargin(const CriterionCondition& c, const SampleResult& r);

/**
 * The signed margin of a criterion on one sample: the largest conditionMargin of its conditions
 * (AND: the criterion holds when every condition does).
 *
 * Contract (the limit state g of a rare-event method, with the event {g <= 0}):
 * - criterionHolds(c, r) implies criterionMargin(c, r) <= 0, and a margin < 0 implies it holds;
 *   a margin of exactly 0 holds for >= and <=, not for > and <;
 * - dimensionless (each condition scaled by its threshold), continuous in the sample's state,
 *   +inf for a sample with a non-finite quantity (never meets it);
 * - a function of the criterion and r alone: it does not look at r.hits. The event "hit and
 *   criterion" is the target's hit and this margin; combine them as the caller sees fit
 *   (e.g. max(target distance scaled, margin)).
 * - Throws nothing; a criterion with no condition (which the parser refuses) gives -inf.
 */
double criterionMargin(const CriterionSpec& c, const SampleResult& r);

/// The criterion named `name` of the target named `target` (nullptr when either is missing).
const CriterionSpec* findCriterion(const std::vector<TargetSpec>& targets, std::string_view target, std::string_view name);

/// Whether every condition of the criterion holds for r (the op's comparison on criterionValue;
/// false for a non-finite value). Does not look at r.hits.
bool criterionHolds(const CriterionSpec& c, const SampleResult& r);

/// One (target, criterion) pair of a case, in case order (targets, then each one's criteria):
/// the order of SampleResult::criteria, of samples.csv's criterion columns and of summary.json.
struct CriterionColumn {
  std::size_t target = 0;     // index into the case's targets
  std::size_t criterion = 0;  // index into that target's criteria
  std::string name;           // "<target>.<criterion>": the samples.csv column
};

/// The pairs of a case's targets, in order (empty when no target has criteria).
std::vector<CriterionColumn> criterionColumns(const std::vector<TargetSpec>& targets);
/// Their column names.
std::vector<std::string> criterionColumnNames(const std::vector<TargetSpec>& targets);

/// SampleResult::criteria for r (whose r.hits are set): per pair, hit and criterion holds.
std::vector<std::uint8_t> criterionFlags(const std::vector<TargetSpec>& targets, const SampleResult& r);

/**
 * One point of an exceedance curve: x and, over the campaign's n samples,
 * exceed_hits = #{hit and X > x}; P(X > x and hit) = exceed_hits / n and
 * P(X > x | hit) = exceed_hits / hits.
 */
struct ExceedancePoint {
  double x = 0;
  std::int64_t exceed_hits = 0;
};

/**
 * The exceedance curve of a quantity over a target's hits: one point at each distinct finite
 * value of X among the hits, ascending, counting the hits with X strictly above it (the last
 * point's count is 0). Deterministic: a function of the multiset of values.
 */
std::vector<ExceedancePoint> exceedanceCurve(CriterionQuantity q, std::size_t target, const std::vector<SampleResult>& samples);

}  // namespace icetraj::io
