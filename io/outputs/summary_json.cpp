#include "io/outputs/summary_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "io/common/files.hpp"
#include "io/common/detail/json.hpp"
#include "io/outputs/footprint_csv.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

namespace {

Json numbers(const double* v, std::size_t n) {
  Json a = Json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(jsonNumber(v[i]));
  return a;
}
Json numbers(const Vec3& v) { return numbers(v.data(), 3); }
Json numbers(const std::array<double, 2>& v) { return numbers(v.data(), 2); }

const char* targetShapeName(TargetShape s) {
  switch (s) {
    case TargetShape::Circle: return "circle";
    case TargetShape::Rectangle: return "rectangle";
    case TargetShape::Polygon: return "polygon";
  }
  return "?";
}

/// The case echo's text as a JSON value (null when there is none).
Json caseEcho(std::string_view case_json) {
  if (case_json.find_first_not_of(" \t\r\n") == std::string_view::npos) return nullptr;
  try {
    return Json::parse(case_json);
  } catch (const Json::parse_error& e) {
    throw Error(std::string("summary.json: the case echo is not valid JSON (") + e.what() + ")");
  }
}

Json countsOf(const CampaignTally& tally) {
  Json counts = Json::object();
  for (int i = 0; i < CampaignTally::kStatusCount; ++i) {
    const auto st = static_cast<kernel::Status>(i);
    counts[std::string(kernel::toString(st))] = tally.count(st);
  }
  return counts;
}

/// A target's geometry, so that tools (icetraj-plot) need not re-resolve the case: its shape and
/// size, and on the stop plane its centre or polygon and its extent along e1.
void addTargetGeometry(Json& t, const TargetSpec& spec, const std::optional<PlaneFrame>& frame) {
  t["shape"] = targetShapeName(spec.shape);
  if (spec.shape == TargetShape::Circle) t["diameter"] = jsonNumber(spec.diameter);
  if (spec.shape == TargetShape::Rectangle) t["size"] = numbers(spec.size);
  if (!frame) return;
  if (spec.shape == TargetShape::Polygon) {
    Json polygon = Json::array();
    for (const Vec3& v : spec.polygon) polygon.push_back(numbers(planeCoords(*frame, v)));
    t["polygon_plane"] = std::move(polygon);
  } else {
    t["center_plane"] = numbers(planeCoords(*frame, spec.center));
  }
  // The target's extent along e1: what a 2D case (1D footprint) compares against.
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : targetOutline(spec, *frame)) {
    const double c1 = planeCoords(*frame, p)[0];
    lo = std::min(lo, c1);
    hi = std::max(hi, c1);
  }
  t["extent_e1"] = Json::array({jsonNumber(lo), jsonNumber(hi)});
}

/// targets[i].criteria's tallies: per criterion P(hit and criterion) and P(criterion | hit),
/// each with its Wilson 95% interval, and the counts.
Json criteriaOf(const TargetSpec& spec, const CampaignTally& tally) {
  Json a = Json::array();
  for (const CriterionTally& ct : tally.criteria()) {
    if (ct.target != spec.name) continue;
    Json conditions = Json::object();
    for (const CriterionSpec& cs : spec.criteria)
      if (cs.name == ct.criterion)
        for (const CriterionCondition& cond : cs.conditions) conditions[std::string(toString(cond.quantity))] = toString(cond);
    const Interval ci = ct.ci95(), cc = ct.conditionalCi95();
    a.push_back({{"name", ct.criterion},
                 {"conditions", std::move(conditions)},
                 {"count", ct.count},
                 {"hits", ct.hits},
                 {"samples", ct.n},
                 {"probability", jsonNumber(ct.probability())},
                 {"ci95", Json::array({jsonNumber(ci.lo), jsonNumber(ci.hi)})},
                 {"conditional_probability", jsonNumber(ct.conditional())},
                 {"conditional_ci95", Json::array({jsonNumber(cc.lo), jsonNumber(cc.hi)})}});
  }
  return a;
}

Json targetsOf(const Case& c, const CampaignTally& tally, const std::optional<PlaneFrame>& frame) {
  Json targets = Json::array();
  for (std::size_t i = 0; i < tally.targets().size(); ++i) {
    const TargetTally& tt = tally.targets()[i];
    const Interval ci = tt.ci95();
    Json t = {{"name", tt.name},
              {"hits", tt.hits},
              {"probability", jsonNumber(tt.probability())},
              {"ci95", Json::array({jsonNumber(ci.lo), jsonNumber(ci.hi)})},
              {"mean_kinetic_energy_J", jsonNumber(tt.meanKineticEnergy())},
              {"max_kinetic_energy_J", jsonNumber(tt.maxKineticEnergy())},
              {"mean_speed_rel_mps", jsonNumber(tt.meanSpeedRel())},
              {"max_speed_rel_mps", jsonNumber(tt.maxSpeedRel())}};
    if (i < c.targets.size()) addTargetGeometry(t, c.targets[i], frame);
    if (i < c.targets.size() && !c.targets[i].criteria.empty()) t["criteria"] = criteriaOf(c.targets[i], tally);
    targets.push_back(std::move(t));
  }
  return targets;
}

Json stopPlaneOf(const std::optional<PlaneFrame>& frame, int dims) {
  if (!frame) return nullptr;
  return {{"point", numbers(frame->origin)},
          {"normal", numbers(frame->normal)},
          {"e1", numbers(frame->e1)},
          {"e2", numbers(frame->e2)},
          {"axes", Json::array({axisName(frame->e1, "e1"), axisName(frame->e2, "e2")})},
          {"dims", dims}};
}

Json footprintOf(const std::optional<Footprint>& fp) {
  if (!fp) return nullptr;
  return {{"dims", fp->dims()},
          {"bin_size_m", numbers(fp->binSize().data(), fp->binSize().size())},
          {"anchor", numbers(fp->anchor())},
          {"axes", footprintAxisNames(*fp)},
          {"crossings", fp->crossings()},
          {"crossed_fraction", jsonNumber(fp->probability(fp->crossings()))}};
}

Json impactsOf(const ImpactTally& t) {
  const double n = t.samples > 0 ? double(t.samples) : 1.0;
  Json boundaries = Json::array();
  for (const ImpactTally::Boundary& b : t.boundaries)
    boundaries.push_back({{"name", b.name}, {"impacts", b.impacts}, {"probability", jsonNumber(double(b.impacts) / n)}});
  return {{"samples", t.samples}, {"unassigned", t.unassigned}, {"boundaries", std::move(boundaries)}};
}

/// monte_carlo.stop_when as the campaign used it, and where it stood at the end (null without one).
Json stopWhenOf(const Case& c, const CampaignTally& tally, const RunInfo& run) {
  if (!c.monte_carlo || !c.monte_carlo->stop_when) return nullptr;
  const StopWhenSpec& sw = *c.monte_carlo->stop_when;
  double achieved = std::numeric_limits<double>::quiet_NaN();
  const auto& targets = tally.targets();
  const auto it = std::find_if(targets.begin(), targets.end(), [&](const TargetTally& t) { return t.name == sw.target; });
  if (it != targets.end()) {
    const Interval ci = it->ci95();
    achieved = 0.5 * (ci.hi - ci.lo);
  }
  for (const CriterionTally& ct : tally.criteria())
    if (!sw.criterion.empty() && ct.target == sw.target && ct.criterion == sw.criterion) {
      const Interval ci = ct.ci95();
      achieved = 0.5 * (ci.hi - ci.lo);
    }
  Json j = {{"target", sw.target},
          {"ci_halfwidth", jsonNumber(sw.ci_halfwidth)},
          {"min_samples", sw.min_samples},
          {"checked_every", run.checked_every},
          {"achieved_ci_halfwidth", jsonNumber(achieved)},
          {"samples_at_stop", run.stopped_early ? Json(tally.samples()) : Json(nullptr)}};
  if (!sw.criterion.empty()) j["criterion"] = sw.criterion;  // (absent without: summaries unchanged)
  return j;
}

}  // namespace

std::string summaryJson(const Case& c, std::string_view case_json, const CampaignTally& tally, const RunInfo& run) {
  std::optional<PlaneFrame> frame;
  if (c.stop.plane) frame = makePlaneFrame(*c.stop.plane);
  const int dims = tally.footprint() ? tally.footprint()->dims() : (c.model == kernel::Model::Dof3 ? 1 : 2);
  const std::int64_t computed = run.samples_computed >= 0 ? run.samples_computed : tally.samples();
  Json s = {{"program", "icetraj"}, {"version", ICETRAJ_VERSION}, {"case", caseEcho(case_json)}};
  // The case file's unit system, so that tools can show lengths as the user wrote them (the
  // echo and every number here stay SI).
  s["input_units"] = c.units_us ? "us" : "si";
  s["seed"] = run.seed;
  s["samples"] = tally.samples();
  s["samples_requested"] = c.monte_carlo ? c.monte_carlo->samples : 1;
  s["counts"] = countsOf(tally);
  s["targets"] = targetsOf(c, tally, frame);
  s["stop_plane"] = stopPlaneOf(frame, dims);
  s["footprint"] = footprintOf(tally.footprint());
  s["wall_time_s"] = jsonNumber(run.wall_time_s);
  s["samples_per_second"] = run.wall_time_s > 0 ? jsonNumber(double(computed) / run.wall_time_s) : Json(nullptr);
  s["threads"] = run.threads;
  s["processes"] = run.processes;
  s["failed_reasons"] = tally.failedReasons();
  if (run.impacts) s["impacts"] = impactsOf(*run.impacts);
  s["stopped_early"] = run.stopped_early;
  s["stop_when"] = stopWhenOf(c, tally, run);
  return jsonText(s);
}

void writeSummaryJson(const std::filesystem::path& path, const Case& c, std::string_view case_json,
                      const CampaignTally& tally, const RunInfo& run) {
  writeFileAtomic(path, summaryJson(c, case_json, tally, run));
}

}  // namespace icetraj::io
