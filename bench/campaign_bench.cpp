// Campaign throughput: trajectories per second of the thesis' 2D Monte Carlo
// (cases/uniform_2d_square_mc.yaml, Table 3) through the whole driver (sampling, mass
// properties, batches with lane refill, tallies), outputs off, for 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <omp.h>

#include "io/campaign.hpp"
#include "io/case_file.hpp"

namespace {

void BM_UniformSquareMonteCarlo(benchmark::State& st) {
  const icetraj::io::Case c = icetraj::io::loadCase(ICETRAJ_SOURCE_DIR "/cases/uniform_2d_square_mc.yaml");
  icetraj::io::CampaignOptions opt;
  opt.samples = st.range(0);
  opt.threads = static_cast<int>(st.range(1));
  opt.quiet = true;
  opt.write_outputs = false;
  std::int64_t traj = 0, steps = 0;
  for (auto _ : st) {
    const auto r = icetraj::io::runCampaign(c, opt);
    traj += static_cast<std::int64_t>(r.samples.size());
    steps += r.particle_steps;
    benchmark::DoNotOptimize(r.samples.data());
  }
  st.counters["trajectories_per_s"] = benchmark::Counter(double(traj), benchmark::Counter::kIsRate);
  st.counters["particle_steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  st.counters["threads"] = double(st.range(1));
}

}  // namespace

BENCHMARK(BM_UniformSquareMonteCarlo)->Args({2000, 1})->Args({2000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
