// icetraj-batch CASE.yaml: runs a trajectory case or a Monte Carlo campaign (CASES.md).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "io/campaign.hpp"
#include "io/case_file.hpp"
#include "kernel/error.hpp"

namespace {

using icetraj::kernel::Status;

void report(const icetraj::io::Case& c, const icetraj::io::CampaignResult& r, const std::string& out_dir) {
  const bool us = c.units_us;
  const double L = us ? 0.3048 : 1.0;
  const char* lu = us ? "ft" : "m";
  std::int64_t counts[6] = {};
  std::vector<std::int64_t> hits(c.targets.size(), 0);
  for (const auto& s : r.samples) {
    ++counts[static_cast<int>(s.status)];
    for (std::size_t k = 0; k < s.hits.size(); ++k) hits[k] += s.hits[k];
  }
  const auto n = static_cast<std::int64_t>(r.samples.size());
  std::printf("%s\n", c.name.empty() ? c.loc.file.c_str() : c.name.c_str());
  if (n == 1) {
    const auto& s = r.samples[0];
    std::printf("  %s at t = %.4f s: x = %.4f %s, y = %.4f %s, z = %.4f %s; speed %.2f %s/s (relative %.2f %s/s)\n",
                std::string(icetraj::kernel::toString(s.status)).c_str(), s.t, s.position[0] / L, lu,
                s.position[1] / L, lu, s.position[2] / L, lu,
                std::sqrt(s.velocity[0] * s.velocity[0] + s.velocity[1] * s.velocity[1] + s.velocity[2] * s.velocity[2]) / L,
                lu, s.speed_rel / L, lu);
  } else {
    std::printf("  %lld samples:", (long long)n);
    for (int k = 1; k < 6; ++k)
      if (counts[k]) std::printf(" %s %lld", std::string(icetraj::kernel::toString(static_cast<Status>(k))).c_str(), (long long)counts[k]);
    std::printf("\n");
  }
  for (std::size_t k = 0; k < c.targets.size(); ++k)
    std::printf("  target %s: %lld hits, probability %.4f\n", c.targets[k].name.c_str(), (long long)hits[k],
                n ? double(hits[k]) / double(n) : 0.0);
  std::printf("  %.3f s wall, %d threads, %.0f samples/s, %.1f ns per particle-step; outputs in %s\n", r.wall_time_s,
              r.threads, r.wall_time_s > 0 ? n / r.wall_time_s : 0.0,
              r.particle_steps ? 1e9 * r.wall_time_s * r.threads / double(r.particle_steps) : 0.0, out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"icetraj-batch: ice-fragment trajectories and Monte Carlo shedding campaigns (Suares 2005)"};
  app.set_version_flag("--version", std::string("icetraj-batch ") + ICETRAJ_VERSION);
  std::string case_file;
  icetraj::io::CampaignOptions opt;
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  std::string out;
  app.add_option("case", case_file, "case file (YAML, see CASES.md)")->required();
  auto* o_samples = app.add_option("--samples", samples, "number of Monte Carlo samples (overrides monte_carlo.samples)")
                        ->check(CLI::PositiveNumber);
  auto* o_seed = app.add_option("--seed", seed, "random seed (overrides monte_carlo.seed)");
  app.add_option("--threads", opt.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  auto* o_out = app.add_option("--out", out, "output directory (overrides output.dir)");
  app.add_flag("--quiet", opt.quiet, "no progress on stderr");
  app.add_flag("!--no-plots", opt.plots, "do not run icetraj-plot after the run");
  app.add_option("--batch-size", opt.batch_size, "lanes per thread")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (*o_samples) opt.samples = samples;
  if (*o_seed) opt.seed = seed;
  if (*o_out) opt.out_dir = out;
  try {
    const icetraj::io::Case c = icetraj::io::loadCase(case_file);
    const icetraj::io::CampaignResult r = icetraj::io::runCampaign(c, opt);
    report(c, r, opt.out_dir.value_or(c.output.dir));
    return 0;
  } catch (const icetraj::InputError& e) {
    std::fprintf(stderr, "icetraj-batch: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "icetraj-batch: error: %s\n", e.what());
    return 1;
  }
}
