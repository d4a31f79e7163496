#pragma once
// Morton (Z-order) codes of points in a box: 21 bits per axis, interleaved. Points close in space
// get close codes (mostly), so sorting by code gives memory locality to cells (buildMesh's
// renumbering) and to queries (CellLocator::findMany).
#include <algorithm>
#include <parallel/algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace icetraj::mesh::detail {

/// The low 21 bits of v moved to every third bit (bit k -> bit 3k).
inline std::uint64_t spreadBits21(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

/// The Morton code of p's first dim coordinates in the box [lo, lo + span] (span > 0). A point
/// outside the box is clamped onto it; a NaN coordinate counts as the box's low side.
inline std::uint64_t mortonCode(const double* p, const double* lo, const double* span, int dim) {
  std::uint64_t code = 0;
  for (int a = 0; a < dim; ++a) {
    const double u = (p[a] - lo[a]) / span[a];
    const double t = u > 0 ? std::min(u, 1.0) : 0.0;  // (NaN -> 0)
    code |= spreadBits21(static_cast<std::uint64_t>(t * double(0x1fffff))) << a;
  }
  return code;
}

/// The sides of the box [lo, hi], a flat one counted 1e-300 wide (the codes divide by them).
inline void boxSpan(const double* lo, const double* hi, double* span) {
  for (int a = 0; a < 3; ++a) span[a] = std::max(hi[a] - lo[a], 1e-300);
}

/// The indices of n points (SoA; z unused when dim is 2) in the Morton order of their positions in
/// the box [lo, lo + span], ties in index order; codes and sort on OpenMP threads.
inline std::vector<std::size_t> mortonOrder(std::size_t n, const double* x, const double* y, const double* z,
                                            const double* lo, const double* span, int dim) {
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(n);
  const std::int64_t count = std::int64_t(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < count; ++i) {
    const double p[3] = {x[i], y[i], dim == 3 ? z[i] : 0.0};
    keyed[std::size_t(i)] = {mortonCode(p, lo, span, dim), std::size_t(i)};
  }
  __gnu_parallel::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

/// Below this many points a caller's own order is kept (nothing to gain from sorting).
constexpr std::size_t kMortonSortFrom = 256;

/// mortonOrder in the box [lo, hi] (boxSpan), or 0 .. n-1 in turn when n
/// is below kMortonSortFrom: the order CellLocator::findMany and MeshFlowField::sampleScattered
/// take points in.
inline std::vector<std::size_t> localityOrder(std::size_t n, const double* x, const double* y, const double* z,
                                              const double* lo, const double* hi, int dim) {
  if (n < kMortonSortFrom) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    return order;
  }
  double span[3];
  boxSpan(lo, hi, span);
  return mortonOrder(n, x, y, z, lo, span, dim);
}

}  // namespace icetraj::mesh::detail
