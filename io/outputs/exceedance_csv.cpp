#include "io/outputs/exceedance_csv.hpp"

#include "io/common/csv.hpp"
#include "io/common/files.hpp"
#include "io/common/number_text.hpp"
#include "io/results/criteria_eval.hpp"

namespace icetraj::io {

bool writesExceedance(const Case& c) {
  for (const TargetSpec& t : c.targets)
    if (!t.criteria.empty()) return true;
  return false;
}

std::string exceedanceCsv(const Case& c, const std::vector<SampleResult>& samples) {
  std::string s = "target,quantity,x,exceed_hits,p_exceed_and_hit,p_exceed_given_hit\n";
  const auto n = static_cast<double>(samples.size());
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    if (c.targets[t].criteria.empty()) continue;
    for (const CriterionQuantity q : {CriterionQuantity::KineticEnergy, CriterionQuantity::Mass}) {
      const std::vector<ExceedancePoint> curve = exceedanceCurve(q, t, samples);
      // All the target's hits, so that P(X > x | hit) P(hit) = P(X > x and hit) as summary.json's P(hit).
      std::int64_t hits = 0;
      for (const SampleResult& r : samples) hits += t < r.hits.size() && r.hits[t] != 0 ? 1 : 0;
      for (const ExceedancePoint& p : curve) {
        s += csvField(c.targets[t].name);
        s += ',';
        s += toString(q);
        s += ',';
        appendDouble(s, p.x);
        s += ',';
        s += std::to_string(p.exceed_hits);
        s += ',';
        appendDouble(s, double(p.exceed_hits) / n);
        s += ',';
        appendDouble(s, double(p.exceed_hits) / double(hits));
        s += '\n';
      }
    }
  }
  return s;
}

void writeExceedanceCsv(const std::filesystem::path& path, const Case& c, const std::vector<SampleResult>& samples) {
  writeFileAtomic(path, exceedanceCsv(c, samples));
}

}  // namespace icetraj::io
