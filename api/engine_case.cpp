// The embedding layer's cases and campaigns (api/engine.hpp: Case, Result, run).
#include <algorithm>
#include <cstring>

#include "api/detail/threads.hpp"
#include "api/engine.hpp"
#include "io/outputs/samples_csv.hpp"
#include "io/results/criteria_eval.hpp"

namespace icetraj::api {

// ---- Case ---------------------------------------------------------------------------------------

Case Case::load(const std::string& path) {
  if (path.empty()) throw InputError("path is empty");
  Case c;
  c.path_ = path;
  c.case_ = c.parse({});
  return c;
}

Case Case::fromYaml(const std::string& yaml, const std::string& base_dir) {
  Case c;
  c.yaml_ = yaml;
  c.base_dir_ = base_dir;
  c.case_ = c.parse({});
  return c;
}

std::shared_ptr<const io::Case> Case::parse(const std::vector<io::CaseOverride>& overrides) const {
  if (!path_.empty()) return std::make_shared<const io::Case>(io::loadCase(path_, overrides));
  return std::make_shared<const io::Case>(io::parseCaseText(yaml_, "case text", base_dir_, overrides));
}

void Case::set(const std::string& key, const std::string& value) {
  if (key.empty()) throw InputError("key is empty");
  std::vector<io::CaseOverride> overrides = overrides_;
  // (a key set again replaces its value where it was first set; the others keep their order)
  auto same = std::find_if(overrides.begin(), overrides.end(), [&](const io::CaseOverride& o) { return o.key == key; });
  if (same != overrides.end())
    same->value = value;
  else
    overrides.push_back({key, value});
  case_ = parse(overrides);  // (throws with the case unchanged)
  overrides_ = std::move(overrides);
}

std::string Case::json() const { return io::caseToJson(*case_); }

// ---- Result ---------------------------------------------------------------------------------------

namespace {
/// What column `name` of samples.csv is: a fixed column, a varied key, a target or a (target,
/// criterion) pair (index).
struct ColumnRef {
  enum Kind { Sample, Varied, Status, Fixed, Target, Criterion, Release, Reason, None } kind = None;
  int index = 0;
};
constexpr const char* kFixed[] = {"t", "x", "y", "z", "u", "v", "w", "speed_rel", "kinetic_energy", "mass"};

ColumnRef columnRef(const io::CampaignResult& res, const io::Case& c, std::string_view name) {
  if (name == "sample") return {ColumnRef::Sample, 0};
  if (name == "status") return {ColumnRef::Status, 0};
  if (name == "reason") return {ColumnRef::Reason, 0};
  for (int k = 0; k < int(std::size(kFixed)); ++k)
    if (name == kFixed[k]) return {ColumnRef::Fixed, k};
  for (std::size_t k = 0; k < res.varied_keys.size(); ++k)
    if (name == res.varied_keys[k]) return {ColumnRef::Varied, int(k)};
  for (std::size_t k = 0; k < c.targets.size(); ++k)
    if (name == c.targets[k].name) return {ColumnRef::Target, int(k)};
  const std::vector<std::string> criteria = io::criterionColumnNames(c.targets);
  for (std::size_t k = 0; k < criteria.size(); ++k)
    if (name == criteria[k]) return {ColumnRef::Criterion, int(k)};
  const std::vector<std::string> region = io::regionColumnNames(c.release.region);  // x0, y0, z0[, face]
  for (std::size_t k = 0; k < region.size(); ++k)
    if (name == region[k]) return {ColumnRef::Release, int(k)};
  return {};
}

double fixedValue(const io::SampleResult& r, int k) {
  const double v[] = {r.t,           r.position[0], r.position[1], r.position[2],  r.velocity[0],
                      r.velocity[1], r.velocity[2], r.speed_rel,   r.kinetic_energy, r.mass};
  return v[k];
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) (s += s.empty() ? "" : ", ") += n;
  return s;
}
}  // namespace

void Result::column(std::string_view name, std::span<double> out) const {
  const ColumnRef ref = columnRef(res_, *case_, name);
  if (ref.kind == ColumnRef::None)
    throw InputError("no column \"" + std::string(name) + "\" in samples.csv (columns: " + joined(columns_) + ")");
  if (ref.kind == ColumnRef::Reason) throw InputError("reason is a text column (read it by sample: reason)");
  if (out.size() != res_.samples.size())
    throw InputError("values: room for " + std::to_string(out.size()) + " values, the result has " +
                     std::to_string(res_.samples.size()) + " samples");
  for (std::size_t i = 0; i < out.size(); ++i) {
    const io::SampleResult& r = res_.samples[i];
    switch (ref.kind) {
      case ColumnRef::Sample: out[i] = double(r.sample); break;
      case ColumnRef::Varied: out[i] = r.varied[std::size_t(ref.index)]; break;
      case ColumnRef::Status: out[i] = double(static_cast<int>(r.status)); break;
      case ColumnRef::Fixed: out[i] = fixedValue(r, ref.index); break;
      case ColumnRef::Target: out[i] = r.hits[std::size_t(ref.index)] ? 1.0 : 0.0; break;
      case ColumnRef::Criterion: out[i] = r.criteria[std::size_t(ref.index)] ? 1.0 : 0.0; break;
      case ColumnRef::Release: out[i] = r.release[std::size_t(ref.index)]; break;
      default: break;
    }
  }
}

std::vector<double> Result::column(std::string_view name) const {
  std::vector<double> v(res_.samples.size());
  column(name, v);
  return v;
}

const std::string& Result::reason(std::int64_t sample) const {
  if (sample < 0 || sample >= sampleCount())
    throw InputError("sample " + std::to_string(sample) + " out of range (0.." + std::to_string(sampleCount() - 1) + ")");
  return res_.samples[std::size_t(sample)].reason;
}

Probability Result::probability(std::string_view target) const {
  const auto& targets = case_->targets;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (targets[k].name != target) continue;
    std::int64_t hits = 0;
    for (const io::SampleResult& r : res_.samples) hits += r.hits[k] ? 1 : 0;
    const std::int64_t n = sampleCount();
    const io::Interval ci = io::wilson95(hits, n);
    return {n > 0 ? double(hits) / double(n) : 0.0, ci.lo, ci.hi};
  }
  std::vector<std::string> names;
  for (const auto& t : targets) names.push_back(t.name);
  throw InputError("no target \"" + std::string(target) + "\" in the case (targets: " +
                   (names.empty() ? std::string("none") : joined(names)) + ")");
}

Result run(const Case& c, const RunOptions& opt) {
  io::CampaignOptions co;
  co.quiet = opt.quiet;
  co.plots = false;        // a library starts no plotting program
  co.distributed = false;  // a host under mpirun runs each call on its own rank
  if (opt.out_dir) {
    if (opt.out_dir->empty()) throw InputError("out_dir is empty");
    co.out_dir = *opt.out_dir;
  } else {
    co.write_outputs = false;
    co.summary_in_memory = true;
  }
  if (opt.threads < 0) throw InputError("threads = " + std::to_string(opt.threads) + ": must be >= 0");
  const detail::ScopedThreads scope(opt.threads);
  co.threads = scope.count();
  Result r;
  r.case_ = std::make_shared<const io::Case>(c.resolved());
  r.res_ = io::runCampaign(*r.case_, co);
  std::vector<std::string> targets;
  for (const auto& t : r.case_->targets) targets.push_back(t.name);
  r.columns_ = io::SamplesCsvWriter::columns(r.res_.varied_keys, targets, io::criterionColumnNames(r.case_->targets),
                                             io::regionColumnNames(r.case_->release.region));
  return r;
}

}  // namespace icetraj::api
