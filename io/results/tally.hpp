#pragma once
// Campaign tallies: the stop plane's in-plane frame, target containment, the footprint
// histogram of plane crossings (thesis chapter 4, Figs 6.8-6.11 and 6.23-6.27), per-target
// hit statistics with Wilson confidence intervals, and the per-status counts that
// summary.json reports. Plain C++ (no files, no YAML): io/outputs/outputs.hpp writes these.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/case/case.hpp"
#include "io/results/results.hpp"
#include "kernel/types.hpp"

namespace icetraj::io {

/**
 * Orthonormal frame of the stop (footprint) plane: `normal` is its unit normal and `e1`, `e2`
 * span it. In-plane coordinates are the projections p . e1 and p . e2 (measured from the
 * projection of the airplane origin, not from `origin`), so that for a plane normal to x they
 * are y and z themselves.
 *
 * Axis choice (makePlaneFrame): normal along +-x: e1 = +y, e2 = +z; along +-y: e1 = +x,
 * e2 = +z; along +-z: e1 = +x, e2 = +y. A general normal n with |n_z| < 0.99 takes e2 = the
 * unit projection of +z onto the plane and e1 = unit(e2 x n), its sign flipped so that
 * e1_y > 0 (e1_x > 0 when e1_y is 0): for a normal in the x-y plane (2D cases) e1 then lies in
 * the x-y plane and e2 = +z. Otherwise e1 = the unit projection of +x onto the plane and
 * e2 = unit(n x e1), flipped so that e2_y > 0 (e2_x > 0 when e2_y is 0). The axis-aligned
 * cases are this same rule, made exact.
 */
struct PlaneFrame {
  Vec3 origin{0, 0, 0};  // m: the plane's point
  Vec3 normal{1, 0, 0};  // unit
  Vec3 e1{0, 1, 0};      // unit, in the plane
  Vec3 e2{0, 0, 1};      // unit, in the plane
};

/// The frame of a stop plane (normal normalised; throws icetraj::Error for a zero normal).
PlaneFrame makePlaneFrame(const StopPlaneSpec& plane);
/// In-plane coordinates [c1, c2] (m) of p projected onto the plane: p . e1, p . e2.
std::array<double, 2> planeCoords(const PlaneFrame& frame, const Vec3& p);
/// "x", "y" or "z" when `axis` is that positive unit axis (within 1e-12), else `fallback`.
std::string axisName(const Vec3& axis, const std::string& fallback);

/**
 * Whether a point of the plane lies in a target (boundary included).
 * @param dims 2 (3D cases): circle: in-plane distance to the centre <= diameter/2; rectangle:
 *   |c1| <= size[0]/2 and |c2| <= size[1]/2 about the centre; polygon: even-odd rule in plane
 *   coordinates. 1 (2D cases, the footprint is a line along e1): only the e1 coordinate counts,
 *   so a circle is the segment |c1 - centre1| <= diameter/2 (docs/case_files.md: "in 2D cases: the
 *   segment"), a rectangle |c1 - centre1| <= size[0]/2, and a polygon the span of its
 *   vertices' c1.
 */
bool targetContains(const TargetSpec& target, const PlaneFrame& frame, const Vec3& point_on_plane,
                    int dims = 2);

/// A closed outline of the target on the plane, as 3D points (m): circles as `segments`
/// points, rectangles as 4 corners, polygons as their vertices projected onto the plane.
std::vector<Vec3> targetOutline(const TargetSpec& target, const PlaneFrame& frame, int segments = 96);

struct Interval {
  double lo = 0, hi = 1;
};

/// z of a two-sided 95% normal interval.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval for a binomial proportion hits/n at 95%; n = 0 gives [0, 1].
Interval wilson95(std::int64_t hits, std::int64_t n);

/**
 * Histogram of stop-plane crossings. Bins are 1D along e1 (one bin size: 2D cases) or 2D in
 * (e1, e2) (two bin sizes), aligned so that `anchor`'s projection lies on a bin edge, and grow
 * as needed (a sparse map keyed by integer bin index). Probabilities are count / total samples,
 * where the total counts every sample (crossed or not), so they sum to the crossed fraction.
 */
class Footprint {
 public:
  using Key = std::array<std::int64_t, 2>;  // bin indices along e1, e2 (e2 index 0 in 1D)

  /**
   * @param bin_size m: one value (1D along e1) or two (e1, e2); each > 0 and finite.
   * @param anchor a point whose projection lies on a bin edge: the release point, or the
   *   plane origin.
   */
  Footprint(const PlaneFrame& frame, std::vector<double> bin_size, const Vec3& anchor);

  /// One sample that crossed the plane at p (p is projected onto the plane).
  void add(const Vec3& p);
  /// One sample that did not cross (counts towards the total only).
  void addMiss() { ++total_; }
  /// Adds another footprint's counts (same frame, bins and anchor).
  void merge(const Footprint& other);

  int dims() const { return static_cast<int>(bin_size_.size()); }
  const PlaneFrame& frame() const { return frame_; }
  const std::vector<double>& binSize() const { return bin_size_; }
  const Vec3& anchor() const { return anchor_; }
  std::int64_t total() const { return total_; }
  std::int64_t crossings() const { return crossings_; }
  /// Crossings that fell in no bin (non-finite or astronomically far points).
  std::int64_t unbinned() const { return unbinned_; }
  const std::map<Key, std::int64_t>& bins() const { return bins_; }

  /// Bin index of a point on the plane (k = floor((c - c_anchor) / h)).
  std::optional<Key> binOf(const Vec3& p) const;
  /// In-plane coordinates [c1, c2] (m) of a bin's centre (c2 = 0 in 1D).
  std::array<double, 2> binCenter(const Key& k) const;
  /// count / total (0 when total is 0).
  double probability(std::int64_t count) const;

 private:
  PlaneFrame frame_;
  std::vector<double> bin_size_;
  Vec3 anchor_;
  std::array<double, 2> anchor_c_{0, 0};
  std::map<Key, std::int64_t> bins_;
  std::int64_t total_ = 0, crossings_ = 0, unbinned_ = 0;
};

/// Hit statistics of one target over a campaign.
struct TargetTally {
  std::string name;
  std::int64_t hits = 0;
  std::int64_t n = 0;  // samples tallied (all of them)
  double sum_kinetic_energy = 0, max_kinetic_energy = 0;  // J, of the hits
  double sum_speed_rel = 0, max_speed_rel = 0;            // m/s, of the hits

  void add(bool hit, double kinetic_energy, double speed_rel);
  void merge(const TargetTally& other);
  double probability() const { return n > 0 ? double(hits) / double(n) : 0.0; }
  Interval ci95() const { return wilson95(hits, n); }
  /// Means and maxima over the hits; NaN when there are none (null in summary.json).
  double meanKineticEnergy() const;
  double meanSpeedRel() const;
  double maxKineticEnergy() const;
  double maxSpeedRel() const;
};

/// The tally of one (target, criterion) pair (targets[].criteria) over a campaign.
struct CriterionTally {
  std::string target, criterion;
  std::int64_t n = 0;      // samples tallied (all of them)
  std::int64_t hits = 0;   // of the target
  std::int64_t count = 0;  // hit and criterion
  /// P(hit and criterion) = count / n (0 when n is 0), and its Wilson 95% interval.
  double probability() const { return n > 0 ? double(count) / double(n) : 0.0; }
  Interval ci95() const { return wilson95(count, n); }
  /// P(criterion | hit) = count / hits (NaN without hits), and its Wilson 95% interval ([0, 1]
  /// without hits).
  double conditional() const;
  Interval conditionalCi95() const { return wilson95(count, hits); }
};

/**
 * Everything summary.json and footprint.csv report, accumulated one SampleResult at a time.
 * Add samples in sample order (or merge chunks in a fixed order) for bit-identical sums.
 */
class CampaignTally {
 public:
  static constexpr int kStatusCount = 6;  // kernel::Status values, Active..Failed

  /// @param footprint the crossing histogram to fill (absent: none).
  CampaignTally(const std::vector<TargetSpec>& targets, std::optional<Footprint> footprint = std::nullopt);

  /// Tallies one sample: status count, target hits (r.hits, one per target), criteria
  /// (r.criteria, one per pair; absent counts as not met), the footprint (crossed samples at
  /// r.position), and failed reasons.
  void add(const SampleResult& r);
  void merge(const CampaignTally& other);

  std::int64_t samples() const { return samples_; }
  std::int64_t count(kernel::Status s) const { return counts_[static_cast<std::size_t>(s)]; }
  const std::array<std::int64_t, kStatusCount>& counts() const { return counts_; }
  const std::vector<TargetTally>& targets() const { return targets_; }
  /// Per (target, criterion) pair, in criterionColumns order (empty without criteria).
  const std::vector<CriterionTally>& criteria() const { return criteria_; }
  /// Failed samples by reason ("unspecified" for an empty reason).
  const std::map<std::string, std::int64_t>& failedReasons() const { return failed_reasons_; }
  const std::optional<Footprint>& footprint() const { return footprint_; }

 private:
  std::int64_t samples_ = 0;
  std::array<std::int64_t, kStatusCount> counts_{};
  std::vector<TargetTally> targets_;
  std::vector<CriterionTally> criteria_;
  std::vector<TargetSpec> criterion_targets_;  // the targets, when some have criteria
  std::vector<std::size_t> criterion_target_;  // per pair: its target's index
  void addCriteria(const SampleResult& r);
  std::map<std::string, std::int64_t> failed_reasons_;
  std::optional<Footprint> footprint_;
};

}  // namespace icetraj::io
