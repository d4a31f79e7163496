#pragma once
// The state of one runCampaign call that its steps share (private to io/campaign/): the plan,
// the lanes, the communicator, the results so far, the output folder and the stop rule's
// position. campaign.cpp runs the steps; passes.cpp and campaign_outputs.cpp hold the big ones.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>

#include "io/campaign/campaign.hpp"
#include "io/campaign/detail/lanes.hpp"
#include "io/campaign/detail/mpi.hpp"
#include "io/campaign/detail/output_folder.hpp"
#include "io/campaign/detail/plan.hpp"
#include "io/campaign/detail/progress.hpp"
#include "io/campaign/sampling.hpp"
#include "io/results/tally.hpp"

namespace icetraj::io::detail {

struct CampaignRun {
  CampaignRun(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan, const CampaignSetup& setup);

  const Case& c;
  const CampaignOptions& opt;
  const CampaignPlan& plan;
  const CampaignSetup& setup;
  const SampleDesign design;
  const std::chrono::steady_clock::time_point started;
  const std::optional<PlaneFrame> frame;  // the stop plane's
  const int dims;                         // of the footprint: 1 for 3-DOF cases, else 2
  const LaneSetup lanes;
  Comm comm;
  const bool root;             // rank 0: gathers the rows and writes every output
  const std::int64_t n_traj;   // trajectories recorded (rank 0)
  const std::size_t batch;     // lanes per thread
  CampaignResult res;
  TrajectoryBudget trajectory_budget;
  std::optional<OutputFolder> folder;  // rank 0, when it writes outputs
  std::int64_t kept = 0;               // rows an interrupted run kept (--resume)
  // Rank 0's position in the in-order prefix: rows written, and what the stop rule counts in them
  // (the stop target's hits, or its hits that meet the stop criterion: StopRule::counts).
  std::int64_t written = 0, stop_hits = 0;
  std::atomic<std::int64_t> limit;     // samples from here on are not part of the campaign
  std::optional<ChunkShare> share;     // the samples this rank integrates
  std::int64_t steps = 0;              // lane-steps integrated (this rank; all ranks' at the end)
  int threads = 1;
  std::optional<Progress> progress;    // from the main pass on
};

/// Rank 0: the trajectories of the recorded samples that this run does not integrate here
/// (kept rows, or other ranks' chunks), integrated again; a kept row must come out the same
/// (Error otherwise: the folder was written by another build, or edited).
void replayTrajectories(CampaignRun& run);

/// Every rank's chunks on its threads; rank 0 writes the rows in order as they are ready (its own
/// and those the other ranks send), follows each append with a checkpoint and judges the stop
/// rule; then it gathers what is left. On return rank 0 has written rows [0, limit).
void runMainPass(CampaignRun& run);

/// Rank 0: footprint.csv, impacts.vtu, trajectories/, summary.json, then the checkpoint that says
/// complete, and the plots.
void writeOutputs(CampaignRun& run);

/// Rank 0, writing nothing: summary.json's text and the footprint into run.res
/// (CampaignOptions::summary_in_memory).
void summarizeInMemory(CampaignRun& run);

}  // namespace icetraj::io::detail
