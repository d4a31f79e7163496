#include "io/results/tally.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "io/results/criteria_eval.hpp"
#include "kernel/error.hpp"
#include "kernel/vec3.hpp"

namespace icetraj::io {

namespace {

using kernel::cross;
using kernel::dot;
using kernel::scale;
using kernel::sub;
using kernel::unit;

Vec3 negate(const Vec3& a) { return {-a[0], -a[1], -a[2]}; }

// Sign convention for an in-plane axis: prefer +y, then +x (see PlaneFrame).
Vec3 orient(const Vec3& a) {
  constexpr double kTiny = 1e-12;
  if (std::abs(a[1]) > kTiny) return a[1] > 0 ? a : negate(a);
  if (std::abs(a[0]) > kTiny) return a[0] > 0 ? a : negate(a);
  return a[2] >= 0 ? a : negate(a);
}

}  // namespace

PlaneFrame makePlaneFrame(const StopPlaneSpec& plane) {
  const double len = std::sqrt(dot(plane.normal, plane.normal));
  ICETRAJ_CHECK(std::isfinite(len) && len > 0, "makePlaneFrame: the stop plane's normal is zero or not finite");
  PlaneFrame f;
  f.origin = plane.point;
  f.normal = scale(plane.normal, 1.0 / len);
  const Vec3& n = f.normal;
  // Exact axis-aligned frames (the general rule gives the same axes up to rounding).
  constexpr double kAxisTol = 1e-12;
  auto along = [&](int i) { return std::abs(std::abs(n[i]) - 1.0) <= kAxisTol; };
  if (along(0)) {
    f.normal = {n[0] > 0 ? 1.0 : -1.0, 0, 0};
    f.e1 = {0, 1, 0};
    f.e2 = {0, 0, 1};
  } else if (along(1)) {
    f.normal = {0, n[1] > 0 ? 1.0 : -1.0, 0};
    f.e1 = {1, 0, 0};
    f.e2 = {0, 0, 1};
  } else if (along(2)) {
    f.normal = {0, 0, n[2] > 0 ? 1.0 : -1.0};
    f.e1 = {1, 0, 0};
    f.e2 = {0, 1, 0};
  } else if (std::abs(n[2]) < 0.99) {
    f.e2 = unit(sub(Vec3{0, 0, 1}, scale(n, n[2])));
    f.e1 = orient(unit(cross(f.e2, n)));
  } else {
    f.e1 = unit(sub(Vec3{1, 0, 0}, scale(n, n[0])));
    f.e2 = orient(unit(cross(n, f.e1)));
  }
  return f;
}

std::array<double, 2> planeCoords(const PlaneFrame& frame, const Vec3& p) {
  // Absolute projections (not from the origin): for axis-aligned planes these are the
  // airplane coordinates themselves, so footprint.csv's y_m is y.
  return {dot(p, frame.e1), dot(p, frame.e2)};
}

std::string axisName(const Vec3& axis, const std::string& fallback) {
  static const char* kNames[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    Vec3 e{0, 0, 0};
    e[i] = 1;
    if (std::abs(axis[0] - e[0]) <= 1e-12 && std::abs(axis[1] - e[1]) <= 1e-12 &&
        std::abs(axis[2] - e[2]) <= 1e-12)
      return kNames[i];
  }
  return fallback;
}

bool targetContains(const TargetSpec& target, const PlaneFrame& frame, const Vec3& point_on_plane, int dims) {
  const auto c = planeCoords(frame, point_on_plane);
  if (!std::isfinite(c[0]) || !std::isfinite(c[1])) return false;
  switch (target.shape) {
    case TargetShape::Circle: {
      const auto cc = planeCoords(frame, target.center);
      const double r = 0.5 * target.diameter;
      const double d1 = c[0] - cc[0], d2 = c[1] - cc[1];
      if (dims == 1) return std::abs(d1) <= r;
      return d1 * d1 + d2 * d2 <= r * r;
    }
    case TargetShape::Rectangle: {
      const auto cc = planeCoords(frame, target.center);
      const bool in1 = std::abs(c[0] - cc[0]) <= 0.5 * target.size[0];
      if (dims == 1) return in1;
      return in1 && std::abs(c[1] - cc[1]) <= 0.5 * target.size[1];
    }
    case TargetShape::Polygon: {
      const auto& poly = target.polygon;
      if (poly.empty()) return false;
      if (dims == 1) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& v : poly) {
          const double v1 = planeCoords(frame, v)[0];
          lo = std::min(lo, v1);
          hi = std::max(hi, v1);
        }
        return c[0] >= lo && c[0] <= hi;
      }
      // Even-odd rule: count crossings of the ray from c towards +e1.
      bool inside = false;
      const std::size_t m = poly.size();
      for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
        const auto a = planeCoords(frame, poly[i]);
        const auto b = planeCoords(frame, poly[j]);
        if ((a[1] > c[1]) != (b[1] > c[1])) {
          const double x = a[0] + (c[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
          if (c[0] < x) inside = !inside;
        }
      }
      return inside;
    }
  }
  return false;
}

std::vector<Vec3> targetOutline(const TargetSpec& target, const PlaneFrame& frame, int segments) {
  std::vector<Vec3> out;
  const Vec3& e1 = frame.e1;
  const Vec3& e2 = frame.e2;
  // p projected onto the plane along its normal.
  auto onPlane = [&](const Vec3& p) { return sub(p, scale(frame.normal, dot(sub(p, frame.origin), frame.normal))); };
  auto at = [&](const Vec3& o, double a, double b) {
    return Vec3{o[0] + a * e1[0] + b * e2[0], o[1] + a * e1[1] + b * e2[1], o[2] + a * e1[2] + b * e2[2]};
  };
  switch (target.shape) {
    case TargetShape::Circle: {
      const Vec3 o = onPlane(target.center);
      const double r = 0.5 * target.diameter;
      segments = std::max(segments, 8);
      out.reserve(static_cast<std::size_t>(segments));
      for (int i = 0; i < segments; ++i) {
        const double th = 2.0 * std::numbers::pi * i / segments;
        out.push_back(at(o, r * std::cos(th), r * std::sin(th)));
      }
      break;
    }
    case TargetShape::Rectangle: {
      const Vec3 o = onPlane(target.center);
      const double a = 0.5 * target.size[0], b = 0.5 * target.size[1];
      out = {at(o, -a, -b), at(o, a, -b), at(o, a, b), at(o, -a, b)};
      break;
    }
    case TargetShape::Polygon:
      for (const auto& v : target.polygon) out.push_back(onPlane(v));
      break;
  }
  return out;
}

Interval wilson95(std::int64_t hits, std::int64_t n) {
  ICETRAJ_CHECK(n >= 0 && hits >= 0 && hits <= n, "wilson95: need 0 <= hits <= n");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(hits) / nn;
  const double z2 = kZ95 * kZ95;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = kZ95 / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  Interval iv{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  // The exact interval ends at 0 (1) for hits = 0 (n); rounding should not move them.
  if (hits == 0) iv.lo = 0.0;
  if (hits == n) iv.hi = 1.0;
  return iv;
}

Footprint::Footprint(const PlaneFrame& frame, std::vector<double> bin_size, const Vec3& anchor)
    : frame_(frame), bin_size_(std::move(bin_size)), anchor_(anchor) {
  ICETRAJ_CHECK(bin_size_.size() == 1 || bin_size_.size() == 2, "Footprint: need one or two bin sizes");
  for (double h : bin_size_) ICETRAJ_CHECK(std::isfinite(h) && h > 0, "Footprint: bin sizes must be > 0");
  ICETRAJ_CHECK(std::isfinite(anchor_[0]) && std::isfinite(anchor_[1]) && std::isfinite(anchor_[2]),
                "Footprint: the anchor must be finite");
  anchor_c_ = planeCoords(frame_, anchor_);
}

std::optional<Footprint::Key> Footprint::binOf(const Vec3& p) const {
  const auto c = planeCoords(frame_, p);
  Key k{0, 0};
  // Indices beyond +-2^62 bins are no footprint anyone can plot: treat them as unbinned.
  constexpr double kMaxIndex = 4.6e18;
  for (int i = 0; i < dims(); ++i) {
    const double f = std::floor((c[static_cast<std::size_t>(i)] - anchor_c_[static_cast<std::size_t>(i)]) /
                                bin_size_[static_cast<std::size_t>(i)]);
    if (!std::isfinite(f) || std::abs(f) > kMaxIndex) return std::nullopt;
    k[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(f);
  }
  return k;
}

std::array<double, 2> Footprint::binCenter(const Key& k) const {
  std::array<double, 2> c{0, 0};
  for (int i = 0; i < dims(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    c[u] = anchor_c_[u] + (static_cast<double>(k[u]) + 0.5) * bin_size_[u];
  }
  return c;
}

void Footprint::add(const Vec3& p) {
  ++total_;
  ++crossings_;
  if (const auto k = binOf(p)) {
    ++bins_[*k];
  } else {
    ++unbinned_;
  }
}

void Footprint::merge(const Footprint& other) {
  ICETRAJ_CHECK(other.bin_size_ == bin_size_ && other.anchor_c_ == anchor_c_,
                "Footprint::merge: the footprints have different bins");
  for (const auto& [k, n] : other.bins_) bins_[k] += n;
  total_ += other.total_;
  crossings_ += other.crossings_;
  unbinned_ += other.unbinned_;
}

double Footprint::probability(std::int64_t count) const {
  return total_ > 0 ? static_cast<double>(count) / static_cast<double>(total_) : 0.0;
}

void TargetTally::add(bool hit, double kinetic_energy, double speed_rel) {
  ++n;
  if (!hit) return;
  ++hits;
  sum_kinetic_energy += kinetic_energy;
  sum_speed_rel += speed_rel;
  // The first hit sets the maxima (no sentinel value to get wrong).
  if (hits == 1 || kinetic_energy > max_kinetic_energy) max_kinetic_energy = kinetic_energy;
  if (hits == 1 || speed_rel > max_speed_rel) max_speed_rel = speed_rel;
}

void TargetTally::merge(const TargetTally& o) {
  if (o.hits > 0) {
    if (hits == 0 || o.max_kinetic_energy > max_kinetic_energy) max_kinetic_energy = o.max_kinetic_energy;
    if (hits == 0 || o.max_speed_rel > max_speed_rel) max_speed_rel = o.max_speed_rel;
  }
  hits += o.hits;
  n += o.n;
  sum_kinetic_energy += o.sum_kinetic_energy;
  sum_speed_rel += o.sum_speed_rel;
}

double TargetTally::meanKineticEnergy() const {
  return hits > 0 ? sum_kinetic_energy / double(hits) : std::numeric_limits<double>::quiet_NaN();
}
double TargetTally::meanSpeedRel() const {
  return hits > 0 ? sum_speed_rel / double(hits) : std::numeric_limits<double>::quiet_NaN();
}
double TargetTally::maxKineticEnergy() const {
  return hits > 0 ? max_kinetic_energy : std::numeric_limits<double>::quiet_NaN();
}
double TargetTally::maxSpeedRel() const {
  return hits > 0 ? max_speed_rel : std::numeric_limits<double>::quiet_NaN();
}

CampaignTally::CampaignTally(const std::vector<TargetSpec>& targets, std::optional<Footprint> footprint)
    : footprint_(std::move(footprint)) {
  targets_.reserve(targets.size());
  for (const auto& t : targets) {
    TargetTally tt;
    tt.name = t.name;
    targets_.push_back(std::move(tt));
  }
  for (const CriterionColumn& col : criterionColumns(targets)) {
    CriterionTally ct;
    ct.target = targets[col.target].name;
    ct.criterion = targets[col.target].criteria[col.criterion].name;
    criteria_.push_back(std::move(ct));
    criterion_target_.push_back(col.target);
  }
  if (!criteria_.empty()) criterion_targets_ = targets;
}

double CriterionTally::conditional() const {
  return hits > 0 ? double(count) / double(hits) : std::numeric_limits<double>::quiet_NaN();
}

void CampaignTally::addCriteria(const SampleResult& r) {
  if (criteria_.empty()) return;
  // Rows carry their flags (samples.csv's columns); a hand-made result without them is judged here.
  const std::vector<std::uint8_t> flags = r.criteria.empty() ? criterionFlags(criterion_targets_, r) : r.criteria;
  ICETRAJ_CHECK(flags.size() == criteria_.size(), "CampaignTally::add: the sample has " + std::to_string(flags.size()) +
                                                      " criterion flags, the case " + std::to_string(criteria_.size()));
  for (std::size_t k = 0; k < criteria_.size(); ++k) {
    ++criteria_[k].n;
    criteria_[k].hits += !r.hits.empty() && r.hits[criterion_target_[k]] != 0 ? 1 : 0;
    criteria_[k].count += flags[k] != 0 ? 1 : 0;
  }
}

void CampaignTally::add(const SampleResult& r) {
  const auto s = static_cast<std::size_t>(r.status);
  ICETRAJ_CHECK(s < counts_.size(), "CampaignTally::add: bad status");
  ICETRAJ_CHECK(r.hits.size() == targets_.size() || r.hits.empty(),
                "CampaignTally::add: the sample has " + std::to_string(r.hits.size()) + " target flags, the case " +
                    std::to_string(targets_.size()) + " targets");
  ++samples_;
  ++counts_[s];
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    const bool hit = !r.hits.empty() && r.hits[i] != 0;
    targets_[i].add(hit, r.kinetic_energy, r.speed_rel);
  }
  addCriteria(r);
  if (r.status == kernel::Status::Failed) ++failed_reasons_[r.reason.empty() ? "unspecified" : r.reason];
  if (footprint_) {
    if (r.status == kernel::Status::Crossed) {
      footprint_->add(r.position);
    } else {
      footprint_->addMiss();
    }
  }
}

void CampaignTally::merge(const CampaignTally& o) {
  ICETRAJ_CHECK(o.targets_.size() == targets_.size(), "CampaignTally::merge: different targets");
  ICETRAJ_CHECK(o.footprint_.has_value() == footprint_.has_value(), "CampaignTally::merge: different footprints");
  samples_ += o.samples_;
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += o.counts_[i];
  for (std::size_t i = 0; i < targets_.size(); ++i) targets_[i].merge(o.targets_[i]);
  ICETRAJ_CHECK(o.criteria_.size() == criteria_.size(), "CampaignTally::merge: different criteria");
  for (std::size_t k = 0; k < criteria_.size(); ++k) {
    criteria_[k].n += o.criteria_[k].n;
    criteria_[k].hits += o.criteria_[k].hits;
    criteria_[k].count += o.criteria_[k].count;
  }
  for (const auto& [k, n] : o.failed_reasons_) failed_reasons_[k] += n;
  if (footprint_) footprint_->merge(*o.footprint_);
}

}  // namespace icetraj::io
