// runCampaign: a campaign as its steps. The steps' state is a detail::CampaignRun; its parts
// live in files named for them: campaign_plan.cpp (the plan, the chunks of each rank),
// campaign_setup.cpp (flowfield, tables, integrator, drawing samples), output_folder.cpp and
// checkpoint.cpp (the folder, its lock, resume), lanes.cpp (the lane engine), passes.cpp
// (replays, the main pass, the gather), campaign_outputs.cpp (the files at the end), mpi.cpp.
#include "io/campaign/campaign.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>

#include "io/campaign/detail/analysis.hpp"
#include "io/campaign/detail/campaign_run.hpp"
#include "io/common/files.hpp"
#include "io/results/criteria_eval.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

std::int64_t chunkSize(std::int64_t n) { return std::max<std::int64_t>(256, std::min<std::int64_t>(8192, n / 16 + 1)); }

double wilsonHalfWidth(std::int64_t hits, std::int64_t n) {
  const Interval ci = wilson95(hits, n);
  return 0.5 * (ci.hi - ci.lo);
}

namespace detail {

CampaignRun::CampaignRun(const Case& c_, const CampaignOptions& opt_, const CampaignPlan& plan_,
                         const CampaignSetup& setup_)
    : c(c_), opt(opt_), plan(plan_), setup(setup_), design(campaignDesign(plan)),
      started(std::chrono::steady_clock::now()),
      frame(c.stop.plane ? std::optional<PlaneFrame>(makePlaneFrame(*c.stop.plane)) : std::nullopt),
      dims(c.model == kernel::Model::Dof3 ? 1 : 2), lanes{setup, design, frame, dims}, comm(opt.distributed),
      root(comm.rank() == 0),
      n_traj(root ? std::min<std::int64_t>(plan.n, std::max(0, c.output.trajectories)) : 0),
      batch(std::max<std::size_t>(1, std::min<std::size_t>(opt.batch_size, static_cast<std::size_t>(plan.n)))),
      limit(plan.n) {
  if (c.monte_carlo)
    for (const auto& v : c.monte_carlo->vary) res.varied_keys.push_back(v.key);
  res.samples.resize(static_cast<std::size_t>(plan.n));
  res.trajectories.resize(static_cast<std::size_t>(n_traj));
  for (std::int64_t k = 0; k < n_traj; ++k) res.trajectories[static_cast<std::size_t>(k)].sample = k;
  res.samples_requested = plan.n;
  res.processes = comm.size();
  res.rank = comm.rank();
  res.chunk = plan.chunk;
  // The recorded trajectories stay in memory until the outputs are written: a budget, so that
  // asking for too many ends in an error naming output.trajectories, not in the machine running
  // out of memory (an up-front bound would be t_max / dt points each, far more than most take).
  trajectory_budget.limit_bytes =
      opt.trajectory_memory_limit > 0 ? opt.trajectory_memory_limit : 0.25 * physicalMemoryBytes();
  trajectory_budget.asked = n_traj;
  trajectory_budget.where = where(c);
}

namespace {

/// Rank 0 prepares the output folder (or reads the rows a resume keeps); every rank learns how
/// it went and how many rows were kept, and rethrows rank 0's error.
void prepareOutputFolder(CampaignRun& run) {
  run.kept = prepareOnRoot(run.comm, run.root && run.opt.write_outputs, [&run] {
    run.folder.emplace(run.c, run.opt, run.plan);
    return run.folder->prepare(run.res.samples);
  });
  run.res.resumed_from = run.kept;
}

/// The stop rule over the kept rows (rank 0): where an uninterrupted run would be now. A kept
/// prefix that goes on past where stop_when stopped the campaign is refused.
void resumeStopRule(CampaignRun& run) {
  const CampaignPlan& plan = run.plan;
  if (run.root) {
    for (std::int64_t i = 0; i < run.kept; ++i) {
      if (plan.rule.on) run.stop_hits += plan.rule.counts(run.res.samples[static_cast<std::size_t>(i)]);
      const std::int64_t b = i + 1;
      if ((b % plan.chunk == 0 || b == plan.n) && plan.rule.met(run.stop_hits, b)) {
        if (b != run.kept)
          throw Error("cannot resume " + run.c.output.dir + ": samples.csv goes on past sample " + std::to_string(b) +
                      ", where monte_carlo.stop_when stopped the campaign");
        run.limit = b;
        run.res.stopped_early = b < plan.n;
      }
    }
    run.written = run.kept;
  }
  if (run.comm.on()) {
    std::int64_t l = run.limit.load();
    run.comm.bcast(&l, sizeof l);
    run.limit = l;
  }
}

/// This rank's chunks of the samples still to do, and its threads.
void shareTheWork(CampaignRun& run) {
  const std::int64_t first = std::min(run.kept, run.limit.load());
  run.share.emplace(run.plan, run.comm.rank(), run.comm.size(), first, run.limit.load());
  if (run.opt.threads > 0) omp_set_num_threads(run.opt.threads);
  run.threads = omp_get_max_threads();  // what a parallel region gets (also when no work is left)
}

/// What the passes leave in the result: the rows of the campaign (rank 0), the threads, the
/// steps, the time, and the final progress line.
void settleResult(CampaignRun& run) {
  CampaignResult& res = run.res;
  res.threads = run.threads;
  res.particle_steps = run.steps;
  if (!run.root) {
    res.samples.clear();
    res.samples.shrink_to_fit();
  } else {
    const std::int64_t rows = run.limit.load();
    res.samples.resize(static_cast<std::size_t>(rows));
    if (static_cast<std::int64_t>(res.trajectories.size()) > rows) res.trajectories.resize(static_cast<std::size_t>(rows));
    if (run.plan.rule.on) res.stop_ci_halfwidth = wilsonHalfWidth(run.stop_hits, rows);
    char note[200] = "";
    std::string judged = run.plan.rule.on ? run.c.targets[run.plan.rule.target].name : std::string();
    if (run.plan.rule.criterion >= 0) judged = criterionColumnNames(run.c.targets)[std::size_t(run.plan.rule.criterion)];
    if (res.stopped_early)
      std::snprintf(note, sizeof note, "stopped early: %s 95%% half-width %.4g < %.4g", judged.c_str(),
                    res.stop_ci_halfwidth, run.plan.rule.halfwidth);
    run.progress->update(rows, true, res.stopped_early ? note : nullptr);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - run.started).count();
}

}  // namespace
}  // namespace detail

CampaignResult runCampaign(const Case& c0, const CampaignOptions& opt) {
  using namespace detail;
  const Case c = resolvedCase(c0, opt);
  const CampaignPlan plan = planCampaign(c, opt);
  // The load line once: rank 0 prints it (every rank loads the flowfield), --quiet none.
  const CampaignSetup setup(c, !opt.quiet && MpiEnvironment::launcherRank() == 0);
  if (plan.subset) return runSubsetCampaign(c, opt, plan, setup);  // its levels, not one pass
  CampaignRun run(c, opt, plan, setup);
  prepareOutputFolder(run);
  resumeStopRule(run);
  shareTheWork(run);
  try {
    replayTrajectories(run);
    runMainPass(run);
    settleResult(run);
    if (run.folder)
      writeOutputs(run);
    else if (run.root && opt.summary_in_memory)
      summarizeInMemory(run);
  } catch (const WriteError& e) {
    // The checkpoint and the rows before it stay valid: the run can go on once there is room.
    throw WriteError(std::string(e.what()) + "; once there is room, --resume completes the campaign from the rows " +
                     "written so far");
  }
  return std::move(run.res);
}

}  // namespace icetraj::io
