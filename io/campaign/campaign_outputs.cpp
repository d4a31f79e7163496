// The outputs a campaign writes at its end (rank 0), summary.json last of them, and then the
// checkpoint that says complete: a folder whose summary.json is there holds every other output.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/campaign/detail/analysis.hpp"
#include "io/campaign/detail/campaign_run.hpp"
#include "io/case/case_file.hpp"
#include "io/common/files.hpp"
#include "io/common/process.hpp"
#include "io/outputs/outputs.hpp"
#include "mesh/mesh_flow.hpp"
#include "mesh/surface_walls.hpp"

namespace icetraj::io::detail {

namespace fs = std::filesystem;

namespace {

/// The footprint histogram of a case with a stop plane: output.footprint_bins, one per footprint
/// dimension (the first repeated, or 0.25 ft).
std::optional<Footprint> emptyFootprint(const CampaignRun& run) {
  if (!run.frame) return std::nullopt;
  const auto dims = static_cast<std::size_t>(run.dims);
  std::vector<double> bins = run.c.output.footprint_bins;
  if (bins.empty()) bins.assign(dims, 0.25 * 0.3048);
  if (bins.size() > dims) bins.resize(dims);
  if (bins.size() < dims) bins.resize(dims, bins[0]);
  return Footprint(*run.frame, bins, run.frame->origin);
}

/// Impacts on stop.impact_surfaces. In an analytic flowfield an impact point on the body (within
/// 1e-6 of its radius) is the body's, and is counted as unassigned: it has no surface name.
ImpactTally tallySurfaceImpacts(const Case& c, const mesh::WalledFlowField& flow, const std::vector<SampleResult>& samples) {
  ImpactTally t;
  t.samples = std::int64_t(samples.size());
  t.boundaries.push_back({flow.walls().name(), 0});
  const FlowfieldSpec& f = c.flowfield;
  for (const SampleResult& r : samples) {
    if (r.status != kernel::Status::Impact) continue;
    bool body = false;
    if (f.type == FlowfieldType::Analytic) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        if (f.analytic_kind == AnalyticKind::Sphere || a < 2) d2 += (r.position[a] - f.center[a]) * (r.position[a] - f.center[a]);
      body = std::sqrt(d2) <= f.radius * (1 + 1e-6);
    }
    ++(body ? t.unassigned : t.boundaries[0].impacts);
  }
  return t;
}

/// The wall impacts per boundary name (a mesh's wall boundaries, or stop.impact_surfaces), if the
/// flowfield has walls.
std::optional<ImpactTally> impactTally(const CampaignRun& run) {
  if (const auto* mesh_flow = dynamic_cast<const mesh::MeshFlowField*>(&run.setup.flow()))
    return tallyImpacts(*mesh_flow, run.res.samples);
  if (const auto* walled = dynamic_cast<const mesh::WalledFlowField*>(&run.setup.flow()))
    return tallySurfaceImpacts(run.c, *walled, run.res.samples);  // stop.impact_surfaces
  return std::nullopt;
}

/// The tallies of the campaign's rows, and summary.json's text and the footprint into run.res.
CampaignTally summarize(CampaignRun& run, const std::optional<ImpactTally>& impacts) {
  CampaignResult& res = run.res;
  const auto rows = static_cast<std::int64_t>(res.samples.size());
  CampaignTally tally(run.c.targets, emptyFootprint(run));
  for (const auto& r : res.samples) tally.add(r);
  RunInfo info;
  info.seed = run.plan.seed;
  info.wall_time_s = res.wall_time_s;
  info.threads = res.threads;
  info.processes = res.processes;
  info.samples_computed = rows - std::min(run.kept, rows);
  info.stopped_early = res.stopped_early;
  info.checked_every = run.plan.chunk;
  info.impacts = impacts ? &*impacts : nullptr;
  res.summary_json = withSensitivity(run, summaryJson(run.c, caseToJson(run.c), tally, info));
  res.footprint = tally.footprint();
  return tally;
}

}  // namespace

void runPlots(const std::string& dir, bool quiet) {
  const std::string script = programBeside("icetraj-plot");
  if (script.empty()) {
    std::fprintf(stderr, "icetraj: warning: icetraj-plot not found next to the program; no plots\n");
    return;
  }
  // An argument list, not a shell command: the folder name is the user's (process.hpp).
  const ChildExit child = runProgram(script, {"--", dir}, quiet ? ChildStdout::Discard : ChildStdout::Inherit);
  if (!child.ok())
    std::fprintf(stderr, "icetraj: warning: plotting failed (%s %s: %s); the data files are complete\n", script.c_str(),
                 dir.c_str(), child.describe().c_str());
}

void writeOutputs(CampaignRun& run) {
  const CampaignResult& res = run.res;
  const auto rows = static_cast<std::int64_t>(res.samples.size());
  const fs::path dir = run.folder->dir();
  run.folder->closeSamples();
  const std::optional<ImpactTally> impacts = impactTally(run);
  const CampaignTally tally = summarize(run, impacts);
  if (tally.footprint()) writeFootprintCsv(dir / "footprint.csv", *tally.footprint());
  if (writesExceedance(run.c)) writeExceedanceCsv(dir / "exceedance.csv", run.c, res.samples);
  if (const auto* mesh_flow = dynamic_cast<const mesh::MeshFlowField*>(&run.setup.flow()))
    writeImpactsVtu((dir / "impacts.vtu").string(), *mesh_flow, *impacts);
  writeTrajectories(dir, res.trajectories, run.c.model);
  writeFileAtomic(dir / "summary.json", res.summary_json);
  run.folder->finish(rows, res.stopped_early);
  if (run.c.output.plots && run.opt.plots) runPlots(run.c.output.dir, run.opt.quiet);
}

void summarizeInMemory(CampaignRun& run) { summarize(run, impactTally(run)); }

}  // namespace icetraj::io::detail
