// How a campaign feeds io/analysis/: the Saltelli design of monte_carlo.sensitivity: sobol, its
// outputs and indices (summary.json's "sensitivity"), the target distance that subset
// simulation's limit state measures, and how the damage criteria enter both.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "io/analysis/sobol_indices.hpp"
#include "io/campaign/detail/analysis.hpp"
#include "io/campaign/detail/campaign_run.hpp"
#include "io/common/detail/json.hpp"
#include "io/results/criteria_eval.hpp"
#include "kernel/error.hpp"

namespace icetraj::io::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBootstrap = 500;  // resamples for the indices' 95% intervals

}  // namespace

void planAnalysis(const Case& c, const CampaignOptions& /*opt*/, CampaignPlan& plan) {
  if (!c.monte_carlo) return;
  const MonteCarloSpec& mc = *c.monte_carlo;
  if (mc.sensitivity == "sobol") {
    if (plan.varied < 2)
      throw InputError("monte_carlo.sensitivity: sobol needs at least 2 varied inputs (monte_carlo.vary keys or other "
                       "design dimensions), this case has " + std::to_string(plan.varied) + " (" + mc.sensitivity_loc.str() + ")");
    // monte_carlo.samples is N, the base rows; the design integrates N (d + 2) trajectories.
    plan.sobol_base = plan.n;
    plan.n = plan.n * static_cast<std::int64_t>(plan.varied + 2);
  }
  if (mc.method == "subset_simulation") {
    plan.subset = true;
    if (plan.varied < 1)
      throw InputError("monte_carlo.method: subset_simulation needs at least 1 varied input (monte_carlo.vary), this "
                       "case has none (" + mc.method_loc.str() + ")");
    if (!c.stop.plane)
      throw InputError("monte_carlo.method: subset_simulation needs stop.plane (the target lies on it) (" +
                       mc.method_loc.str() + ")");
    const SubsetSpec& s = *mc.subset;
    const auto t = std::find_if(c.targets.begin(), c.targets.end(), [&](const TargetSpec& x) { return x.name == s.target; });
    if (!s.criterion.empty() && !targetHasCriterion(c, static_cast<std::size_t>(t - c.targets.begin()), s.criterion))
      throw InputError("monte_carlo.subset.criterion: target \"" + s.target + "\" has no criterion named \"" + s.criterion +
                       "\" (" + s.criterion_loc.str() + ")");
    plan.n = s.samples_per_level;
  }
}

SampleDesign campaignDesign(const CampaignPlan& plan) {
  if (plan.sobol_base == 0) return SampleDesign(plan.method, plan.seed, plan.n, plan.varied);
  // A and B are columns [0, d) and [d, 2d) of one design of N points (Saltelli et al. 2010).
  const std::size_t d = plan.varied;
  const auto base = std::make_shared<const SampleDesign>(plan.method, plan.seed, plan.sobol_base, 2 * d);
  return SampleDesign(plan.method, plan.n, d, [base, d](std::int64_t sample, std::size_t j) {
    const SaltelliRow row = saltelliRow(sample, d);
    return base->uniform(row.base, saltelliColumn(row, j, d));
  });
}

std::vector<std::string> designInputNames(const Case& c, const CampaignPlan& plan) {
  std::vector<std::string> names;
  if (c.monte_carlo)
    for (const VarySpec& v : c.monte_carlo->vary) names.push_back(v.key);
  names.resize(std::min(names.size(), plan.varied));
  // release.region's deviates follow the varied keys' (campaign_plan.cpp): where along the region
  // the fragment is shed (one for a length, two for an area).
  // (appended, not "literal" + to_string: GCC 12's -Wrestrict false positive, PR 105651)
  for (std::size_t j = names.size(), k = 0; j < plan.varied; ++j, ++k) {
    std::string name = c.release.region ? "release.region[" : "u";
    name += std::to_string(c.release.region ? k : j);
    if (c.release.region) name += ']';
    names.push_back(std::move(name));
  }
  return names;
}

// ---------------------------------------------------------------------------------------------
// The damage criteria (targets[].criteria) in the analyses

std::vector<NamedOutput> criterionIndicators(const Case& c, const std::vector<SampleResult>& rows) {
  std::vector<NamedOutput> out;
  const std::vector<CriterionColumn> columns = criterionColumns(c.targets);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    NamedOutput o{columns[k].name, {}};
    o.values.reserve(rows.size());
    for (const SampleResult& r : rows) o.values.push_back(r.criteria.at(k) ? 1.0 : 0.0);  // hit and criterion
    out.push_back(std::move(o));
  }
  return out;
}

bool targetHasCriterion(const Case& c, std::size_t target, const std::string& criterion) {
  return findCriterion(c.targets, c.targets.at(target).name, criterion) != nullptr;
}

double criterionMargin(const Case& c, std::size_t target, const std::string& criterion, const SampleResult& r) {
  const CriterionSpec* spec = findCriterion(c.targets, c.targets.at(target).name, criterion);
  if (!spec) throw Error("criterionMargin: no criterion \"" + criterion + "\" (planAnalysis checks targetHasCriterion first)");
  return criterionMargin(*spec, r);  // io/results/criteria_eval.hpp: <= 0 when it holds, order 1
}

// ---------------------------------------------------------------------------------------------
// Sensitivity outputs and summary.json

namespace {

/// The outputs whose indices summary.json reports: each target's hit indicator, each
/// criterion's, the crossing point's in-plane coordinates and the kinetic energy at the
/// plane. Rows that do not cross the plane have no crossing point or plane energy (NaN): the
/// estimator leaves their base rows out of those outputs.
std::vector<NamedOutput> sensitivityOutputs(const CampaignRun& run) {
  const std::vector<SampleResult>& rows = run.res.samples;
  std::vector<NamedOutput> out;
  for (std::size_t t = 0; t < run.c.targets.size(); ++t) {
    NamedOutput o{"hit:" + run.c.targets[t].name, {}};
    for (const SampleResult& r : rows) o.values.push_back(r.hits.at(t));
    out.push_back(std::move(o));
  }
  for (NamedOutput& o : criterionIndicators(run.c, rows)) out.push_back(std::move(o));
  if (!run.frame) return out;
  NamedOutput c1{"crossing_e1", {}}, c2{"crossing_e2", {}}, ke{"kinetic_energy", {}};
  for (const SampleResult& r : rows) {
    const bool crossed = r.status == kernel::Status::Crossed;
    const auto pc = crossed ? planeCoords(*run.frame, r.position) : std::array<double, 2>{kNaN, kNaN};
    c1.values.push_back(pc[0]);
    c2.values.push_back(pc[1]);
    ke.values.push_back(crossed ? r.kinetic_energy : kNaN);
  }
  out.push_back(std::move(c1));
  if (run.dims == 2) out.push_back(std::move(c2));
  out.push_back(std::move(ke));
  return out;
}

Json ci(double lo, double hi) { return Json::array({jsonNumber(lo), jsonNumber(hi)}); }

}  // namespace

std::string withSensitivity(const CampaignRun& run, const std::string& summary_json) {
  if (run.plan.sobol_base == 0) return summary_json;
  const std::vector<std::string> inputs = designInputNames(run.c, run.plan);
  const std::size_t d = run.plan.varied;
  Json s = Json::object();
  s["method"] = "sobol";
  s["first_order_estimator"] = "Saltelli et al. 2010: mean(f_B (f_ABi - f_A)) / V";
  s["total_estimator"] = "Jansen 1999: mean((f_A - f_ABi)^2) / (2 V)";
  s["base_rows"] = run.plan.sobol_base;
  s["trajectories"] = run.plan.n;
  s["row_order"] = "sample = r (d + 2) + k: k = 0 A, 1 B, 2 + i AB_i";
  s["bootstrap"] = kBootstrap;
  s["inputs"] = inputs;
  s["outputs"] = Json::array();
  for (const NamedOutput& o : sensitivityOutputs(run)) {
    const SobolEstimate e = sobolIndices(o.values, d, {kBootstrap, run.plan.seed});
    Json j = {{"name", o.name}, {"rows", e.rows}, {"rows_dropped", e.dropped},
              {"mean", jsonNumber(e.mean)}, {"variance", jsonNumber(e.variance)}};
    j["indices"] = Json::object();
    for (std::size_t i = 0; i < d; ++i) {
      const SobolIndex& x = e.inputs[i];
      j["indices"][inputs[i]] = {{"S", jsonNumber(x.first)}, {"S_ci95", ci(x.first_lo, x.first_hi)},
                                 {"ST", jsonNumber(x.total)}, {"ST_ci95", ci(x.total_lo, x.total_hi)}};
    }
    s["outputs"].push_back(std::move(j));
  }
  Json summary = Json::parse(summary_json);
  summary["sensitivity"] = std::move(s);
  return jsonText(summary);
}

// ---------------------------------------------------------------------------------------------
// The target distance of subset simulation's limit state

namespace {

/// Distance from q to the segment [a, b] in the plane.
double segmentDistance(const std::array<double, 2>& q, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  const double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
  const double t = len2 > 0 ? std::clamp(((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(q[0] - a[0] - t * ex, q[1] - a[1] - t * ey);
}

/// Unsigned distance from the in-plane point c to the target's edge.
double edgeDistance(const TargetSpec& t, const PlaneFrame& frame, const std::array<double, 2>& c, int dims) {
  switch (t.shape) {
    case TargetShape::Circle: {
      const auto cc = planeCoords(frame, t.center);
      const double r = 0.5 * t.diameter;
      return std::abs((dims == 1 ? std::abs(c[0] - cc[0]) : std::hypot(c[0] - cc[0], c[1] - cc[1])) - r);
    }
    case TargetShape::Rectangle: {
      const auto cc = planeCoords(frame, t.center);
      const double q1 = std::abs(c[0] - cc[0]) - 0.5 * t.size[0], q2 = std::abs(c[1] - cc[1]) - 0.5 * t.size[1];
      if (dims == 1) return std::abs(q1);
      if (q1 <= 0 && q2 <= 0) return -std::max(q1, q2);
      return std::hypot(std::max(q1, 0.0), std::max(q2, 0.0));
    }
    case TargetShape::Polygon: {
      std::vector<std::array<double, 2>> v;
      for (const Vec3& p : t.polygon) v.push_back(planeCoords(frame, p));
      if (dims == 1) {
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& p : v) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
        return std::min(std::abs(c[0] - lo), std::abs(c[0] - hi));
      }
      double best = INFINITY;
      for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) best = std::min(best, segmentDistance(c, v[j], v[i]));
      return best;
    }
  }
  return INFINITY;
}

}  // namespace

double targetSignedDistance(const TargetSpec& t, const PlaneFrame& frame, const Vec3& p, int dims) {
  const auto c = planeCoords(frame, p);
  if (!std::isfinite(c[0]) || !std::isfinite(c[1])) return INFINITY;
  const double dist = edgeDistance(t, frame, c, dims);
  // The sign is targetContains': g <= 0 is exactly a hit, also where rounding puts dist at 0.
  return targetContains(t, frame, p, dims) ? -dist : std::max(dist, std::numeric_limits<double>::denorm_min());
}

double targetScale(const TargetSpec& t, const PlaneFrame& frame, int dims) {
  switch (t.shape) {
    case TargetShape::Circle: return 0.5 * t.diameter;
    case TargetShape::Rectangle: return 0.5 * (dims == 1 ? t.size[0] : std::min(t.size[0], t.size[1]));
    case TargetShape::Polygon: {
      double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
      for (const Vec3& p : t.polygon) {
        const auto c = planeCoords(frame, p);
        for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
      }
      return 0.5 * (dims == 1 ? hi[0] - lo[0] : std::min(hi[0] - lo[0], hi[1] - lo[1]));
    }
  }
  return 1;
}

}  // namespace icetraj::io::detail
