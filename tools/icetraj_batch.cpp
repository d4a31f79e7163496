// icetraj-batch CASE.yaml: runs a trajectory case or a Monte Carlo campaign (docs/case_files.md).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "io/campaign/campaign.hpp"
#include "io/case/case_file.hpp"
#include "kernel/error.hpp"
#include "io/flowfield/flowfield_cache.hpp"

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
  if (r.stopped_early)
    std::printf("  stopped early at %lld of %lld samples: monte_carlo.stop_when met (95%% half-width %.4g)\n",
                (long long)n, (long long)r.samples_requested, r.stop_ci_halfwidth);
  if (r.subset)
    std::printf("  subset simulation: P(%s) %.4g, CoV %.3f, %d levels, %lld trajectories (plain Monte Carlo needs %.3g "
                "for that CoV); the counts above are level 0's\n",
                r.subset->target.c_str(), r.subset->probability, r.subset->cov, r.subset->levels,
                (long long)r.subset->trajectories,
                r.subset->probability > 0 ? (1 - r.subset->probability) / (r.subset->probability * r.subset->cov * r.subset->cov) : 0.0);
  if (r.resumed_from > 0) std::printf("  resumed: %lld samples kept from the interrupted run\n", (long long)r.resumed_from);
  // (subset simulation: every level's trajectories, of which the resume kept the first)
  const std::int64_t ran = (r.subset ? r.subset->trajectories : n) - r.resumed_from;
  const int cores = r.threads * r.processes;
  std::printf("  %.3f s wall, %d threads x %d processes, %.0f samples/s, %.1f ns per particle-step; outputs in %s\n",
              r.wall_time_s, r.threads, r.processes, r.wall_time_s > 0 ? double(ran) / r.wall_time_s : 0.0,
              r.particle_steps ? 1e9 * r.wall_time_s * cores / double(r.particle_steps) : 0.0, out_dir.c_str());
}

/// The command line: the case, and what overrides it.
struct BatchArgs {
  std::string case_file;
  icetraj::io::CampaignOptions opt;
  std::int64_t samples = 0;
  std::string seed_text;
  std::string out;
  CLI::Option* samples_given = nullptr;
  CLI::Option* seed_given = nullptr;
  CLI::Option* out_given = nullptr;
};

void addOptions(CLI::App& app, BatchArgs& a) {
  app.set_version_flag("--version", std::string("icetraj-batch ") + ICETRAJ_VERSION);
  app.add_option("case", a.case_file, "case file (YAML, see docs/case_files.md)")->required();
  a.samples_given = app.add_option("--samples", a.samples, "number of Monte Carlo samples (overrides monte_carlo.samples)")
                        ->check(CLI::PositiveNumber);
  a.seed_given = app.add_option("--seed", a.seed_text, "random seed, 0 .. 2^64-1 (overrides monte_carlo.seed)");
  app.add_option("--threads", a.opt.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 4096));
  a.out_given = app.add_option("--out", a.out, "output directory (overrides output.dir)");
  app.add_flag("--quiet", a.opt.quiet, "no progress on stderr");
  app.add_flag("!--no-plots", a.opt.plots, "do not run icetraj-plot after the run");
  app.add_option("--batch-size", a.opt.batch_size, "lanes per thread")->check(CLI::PositiveNumber);
  app.add_flag("--resume", a.opt.resume,
               "complete the interrupted campaign in the output directory (same case and seed): kept samples "
               "stay, outputs equal an uninterrupted run");
  app.add_flag("--overwrite", a.opt.overwrite,
               "start over even when the output directory holds an interrupted campaign (whose samples are lost)");
  app.footer(icetraj::io::MpiEnvironment::compiled()
                 ? "Distributed: mpirun -np N icetraj-batch CASE.yaml shares the samples among N processes; rank 0 writes."
                 : "This build has no MPI support (configure with -DICETRAJ_ENABLE_MPI=ON for mpirun).");
}

/// The command line's overrides into the campaign options (after parsing).
void applyOverrides(BatchArgs& a) {
  if (*a.seed_given) {
    // CLI11 would wrap "-5" to 2^64 - 5; a seed is written as a plain non-negative integer.
    const bool digits = !a.seed_text.empty() && a.seed_text.find_first_not_of("0123456789") == std::string::npos;
    errno = 0;
    const unsigned long long v = digits ? std::strtoull(a.seed_text.c_str(), nullptr, 10) : 0;
    if (!digits || errno == ERANGE)
      throw CLI::ValidationError("--seed", "expected an integer from 0 to 18446744073709551615, got \"" + a.seed_text + "\"");
    a.opt.seed = v;
  }
  if (*a.samples_given) a.opt.samples = a.samples;
  if (*a.out_given) a.opt.out_dir = a.out;
}

/// Launched as several processes by a build without MPI: each would run the whole campaign into
/// the same files. Refused (by the first process) before anything runs.
bool launchedWithoutMpi() {
  if (icetraj::io::MpiEnvironment::compiled() || icetraj::io::MpiEnvironment::launcherSize() <= 1) return false;
  if (icetraj::io::MpiEnvironment::launcherRank() == 0)
    std::fprintf(stderr, "icetraj-batch: error: launched as %d processes, but this build has no MPI support: each "
                 "would run the whole campaign into the same files (configure with -DICETRAJ_ENABLE_MPI=ON)\n",
                 icetraj::io::MpiEnvironment::launcherSize());
  return true;
}

/// The case loaded, its flowfield made if it is to be generated, the campaign run and reported.
void runCase(const BatchArgs& a, const icetraj::io::MpiEnvironment& mpi) {
  const icetraj::io::Case c = icetraj::io::loadCase(a.case_file);
  // A flowfield made on first use (flowfield.generate): rank 0 runs icetraj-flowgen (which
  // loads gmsh; this program does not), the others wait.
  if (mpi.rank() == 0 && !icetraj::io::flowfieldGenerationReason(c).empty())
    icetraj::io::runFlowfieldGenerator(a.case_file);
  mpi.barrier();
  const icetraj::io::CampaignResult r = icetraj::io::runCampaign(c, a.opt);
  if (mpi.rank() == 0) report(c, r, a.opt.out_dir.value_or(c.output.dir));
}

std::string rankSuffix(const icetraj::io::MpiEnvironment& mpi) {
  return mpi.size() > 1 ? " (rank " + std::to_string(mpi.rank()) + ")" : "";
}

}  // namespace

int main(int argc, char** argv) {
  // A file past the size limit (ulimit -f) is then a write error naming the file (EFBIG), which
  // --resume recovers from, instead of SIGXFSZ killing the run without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  // First: under mpirun, every rank runs this program; rank 0 alone prints and writes.
  icetraj::io::MpiEnvironment mpi(argc, argv);
  CLI::App app{"icetraj-batch: ice-fragment trajectories and Monte Carlo shedding campaigns (Suares 2005)"};
  BatchArgs args;
  addOptions(app, args);
  if (launchedWithoutMpi()) return 2;
  try {
    app.parse(argc, argv);
    applyOverrides(args);
  } catch (const CLI::ParseError& e) {
    return mpi.rank() == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
  }
  if (mpi.rank() != 0) args.opt.quiet = true;
  try {
    runCase(args, mpi);
    return 0;
  } catch (const icetraj::InputError& e) {
    // Every rank refuses the same input; one message is enough.
    if (mpi.rank() == 0) std::fprintf(stderr, "icetraj-batch: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    // What the up-front memory checks cannot bound: the points of the recorded trajectories
    // (output.trajectories, one per step), or a process limit below the machine's memory.
    std::fprintf(stderr,
                 "icetraj-batch: error%s: out of memory (%s): fewer output.trajectories, a larger integration.dt or "
                 "fewer monte_carlo.samples; the samples finished so far are in the output folder (--resume)\n",
                 rankSuffix(mpi).c_str(), args.case_file.c_str());
    mpi.abortAll(1);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "icetraj-batch: error%s: %s\n", rankSuffix(mpi).c_str(), e.what());
    mpi.abortAll(1);  // the other ranks may wait for this one
    return 1;
  }
}
