#include "io/results/criteria_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernel/vec3.hpp"

namespace icetraj::io {

double criterionValue(CriterionQuantity q, const SampleResult& r) {
  switch (q) {
    case CriterionQuantity::KineticEnergy: return r.kinetic_energy;
    case CriterionQuantity::Mass: return r.mass;
    case CriterionQuantity::Momentum: return r.mass * kernel::norm(r.velocity);
    case CriterionQuantity::Speed: return kernel::norm(r.velocity);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double conditionMargin(const CriterionCondition& c, const SampleResult& r) {
  const double x = criterionValue(c.quantity, r);
  if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
  const double scale = c.threshold != 0 ? std::abs(c.threshold) : 1.0;
  const bool above = c.op == CriterionOp::Ge || c.op == CriterionOp::Gt;  // x must lie above the threshold
  return (above ? c.threshold - x : x - c.threshold) / scale;
}

double criterionMargin(const CriterionSpec& c, const SampleResult& r) {
  double m = -std::numeric_limits<double>::infinity();
  for (const CriterionCondition& cond : c.conditions) m = std::max(m, conditionMargin(cond, r));
  return m;
}

bool criterionHolds(const CriterionSpec& c, const SampleResult& r) {
  for (const CriterionCondition& cond : c.conditions) {
    const double x = criterionValue(cond.quantity, r), a = cond.threshold;
    bool ok = false;
    switch (cond.op) {
      case CriterionOp::Ge: ok = x >= a; break;
      case CriterionOp::Gt: ok = x > a; break;
      case CriterionOp::Le: ok = x <= a; break;
      case CriterionOp::Lt: ok = x < a; break;
    }
    if (!ok || !std::isfinite(x)) return false;
  }
  return true;
}

const CriterionSpec* findCriterion(const std::vector<TargetSpec>& targets, std::string_view target, std::string_view name) {
  for (const TargetSpec& t : targets)
    if (t.name == target)
      for (const CriterionSpec& c : t.criteria)
        if (c.name == name) return &c;
  return nullptr;
}

std::vector<CriterionColumn> criterionColumns(const std::vector<TargetSpec>& targets) {
  std::vector<CriterionColumn> cols;
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (std::size_t k = 0; k < targets[t].criteria.size(); ++k)
      cols.push_back({t, k, targets[t].name + "." + targets[t].criteria[k].name});
  return cols;
}

std::vector<std::string> criterionColumnNames(const std::vector<TargetSpec>& targets) {
  std::vector<std::string> names;
  for (CriterionColumn& c : criterionColumns(targets)) names.push_back(std::move(c.name));
  return names;
}

std::vector<std::uint8_t> criterionFlags(const std::vector<TargetSpec>& targets, const SampleResult& r) {
  std::vector<std::uint8_t> flags;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const bool hit = t < r.hits.size() && r.hits[t] != 0;
    for (const CriterionSpec& c : targets[t].criteria) flags.push_back(hit && criterionHolds(c, r) ? 1 : 0);
  }
  return flags;
}

std::vector<ExceedancePoint> exceedanceCurve(CriterionQuantity q, std::size_t target,
                                             const std::vector<SampleResult>& samples) {
  std::vector<double> x;
  for (const SampleResult& r : samples)
    if (target < r.hits.size() && r.hits[target] != 0) {
      const double v = criterionValue(q, r);
      if (std::isfinite(v)) x.push_back(v);
    }
  std::sort(x.begin(), x.end());
  std::vector<ExceedancePoint> curve;
  const auto n = static_cast<std::int64_t>(x.size());
  for (std::int64_t i = 0; i < n;) {
    std::int64_t j = i;  // one past the last copy of x[i]
    while (j < n && x[static_cast<std::size_t>(j)] == x[static_cast<std::size_t>(i)]) ++j;
    curve.push_back({x[static_cast<std::size_t>(i)], n - j});
    i = j;
  }
  return curve;
}

}  // namespace icetraj::io
