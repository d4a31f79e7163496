#pragma once
// Runs a case: builds the flowfield, aerodynamics and integrator once, draws every sample
// (io/campaign/sampling.hpp: random, lhs, sobol), advances the samples in SoA batches on OpenMP threads
// (a finished lane is refilled with the next sample) and writes samples.csv, footprint.csv,
// summary.json, checkpoint.json and the trajectories. Interrupted runs resume (--resume),
// monte_carlo.stop_when ends a campaign early, and under mpirun the ranks share the samples.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/case/case.hpp"
#include "io/results/results.hpp"
#include "io/results/tally.hpp"
#include "io/campaign/release_region_sampling.hpp"
#include "io/campaign/sampling.hpp"
#include "kernel/batch.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"

namespace icetraj::io {

struct CampaignOptions {
  std::optional<std::int64_t> samples;  // overrides monte_carlo.samples
  std::optional<std::uint64_t> seed;    // overrides monte_carlo.seed
  int threads = 0;                      // 0: OpenMP's default
  std::optional<std::string> out_dir;   // overrides output.dir
  bool quiet = false;                   // no progress on stderr
  std::size_t batch_size = 512;         // lanes per thread
  bool write_outputs = true;            // false: results in memory only (tests, benchmarks)
  /// With write_outputs false: CampaignResult::summary_json and footprint as the outputs would
  /// hold them (an embedding host's results; the wall-impact tally locates each impact again).
  bool summary_in_memory = false;
  bool plots = true;                    // run icetraj-plot when output.plots is true
  /// Complete the campaign that output.dir holds (checkpoint.json and samples.csv): the kept
  /// rows stay, the rest is computed, and every output equals an uninterrupted run's. Refused
  /// (InputError) when the checkpoint names another case, seed, sample count or sampling.
  bool resume = false;
  /// Start over in an output folder that holds an interrupted campaign (a checkpoint that is not
  /// complete). Without it (and without resume) such a run is refused, so that a forgotten
  /// --resume does not throw the interrupted run's samples away.
  bool overwrite = false;
  /// Share the samples among MPI ranks when the program runs under mpirun (MpiEnvironment).
  bool distributed = true;
  /// Bytes the points of the recorded trajectories (output.trajectories, kept in memory until the
  /// outputs are written) may take: past it the campaign stops with an InputError naming
  /// output.trajectories instead of running the machine out of memory (with outputs written, the
  /// samples done so far stay in samples.csv). 0: a quarter of the machine's physical memory (the
  /// vectors that hold the points may take up to twice their size).
  double trajectory_memory_limit = 0;
};

struct CampaignResult {
  std::vector<SampleResult> samples;     // in sample order (rank 0; empty on other ranks)
  std::vector<Trajectory> trajectories;  // the first output.trajectories samples
  std::vector<std::string> varied_keys;
  double wall_time_s = 0;
  int threads = 1;
  int processes = 1;                     // MPI ranks
  int rank = 0;
  std::int64_t particle_steps = 0;       // lane-steps integrated (for throughput figures)
  std::int64_t samples_requested = 0;    // monte_carlo.samples
  std::int64_t resumed_from = 0;         // rows kept from an interrupted run (--resume)
  bool stopped_early = false;            // monte_carlo.stop_when was met before the last sample
  double stop_ci_halfwidth = 0;          // stop_when: the target's 95% half-width at the end
  std::int64_t chunk = 0;                // samples per samples.csv chunk (and per stop check)
  /// Rank 0, with outputs written or CampaignOptions::summary_in_memory: summary.json's text and
  /// footprint.csv's histogram (none without a stop plane).
  std::string summary_json;
  std::optional<Footprint> footprint;
  /// monte_carlo.method: subset_simulation (rank 0): the estimate (samples then holds level 0's
  /// rows, plain Monte Carlo draws; samples.csv holds every trajectory).
  struct SubsetEstimate {
    std::string target;
    double probability = 0, cov = 0;
    int levels = 0;
    std::int64_t trajectories = 0;
  };
  std::optional<SubsetEstimate> subset;
};

/// Everything built once per case (flowfield, tables, integrator), shared by all threads.
class CampaignSetup {
 public:
  /// `load_notes`: print what the flowfield load says besides warnings (the mesh's size and
  /// extent); runCampaign passes false under --quiet and on every MPI rank but 0.
  explicit CampaignSetup(const Case& c, bool load_notes = true);
  ~CampaignSetup();
  const Case& baseCase() const { return case_; }
  const kernel::Integrator& integrator() const { return *integrator_; }
  const kernel::FlowField& flow() const { return *flow_; }
  double airDensity() const { return rho_; }

  /// The inputs of sample i: the case with the sample's varied values applied (into `work`,
  /// a per-thread copy of the base case), and the fragment it describes.
  /// With release.region, the region's deviates are the design dimensions after the varied keys,
  /// and `release` (when given) gets the sample's region columns (x0, y0, z0[, face]).
  void drawSample(std::int64_t i, const SampleDesign& design, Case& work, std::vector<double>& varied,
                  kernel::FragmentState& state, kernel::FragmentParams& params,
                  std::vector<double>* release = nullptr) const;
  /// The same with independent deviates (sampling: random) of `seed`.
  void drawSample(std::int64_t i, std::uint64_t seed, Case& work, std::vector<double>& varied,
                  kernel::FragmentState& state, kernel::FragmentParams& params,
                  std::vector<double>* release = nullptr) const;
  /// release.region's point table (built once; null without a region).
  const RegionSampler* region() const { return region_.get(); }

  /// The fragment a resolved case describes (mass properties, release state).
  void fragmentOf(const Case& c, kernel::FragmentState& state, kernel::FragmentParams& params) const;

 private:
  struct Tables;
  Case case_;
  std::unique_ptr<kernel::FlowField> flow_;
  std::unique_ptr<Tables> tables_;
  std::unique_ptr<kernel::Integrator> integrator_;
  double rho_ = 1.225;
  struct MeshShape;
  std::shared_ptr<MeshShape> mesh_shape_;
  std::shared_ptr<const RegionSampler> region_;  // release.region
};

/**
 * Runs the whole campaign. Throws InputError for bad input before any sample is integrated.
 *
 * Samples are handed out in chunks of chunkSize(N) consecutive samples; a chunk's rows are
 * appended to samples.csv as soon as it and every chunk before it are done, and
 * output.dir/checkpoint.json (case hash, seed, samples, rows done; written atomically) follows
 * each append, so an interrupted run keeps every row of its in-order prefix.
 * monte_carlo.stop_when is judged at those chunk boundaries on the prefix, so where a campaign
 * stops does not depend on threads or processes either.
 *
 * Under mpirun (MpiEnvironment, distributed), chunk k goes to rank k mod P: each rank runs
 * contiguous blocks of samples on its threads, and rank 0 gathers them in order and writes
 * every output, which equal the single-process run's.
 */
CampaignResult runCampaign(const Case& c, const CampaignOptions& opt);

/// Samples per chunk for a campaign of n samples: max(256, min(8192, n / 16 + 1)).
std::int64_t chunkSize(std::int64_t n);

/// The identity of a campaign that --resume checks (FNV-1a of the resolved case, output.dir,
/// output.plots and the case file's name left out), as 16 hex digits.
std::string campaignHash(const Case& c);

/// Half the width of the 95% Wilson interval of hits / n.
double wilsonHalfWidth(std::int64_t hits, std::int64_t n);

/**
 * MPI for the lifetime of a program launched by mpirun (or srun), in builds with
 * ICETRAJ_ENABLE_MPI; otherwise, and when not launched so, a single process (rank 0 of 1)
 * that never touches MPI. Construct it first thing in main().
 */
class MpiEnvironment {
 public:
  MpiEnvironment(int& argc, char**& argv);
  ~MpiEnvironment();
  MpiEnvironment(const MpiEnvironment&) = delete;
  MpiEnvironment& operator=(const MpiEnvironment&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Whether this build has MPI support (ICETRAJ_ENABLE_MPI).
  static bool compiled();
  /// Waits for every rank (MPI_Barrier) when there are several; otherwise returns.
  void barrier() const;
  /// Ends every rank (MPI_Abort) when there are several; otherwise returns.
  void abortAll(int code) const;
  /// The process count that mpirun/srun says (OMPI_COMM_WORLD_SIZE, PMI_SIZE), 1 when not
  /// launched so: a build without MPI launched with more than 1 must refuse to run (every
  /// process would run the whole campaign into the same files).
  static int launcherSize();
  /// This process's rank by the launcher's environment (0 when not launched by one).
  static int launcherRank();

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace icetraj::io
