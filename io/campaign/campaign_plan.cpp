#include "io/campaign/detail/plan.hpp"

#include <unistd.h>

#include <algorithm>

#include "io/results/criteria_eval.hpp"
#include "io/campaign/detail/analysis.hpp"
#include "kernel/error.hpp"

namespace icetraj::io::detail {

std::string where(const Case& c) { return c.loc.str(); }

double physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0;
}

Case resolvedCase(const Case& c0, const CampaignOptions& opt) {
  Case c = c0;
  if (opt.out_dir) c.output.dir = *opt.out_dir;
  if (opt.samples || opt.seed) {
    if (!c.monte_carlo) c.monte_carlo = MonteCarloSpec{};
    if (opt.samples) c.monte_carlo->samples = *opt.samples;
    if (opt.seed) c.monte_carlo->seed = *opt.seed;
  }
  return c;
}

namespace {

StopRule stopRuleOf(const Case& c) {
  if (!c.monte_carlo || !c.monte_carlo->stop_when) return {};
  const StopWhenSpec& sw = *c.monte_carlo->stop_when;
  const auto it = std::find_if(c.targets.begin(), c.targets.end(), [&](const TargetSpec& t) { return t.name == sw.target; });
  if (it == c.targets.end())
    throw InputError("monte_carlo.stop_when.target: no target is named \"" + sw.target + "\" (" + where(c) + ")");
  if (!(sw.ci_halfwidth > 0 && sw.ci_halfwidth <= 0.5))
    throw InputError("monte_carlo.stop_when.ci_halfwidth must be in (0, 0.5] (" + where(c) + ")");
  StopRule rule{true, static_cast<std::size_t>(it - c.targets.begin()), sw.ci_halfwidth, sw.min_samples};
  if (!sw.criterion.empty()) {
    const std::vector<CriterionColumn> cols = criterionColumns(c.targets);
    const auto col = std::find_if(cols.begin(), cols.end(), [&](const CriterionColumn& k) {
      return k.target == rule.target && c.targets[k.target].criteria[k.criterion].name == sw.criterion;
    });
    if (col == cols.end())
      throw InputError("monte_carlo.stop_when.criterion: target \"" + sw.target + "\" has no criterion named \"" +
                       sw.criterion + "\" (" + where(c) + ")");
    rule.criterion = col - cols.begin();
  }
  return rule;
}

/// Every result is kept until the tallies: refuses a count that memory cannot hold.
void checkResultsFitInMemory(const Case& c, const CampaignPlan& plan) {
  const double per_sample = double(sizeof(SampleResult)) + 8.0 * double(plan.varied) + double(c.targets.size()) +
                            double(criterionColumns(c.targets).size()) + 32.0;
  const double memory = physicalMemoryBytes();
  if (memory > 0 && double(plan.n) * per_sample > 0.8 * memory)
    throw InputError("monte_carlo.samples: " + std::to_string(plan.n) + " samples need about " +
                     std::to_string(static_cast<long long>(double(plan.n) * per_sample / 1e9)) +
                     " GB for their results, more than this machine's " +
                     std::to_string(static_cast<long long>(memory / 1e9)) + " GB (" + where(c) + ")");
}

}  // namespace

CampaignPlan planCampaign(const Case& c, const CampaignOptions& opt) {
  CampaignPlan p;
  const auto& mc = c.monte_carlo;
  p.method = mc ? samplingMethod(mc->sampling) : SamplingMethod::Random;
  p.sampling = mc ? mc->sampling : "random";
  p.n = mc ? mc->samples : 1;
  if (p.n < 1) throw InputError("monte_carlo.samples must be >= 1");
  p.seed = mc ? mc->seed : 0;
  // The release region's deviates are design dimensions after the varied keys' (campaign_setup.cpp).
  p.varied = (mc ? mc->vary.size() : 0) + (c.release.region ? regionDimensions(*c.release.region) : 0);
  p.rule = stopRuleOf(c);
  planAnalysis(c, opt, p);  // sensitivity, subset simulation (analysis_campaign.cpp)
  if (opt.resume && !opt.write_outputs) throw InputError("--resume needs the outputs of the run it completes");
  checkResultsFitInMemory(c, p);
  p.chunk = chunkSize(p.n);
  p.chunks = (p.n + p.chunk - 1) / p.chunk;
  return p;
}

ChunkShare::ChunkShare(const CampaignPlan& plan, int rank, int ranks, std::int64_t first, std::int64_t limit)
    : rank_(rank), ranks_(ranks), chunk_(plan.chunk), first_(first), limit_(limit),
      left_(static_cast<std::size_t>(plan.chunks)) {
  for (std::int64_t q = first / chunk_; q * chunk_ < limit; ++q) {
    if (owner(q) != rank) continue;
    const std::int64_t a = std::max(first, q * chunk_), e = std::min(limit, plan.chunkEnd(q));
    if (a >= e) continue;
    segments_.push_back({q, a});
    positions_.push_back(count_);
    left(q) = static_cast<std::int32_t>(e - a);
    count_ += e - a;
  }
}

std::int64_t ChunkShare::sampleAt(std::int64_t pos) const {
  const auto k = static_cast<std::size_t>(std::upper_bound(positions_.begin(), positions_.end(), pos) - positions_.begin() - 1);
  return segments_[k].start + (pos - positions_[k]);
}

}  // namespace icetraj::io::detail
