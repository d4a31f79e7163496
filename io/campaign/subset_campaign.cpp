// monte_carlo.method: subset_simulation: Au & Beck's (2001) levels (io/analysis/subset_simulation)
// with the lane engine as the limit state. Each batch of points in standard normal space (a level's
// N points, then one Markov-chain step of all its chains) is mapped to the unit cube by u = Phi(z)
// and through the distributions (drawFrom) into the case, integrated as one lane-engine pass, and
// each trajectory's limit state is the signed distance of its crossing point to the target (with a
// criterion: the larger of that distance over the target's size and the criterion's margin).
//
// Rank 0 runs every level (under mpirun the other ranks have nothing to do); the batches are
// ordered by the algorithm, each trajectory's inputs depend on its point only, so the result is the
// same for any thread count and batch size.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "io/analysis/subset_simulation.hpp"
#include "io/campaign/detail/analysis.hpp"
#include "io/campaign/detail/lanes.hpp"
#include "io/campaign/detail/mpi.hpp"
#include "io/campaign/detail/output_folder.hpp"
#include "io/case/case_file.hpp"
#include "io/common/detail/json.hpp"
#include "io/common/files.hpp"
#include "io/outputs/outputs.hpp"
#include "kernel/error.hpp"

namespace icetraj::io::detail {

namespace {

/// One evaluated trajectory: its row, and where the algorithm made it.
struct Evaluated {
  SampleResult row;
  int level = 0;
  std::int64_t chain = 0, step = 0;
  double g = 0;
};

/// What the limit state of a subset campaign needs, and every trajectory it integrated.
class SubsetLimitState {
 public:
  SubsetLimitState(const Case& c, const CampaignOptions& opt, const CampaignSetup& setup)
      : c_(c), opt_(opt), setup_(setup), spec_(*c.monte_carlo->subset),
        frame_(c.stop.plane ? std::optional<PlaneFrame>(makePlaneFrame(*c.stop.plane)) : std::nullopt),
        dims_(c.model == kernel::Model::Dof3 ? 1 : 2) {
    ICETRAJ_CHECK(frame_.has_value(), "subset simulation without a stop plane (planAnalysis refuses it)");
    const auto it = std::find_if(c.targets.begin(), c.targets.end(), [&](const TargetSpec& t) { return t.name == spec_.target; });
    target_ = static_cast<std::size_t>(it - c.targets.begin());
    scale_ = targetScale(c.targets[target_], *frame_, dims_);
    budget_.where = where(c);
  }

  /// The batch integrated as one pass, g filled; its rows kept in evaluation order.
  void operator()(const SubsetBatch& b, std::vector<double>& g) {
    const auto first = static_cast<std::int64_t>(all_.size()), count = static_cast<std::int64_t>(b.count());
    if (!opt_.quiet && b.level != last_level_)
      std::fprintf(stderr, "icetraj: subset simulation level %d (%lld trajectories before it)\n", b.level,
                   static_cast<long long>(first));
    last_level_ = b.level;
    const std::size_t d = b.d;
    std::vector<double> u(b.z.size());
    // u = Phi(z), kept inside (0, 1): past z = 8.2 Phi rounds to 1, whose quantile is infinite.
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = std::clamp(normalCdf(b.z[k]), 0x1.0p-1000, 1.0 - 0x1.0p-53);
    const SampleDesign points(SamplingMethod::Random, first + count, d,
                              [&u, first, d](std::int64_t s, std::size_t j) { return u[static_cast<std::size_t>(s - first) * d + j]; });
    std::vector<SampleResult> out(static_cast<std::size_t>(count));
    const std::atomic<std::int64_t> no_limit{std::numeric_limits<std::int64_t>::max()};
    LaneJob job;
    job.count = count;
    job.sample_at = [first](std::int64_t pos) { return first + pos; };
    job.record = [](std::int64_t) { return false; };
    job.finished = [&](std::int64_t i, SampleResult&& r) { out[static_cast<std::size_t>(i - first)] = std::move(r); };
    job.after_finish = [] {};
    job.limit = &no_limit;
    job.trajectory_budget = &budget_;
    const LaneSetup lanes{setup_, points, frame_, dims_};
    const LaneStats st = runLanes(lanes, std::max<std::size_t>(1, std::min<std::size_t>(opt_.batch_size, b.count())), no_trajectories_, job);
    steps_ += st.steps;
    threads_ = st.threads;
    g.resize(b.count());
    for (std::size_t k = 0; k < b.count(); ++k) {
      g[k] = limitState(out[k]);
      all_.push_back({std::move(out[k]), b.level, b.chain[k], b.step[k], g[k]});
    }
  }

  std::vector<Evaluated>& evaluated() { return all_; }
  const std::optional<PlaneFrame>& frame() const { return frame_; }
  std::int64_t steps() const { return steps_; }
  int threads() const { return threads_; }

 private:
  /// g <= 0: the trajectory crosses the plane in the target (and meets the criterion). One that
  /// never reaches the plane (an impact, t_max, a failure) is infinitely far: +inf.
  double limitState(const SampleResult& r) const {
    if (r.status != kernel::Status::Crossed) return INFINITY;
    const double dist = targetSignedDistance(c_.targets[target_], *frame_, r.position, dims_);
    if (spec_.criterion.empty()) return dist;
    return std::max(dist / scale_, criterionMargin(c_, target_, spec_.criterion, r));
  }

  const Case& c_;
  const CampaignOptions& opt_;
  const CampaignSetup& setup_;
  const SubsetSpec& spec_;
  const std::optional<PlaneFrame> frame_;
  const int dims_;
  std::size_t target_ = 0;
  double scale_ = 1;
  TrajectoryBudget budget_;
  std::vector<Trajectory> no_trajectories_;
  std::vector<Evaluated> all_;
  std::int64_t steps_ = 0;
  int threads_ = 1;
  int last_level_ = -1;
};

/// samples.csv: every trajectory in evaluation order, the usual columns and then level, chain,
/// step and limit_state (m, or the combined margin with a criterion; inf when it never crossed).
std::string samplesText(const Case& c, const std::vector<Evaluated>& all) {
  std::vector<std::string> keys, names;
  for (const VarySpec& v : c.monte_carlo->vary) keys.push_back(v.key);
  for (const TargetSpec& t : c.targets) names.push_back(t.name);
  std::string text = samplesCsvHeader(keys, names) + ",level,chain,step,limit_state\n";
  char extra[96];
  for (const Evaluated& e : all) {
    std::snprintf(extra, sizeof extra, ",%d,%lld,%lld,%.17g", e.level, static_cast<long long>(e.chain),
                  static_cast<long long>(e.step), e.g);
    text += samplesCsvRow(e.row) + extra + "\n";
  }
  return text;
}

/// The footprint histogram of output.footprint_bins (the first repeated, or 0.25 ft), as the
/// ordinary campaign's.
Footprint footprintOf(const Case& c, const PlaneFrame& frame) {
  const std::size_t dims = c.model == kernel::Model::Dof3 ? 1 : 2;
  std::vector<double> bins = c.output.footprint_bins;
  if (bins.empty()) bins.assign(dims, 0.25 * 0.3048);
  bins.resize(dims, bins[0]);
  return Footprint(frame, bins, frame.origin);
}

/// summary.json's "subset_simulation" member.
Json subsetJson(const SubsetSpec& s, const SubsetResult& r) {
  Json j = Json::object();
  j["target"] = s.target;
  j["criterion"] = s.criterion.empty() ? Json(nullptr) : Json(s.criterion);
  j["limit_state"] = s.criterion.empty()
                         ? "signed distance (m) from the crossing point to the target, < 0 inside; inf without a crossing"
                         : "max(signed distance / target size, criterion margin); inf without a crossing";
  j["p0"] = s.p0;
  j["samples_per_level"] = s.samples_per_level;
  j["max_levels"] = s.max_levels;
  j["probability"] = jsonNumber(r.probability);
  j["cov"] = jsonNumber(r.cov);
  // A lognormal 95% band with the estimate's CoV (the estimator is a product of level fractions).
  const double sl = std::sqrt(std::log1p(r.cov * r.cov));
  j["ci95"] = Json::array({jsonNumber(r.probability * std::exp(-1.96 * sl)), jsonNumber(r.probability * std::exp(1.96 * sl))});
  j["reached"] = r.reached;
  j["trajectories"] = r.evaluations;
  // Plain Monte Carlo's samples for the same CoV: N = (1 - P) / (P CoV^2).
  j["plain_monte_carlo_samples_for_same_cov"] =
      jsonNumber(r.probability > 0 ? (1 - r.probability) / (r.probability * r.cov * r.cov) : INFINITY);
  j["levels"] = Json::array();
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    const SubsetLevel& l = r.levels[k];
    j["levels"].push_back({{"level", k}, {"threshold", jsonNumber(l.threshold)}, {"conditional_probability", jsonNumber(l.probability)},
                           {"acceptance", jsonNumber(l.acceptance)}, {"gamma", jsonNumber(l.gamma)},
                           {"cov", jsonNumber(l.cov)}, {"trajectories", l.evaluations}});
  }
  return j;
}

}  // namespace

CampaignResult runSubsetCampaign(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan,
                                 const CampaignSetup& setup) {
  const auto started = std::chrono::steady_clock::now();
  Comm comm(opt.distributed);
  CampaignResult res;
  res.varied_keys = designInputNames(c, plan);
  res.processes = comm.size();
  res.rank = comm.rank();
  res.samples_requested = plan.n;
  if (comm.rank() != 0) return res;
  std::optional<OutputFolder> folder;
  if (opt.write_outputs) {
    std::vector<SampleResult> none;
    folder.emplace(c, opt, plan);
    folder->prepare(none);
  }
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const SubsetSpec& spec = *c.monte_carlo->subset;
  SubsetOptions so;
  so.p0 = spec.p0;
  so.samples_per_level = spec.samples_per_level;
  so.max_levels = spec.max_levels;
  so.seed = plan.seed;
  SubsetLimitState limit(c, opt, setup);
  SubsetResult r;
  try {
    r = subsetSimulation(plan.varied, so, [&](const SubsetBatch& b, std::vector<double>& g) { limit(b, g); });
  } catch (const SubsetUnreachable& e) {
    throw InputError("monte_carlo.subset: " + std::string(e.what()) + ": too few trajectories cross the stop plane " +
                     "(the others, impacts or t_max, are infinitely far from the target); check stop.plane and " +
                     "integration.t_max, or raise samples_per_level (" + spec.loc.str() + ")");
  }
  // summary.json's tallies (counts, targets, footprint) are level 0's: plain Monte Carlo draws.
  CampaignTally tally(c.targets, footprintOf(c, *limit.frame()));
  for (const Evaluated& e : limit.evaluated())
    if (e.level == 0) tally.add(e.row);
  res.threads = limit.threads();
  res.particle_steps = limit.steps();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  RunInfo info;
  info.seed = plan.seed;
  info.wall_time_s = res.wall_time_s;
  info.threads = res.threads;
  info.processes = res.processes;
  info.samples_computed = r.evaluations;
  Json summary = Json::parse(summaryJson(c, caseToJson(c), tally, info));
  summary["subset_simulation"] = subsetJson(spec, r);
  res.summary_json = jsonText(summary);
  res.footprint = tally.footprint();
  if (folder) {
    folder->closeSamples();
    writeFileAtomic(folder->dir() / "samples.csv", samplesText(c, limit.evaluated()));
    if (res.footprint) writeFootprintCsv(folder->dir() / "footprint.csv", *res.footprint);
    writeFileAtomic(folder->dir() / "summary.json", res.summary_json);
    folder->finish(r.evaluations, false);
    if (c.output.plots && opt.plots) runPlots(c.output.dir, opt.quiet);
  }
  for (Evaluated& e : limit.evaluated())
    if (e.level == 0) res.samples.push_back(std::move(e.row));
  res.subset = CampaignResult::SubsetEstimate{spec.target, r.probability, r.cov, static_cast<int>(r.levels.size()), r.evaluations};
  return res;
}

}  // namespace icetraj::io::detail
