#pragma once
// The analyses on a campaign (private to io/campaign/): monte_carlo.sensitivity: sobol (a
// Saltelli design run by the ordinary passes, its indices in summary.json) and
// monte_carlo.method: subset_simulation (levels of lane-engine passes). The estimators are
// io/analysis/'s; this is how a campaign feeds them.
//
// The damage criteria (targets[].criteria) in the analyses, in analysis_campaign.cpp:
// criterionIndicators (one more Sobol output per criterion), targetHasCriterion
// (monte_carlo.subset.criterion's check) and criterionMargin (the subset limit state's margin).
#include <optional>
#include <string>
#include <vector>

#include "io/campaign/detail/plan.hpp"
#include "io/campaign/sampling.hpp"
#include "io/results/results.hpp"
#include "io/results/tally.hpp"

namespace icetraj::io::detail {

struct CampaignRun;

/// The analysis part of the plan: the Saltelli design's rows (n = N (d + 2)), subset
/// simulation's checks. InputError naming the key and line for fewer than 2 design dimensions
/// (sensitivity) or none (subset simulation).
void planAnalysis(const Case& c, const CampaignOptions& opt, CampaignPlan& plan);

/// The campaign's design: the plan's method, or with a sensitivity analysis the Saltelli rows
/// over a 2d-dimensional design of that method.
SampleDesign campaignDesign(const CampaignPlan& plan);

/// The names of the design's inputs: the varied keys, then any further dimension as "u<j>".
std::vector<std::string> designInputNames(const Case& c, const CampaignPlan& plan);

/// summary.json's text with the "sensitivity" member added (when the plan has one).
std::string withSensitivity(const CampaignRun& run, const std::string& summary_json);

/// Signed distance (m) from a point on the stop plane to a target: < 0 inside, > 0 outside, 0 on
/// its edge; as targetContains, only the e1 coordinate counts when dims is 1.
double targetSignedDistance(const TargetSpec& t, const PlaneFrame& frame, const Vec3& p, int dims);

/// A size of the target (m) that the limit state divides the distance by when it combines it
/// with a criterion's margin: a circle's radius, half a rectangle's smaller side, half a
/// polygon's smaller in-plane extent.
double targetScale(const TargetSpec& t, const PlaneFrame& frame, int dims);

/// One Sobol output per criterion of each target (samples.csv's `<target>.<criterion>`), the
/// indicator of "hit and criterion holds" per row.
struct NamedOutput {
  std::string name;
  std::vector<double> values;  // one per row; NaN: no value for that row
};
std::vector<NamedOutput> criterionIndicators(const Case& c, const std::vector<SampleResult>& rows);

/// Whether target `target` has a criterion of that name (planAnalysis refuses
/// monte_carlo.subset.criterion otherwise).
bool targetHasCriterion(const Case& c, std::size_t target, const std::string& criterion);

/// The signed margin of criterion `criterion` of target `target` for a result, <= 0 when it
/// holds, of order 1 (criteria_eval.hpp: (E_min - E) / E_min for "kinetic_energy >= E_min").
double criterionMargin(const Case& c, std::size_t target, const std::string& criterion, const SampleResult& r);

/// Runs icetraj-plot on an output folder (a warning when it fails; campaign_outputs.cpp).
void runPlots(const std::string& dir, bool quiet);

/// monte_carlo.method: subset_simulation, its levels on rank 0, samples.csv written as each batch
/// is done and --resume replaying the kept rows (subset_campaign.cpp).
CampaignResult runSubsetCampaign(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan,
                                 const CampaignSetup& setup);

}  // namespace icetraj::io::detail
