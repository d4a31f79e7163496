#pragma once
// Runs a case: builds the flowfield, aerodynamics and integrator once, draws every sample,
// advances the samples in SoA batches on OpenMP threads (a finished lane is refilled with the
// next sample) and writes samples.csv, footprint.csv, summary.json and the trajectories.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/case.hpp"
#include "io/results.hpp"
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
  bool plots = true;                    // run icetraj-plot when output.plots is true
};

struct CampaignResult {
  std::vector<SampleResult> samples;     // in sample order
  std::vector<Trajectory> trajectories;  // the first output.trajectories samples
  std::vector<std::string> varied_keys;
  double wall_time_s = 0;
  int threads = 1;
  std::int64_t particle_steps = 0;       // lane-steps integrated (for throughput figures)
};

/// Everything built once per case (flowfield, tables, integrator), shared by all threads.
class CampaignSetup {
 public:
  explicit CampaignSetup(const Case& c);
  ~CampaignSetup();
  const Case& baseCase() const { return case_; }
  const kernel::Integrator& integrator() const { return *integrator_; }
  const kernel::FlowField& flow() const { return *flow_; }
  double airDensity() const { return rho_; }

  /// The inputs of sample i: the case with the sample's varied values applied (into `work`,
  /// a per-thread copy of the base case), and the fragment it describes.
  void drawSample(std::int64_t i, std::uint64_t seed, Case& work, std::vector<double>& varied,
                  kernel::FragmentState& state, kernel::FragmentParams& params) const;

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
};

/// Runs the whole campaign. Throws InputError for bad input before any sample is integrated.
CampaignResult runCampaign(const Case& c, const CampaignOptions& opt);

}  // namespace icetraj::io
