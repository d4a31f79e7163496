// monte_carlo.method: subset_simulation: Au & Beck's (2001) levels (io/analysis/subset_simulation)
// with the lane engine as the limit state. Each batch of points in standard normal space (a level's
// N points, then one Markov-chain step of all its chains) is mapped to the unit cube by u = Phi(z)
// and through the distributions (drawFrom) into the case, integrated as one lane-engine pass, and
// each trajectory's limit state is the signed distance of its crossing point to the target (with a
// criterion: the larger of that distance over the target's size and the criterion's margin).
//
// Under mpirun every rank runs the levels and integrates its part of each batch, rank 0 gathers
// the rows and sends every rank their limit states; the batches are ordered by the algorithm, each
// trajectory's inputs depend on its point only, so the result is the same for any thread count,
// batch size and rank count. samples.csv and checkpoint.json follow each batch, and --resume
// replays the algorithm, taking the trajectories samples.csv kept from it.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <span>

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

/// Where the algorithm made a trajectory, and its limit state: samples.csv's further columns.
struct Made {
  int level = 0;
  std::int64_t chain = 0, step = 0;
  double g = 0;
};

/// samples.csv's columns after `reason`: level, chain, step and limit_state (m, or the combined
/// margin with a criterion; inf when it never crossed).
const std::vector<std::string> kSubsetColumns{"level", "chain", "step", "limit_state"};

/// A row's fields of kSubsetColumns, each after its comma.
std::string subsetFields(const Made& m) {
  char text[96];
  std::snprintf(text, sizeof text, ",%d,%lld,%lld,%.17g", m.level, static_cast<long long>(m.chain),
                static_cast<long long>(m.step), m.g);
  return text;
}

/// What a subset campaign's limit state needs, and every trajectory it integrated, in evaluation
/// order. Every rank runs the algorithm; each batch's trajectories still to do are shared out in
/// contiguous parts, one per rank, gathered on rank 0, which computes their g and sends it to
/// every rank, so that all follow the same chains. On rank 0 with an output folder each batch's
/// rows go to samples.csv as it is done, then the checkpoint; a resume replays the algorithm, whose
/// batches come in the same order with the same points (Philox streams keyed by seed, level,
/// chain, step, input), and takes the trajectories of the rows samples.csv kept instead of
/// integrating them again.
class SubsetLimitState {
 public:
  /// kept: the rows a resume kept (rank 0), of kept_count (every rank).
  SubsetLimitState(const Case& c, const CampaignOptions& opt, const CampaignSetup& setup, Comm& comm,
                   OutputFolder* folder, std::vector<SampleResult> kept, std::int64_t kept_count)
      : c_(c), opt_(opt), setup_(setup), spec_(*c.monte_carlo->subset),
        frame_(c.stop.plane ? std::optional<PlaneFrame>(makePlaneFrame(*c.stop.plane)) : std::nullopt),
        dims_(c.model == kernel::Model::Dof3 ? 1 : 2), comm_(comm), root_(comm.rank() == 0), folder_(folder),
        kept_(std::move(kept)), kept_count_(static_cast<std::size_t>(kept_count)),
        threads_(omp_get_max_threads()) {  // (what a pass gets, also when a resume leaves none to run)
    ICETRAJ_CHECK(frame_.has_value(), "subset simulation without a stop plane (planAnalysis refuses it)");
    const auto it = std::find_if(c.targets.begin(), c.targets.end(), [&](const TargetSpec& t) { return t.name == spec_.target; });
    target_ = static_cast<std::size_t>(it - c.targets.begin());
    scale_ = targetScale(c.targets[target_], *frame_, dims_);
    budget_.where = where(c);
  }

  /// The batch's g: its kept rows replayed, the others integrated (this rank's part) and, on
  /// rank 0, gathered and written.
  void operator()(const SubsetBatch& b, std::vector<double>& g) {
    const std::size_t first = made_.size(), count = b.count();
    if (!opt_.quiet && root_ && b.level != last_level_)
      std::fprintf(stderr, "icetraj: subset simulation level %d (%zu trajectories before it)\n", b.level, first);
    last_level_ = b.level;
    const std::size_t replayed = std::min(count, kept_count_ > first ? kept_count_ - first : 0);
    g.assign(count, 0);
    if (root_)
      for (std::size_t k = 0; k < replayed; ++k) g[k] = replay(b, k);
    // This rank's part of the rest: [lo, hi) of the batch.
    const std::size_t todo = count - replayed, r = static_cast<std::size_t>(comm_.rank()), n = static_cast<std::size_t>(comm_.size());
    const std::size_t lo = replayed + todo * r / n, hi = replayed + todo * (r + 1) / n;
    std::vector<SampleResult> mine = integrate(b, first, lo, hi);
    if (root_) {
      gather(first + count, mine);
      for (std::size_t k = replayed; k < count; ++k) g[k] = limitState(rows_[first + k]);
    } else {
      comm_.isend(packChunk(static_cast<std::int64_t>(first), mine), 0, kTagChunk);
      comm_.waitAll();
    }
    if (comm_.on()) comm_.bcast(g.data(), static_cast<int>(count * sizeof(double)));
    for (std::size_t k = 0; k < count; ++k) made_.push_back({b.level, b.chain[k], b.step[k], g[k]});
    if (folder_ && replayed < count) record(first + replayed);
  }

  /// Throws when samples.csv kept more rows than the algorithm made (another run's, or edited).
  void checkEveryKeptRowReplayed() const {
    if (kept_count_ > made_.size())
      throw Error("cannot resume " + c_.output.dir + ": samples.csv has " + std::to_string(kept_count_) +
                  " rows, this subset simulation makes " + std::to_string(made_.size()) + "; run without --resume to start over");
  }

  /// Every trajectory's row (rank 0; the other ranks hold none).
  std::vector<SampleResult>& rows() { return rows_; }
  const std::vector<Made>& made() const { return made_; }
  std::int64_t kept() const { return static_cast<std::int64_t>(kept_count_); }
  const std::optional<PlaneFrame>& frame() const { return frame_; }
  /// This rank's particle steps.
  std::int64_t steps() const { return steps_; }
  int threads() const { return threads_; }

 private:
  /// Batch point k's g from the kept row of its evaluation index (rank 0): it must have been
  /// made where the replay makes it.
  double replay(const SubsetBatch& b, std::size_t k) {
    const std::size_t i = rows_.size();
    const std::vector<std::string>& f = folder_->keptExtra()[i];
    const Made m{b.level, b.chain[k], b.step[k], 0};
    char* end = nullptr;
    const double g = std::strtod(f[3].c_str(), &end);
    if (f[0] != std::to_string(m.level) || f[1] != std::to_string(m.chain) || f[2] != std::to_string(m.step) || end == f[3].c_str() || *end)
      throw Error("cannot resume " + c_.output.dir + ": samples.csv row " + std::to_string(i) + " says level " + f[0] + ", chain " +
                  f[1] + ", step " + f[2] + ", limit_state " + f[3] + "; the replay is at level " + std::to_string(m.level) +
                  ", chain " + std::to_string(m.chain) + ", step " + std::to_string(m.step) + "; run without --resume to start over");
    rows_.push_back(std::move(kept_[i]));
    return g;
  }

  /// Batch points [lo, hi) integrated as one lane-engine pass (sample first + k for point k).
  std::vector<SampleResult> integrate(const SubsetBatch& b, std::size_t first, std::size_t lo, std::size_t hi) {
    std::vector<SampleResult> out(hi - lo);
    if (hi == lo) return out;
    const std::size_t d = b.d;
    std::vector<double> u(b.z.size());
    // u = Phi(z), kept inside (0, 1): past z = 8.2 Phi rounds to 1, whose quantile is infinite.
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = std::clamp(normalCdf(b.z[k]), 0x1.0p-1000, 1.0 - 0x1.0p-53);
    const auto f = static_cast<std::int64_t>(first), at = static_cast<std::int64_t>(first + lo);
    const SampleDesign points(SamplingMethod::Random, f + static_cast<std::int64_t>(b.count()), d,
                              [&u, f, d](std::int64_t s, std::size_t j) { return u[static_cast<std::size_t>(s - f) * d + j]; });
    const std::atomic<std::int64_t> no_limit{std::numeric_limits<std::int64_t>::max()};
    LaneJob job;
    job.count = static_cast<std::int64_t>(hi - lo);
    job.sample_at = [at](std::int64_t pos) { return at + pos; };
    job.record = [](std::int64_t) { return false; };
    job.finished = [&](std::int64_t i, SampleResult&& r) { out[static_cast<std::size_t>(i - at)] = std::move(r); };
    job.after_finish = [] {};
    job.limit = &no_limit;
    job.trajectory_budget = &budget_;
    const LaneSetup lanes{setup_, points, frame_, dims_};
    const LaneStats st = runLanes(lanes, std::max<std::size_t>(1, std::min<std::size_t>(opt_.batch_size, hi - lo)), no_trajectories_, job);
    steps_ += st.steps;
    threads_ = st.threads;
    return out;
  }

  /// Rank 0: its own part and every other rank's into rows_[sample], rows_ grown to `end`.
  void gather(std::size_t end, std::vector<SampleResult>& mine) {
    rows_.resize(end);
    for (SampleResult& r : mine) rows_[static_cast<std::size_t>(r.sample)] = std::move(r);
    for (int k = 1; k < comm_.size(); ++k) unpackChunk(comm_.recv(comm_.probe(Comm::anySource(), kTagChunk)), rows_);
  }

  /// Rows [from, end) to samples.csv, then the checkpoint that counts them.
  void record(std::size_t from) {
    std::vector<std::string> fields;
    for (std::size_t i = from; i < made_.size(); ++i) fields.push_back(subsetFields(made_[i]));
    folder_->append(std::span<const SampleResult>(rows_).subspan(from), fields);
    folder_->checkpoint(static_cast<std::int64_t>(rows_.size()), false);
  }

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
  Comm& comm_;
  const bool root_;
  OutputFolder* folder_;            // none: no outputs, or not rank 0
  std::vector<SampleResult> kept_;  // the rows a resume kept (rank 0; moved into rows_ as replayed)
  std::size_t kept_count_;          // how many (every rank)
  std::size_t target_ = 0;
  double scale_ = 1;
  TrajectoryBudget budget_;
  std::vector<Trajectory> no_trajectories_;
  std::vector<SampleResult> rows_;
  std::vector<Made> made_;
  std::int64_t steps_ = 0;
  int threads_;
  int last_level_ = -1;
};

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

/// The levels of Au & Beck's algorithm, each batch through the limit state.
SubsetResult runLevels(const Case& c, const CampaignPlan& plan, SubsetLimitState& limit) {
  const SubsetSpec& spec = *c.monte_carlo->subset;
  SubsetOptions so;
  so.p0 = spec.p0;
  so.samples_per_level = spec.samples_per_level;
  so.max_levels = spec.max_levels;
  so.seed = plan.seed;
  try {
    SubsetResult r = subsetSimulation(plan.varied, so, [&](const SubsetBatch& b, std::vector<double>& g) { limit(b, g); });
    limit.checkEveryKeptRowReplayed();
    return r;
  } catch (const SubsetUnreachable& e) {
    throw InputError("monte_carlo.subset: " + std::string(e.what()) + ": too few trajectories cross the stop plane " +
                     "(the others, impacts or t_max, are infinitely far from the target); check stop.plane and " +
                     "integration.t_max, or raise samples_per_level (" + spec.loc.str() + ")");
  }
}

/// summary.json (its tallies are level 0's: plain Monte Carlo draws) and the footprint in res.
void summarize(const Case& c, const CampaignPlan& plan, SubsetLimitState& limit, const SubsetResult& r,
               CampaignResult& res) {
  CampaignTally tally(c.targets, footprintOf(c, *limit.frame()));
  for (std::size_t i = 0; i < limit.rows().size(); ++i)
    if (limit.made()[i].level == 0) tally.add(limit.rows()[i]);
  RunInfo info;
  info.seed = plan.seed;
  info.wall_time_s = res.wall_time_s;
  info.threads = res.threads;
  info.processes = res.processes;
  info.samples_computed = r.evaluations - limit.kept();
  Json summary = Json::parse(summaryJson(c, caseToJson(c), tally, info));
  summary["subset_simulation"] = subsetJson(*c.monte_carlo->subset, r);
  res.summary_json = jsonText(summary);
  res.footprint = tally.footprint();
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
  // samples.csv grows by each batch (checkpointed); --resume keeps its rows for the replay.
  std::optional<OutputFolder> folder;
  std::vector<SampleResult> kept;
  res.resumed_from = prepareOnRoot(comm, comm.rank() == 0 && opt.write_outputs, [&] {
    folder.emplace(c, opt, plan, kSubsetColumns);
    return folder->prepare(kept);
  });
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  SubsetLimitState limit(c, opt, setup, comm, folder ? &*folder : nullptr, std::move(kept), res.resumed_from);
  try {
    const SubsetResult r = runLevels(c, plan, limit);
    res.threads = limit.threads();
    res.particle_steps = comm.on() ? comm.sumToRoot(limit.steps()) : limit.steps();
    if (comm.rank() != 0) return res;  // (rank 0 holds the rows and writes the outputs)
    res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    summarize(c, plan, limit, r, res);
    if (folder) {
      folder->closeSamples();
      if (res.footprint) writeFootprintCsv(folder->dir() / "footprint.csv", *res.footprint);
      writeFileAtomic(folder->dir() / "summary.json", res.summary_json);
      folder->finish(static_cast<std::int64_t>(limit.rows().size()), false);
      if (c.output.plots && opt.plots) runPlots(c.output.dir, opt.quiet);
    }
    res.subset = CampaignResult::SubsetEstimate{c.monte_carlo->subset->target, r.probability, r.cov,
                                                static_cast<int>(r.levels.size()), r.evaluations};
  } catch (const WriteError& e) {
    // The checkpoint and the rows before it stay valid: the run can go on once there is room.
    throw WriteError(std::string(e.what()) + "; once there is room, --resume completes the campaign from the rows " +
                     "written so far");
  }
  for (std::size_t i = 0; i < limit.rows().size(); ++i)
    if (limit.made()[i].level == 0) res.samples.push_back(std::move(limit.rows()[i]));
  return res;
}

}  // namespace icetraj::io::detail
