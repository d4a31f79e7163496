#include "io/analysis/sobol_indices.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "io/analysis/detail/philox_stream.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

SaltelliRow saltelliRow(std::int64_t sample, std::size_t d) {
  const auto per = static_cast<std::int64_t>(d + 2);
  const std::int64_t k = sample % per;
  SaltelliRow row;
  row.base = sample / per;
  row.matrix = k == 0 ? SaltelliMatrix::A : (k == 1 ? SaltelliMatrix::B : SaltelliMatrix::AB);
  row.column = k >= 2 ? static_cast<std::size_t>(k - 2) : 0;
  return row;
}

std::size_t saltelliColumn(const SaltelliRow& row, std::size_t j, std::size_t d) {
  const bool from_b = row.matrix == SaltelliMatrix::B || (row.matrix == SaltelliMatrix::AB && row.column == j);
  return from_b ? d + j : j;
}

std::string saltelliLabel(const SaltelliRow& row) {
  switch (row.matrix) {
    case SaltelliMatrix::A: return "A";
    case SaltelliMatrix::B: return "B";
    case SaltelliMatrix::AB: return "AB" + std::to_string(row.column);
  }
  return "?";
}

namespace {

__extension__ typedef unsigned __int128 U128;  // for Lemire's bounded pick

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The finite base rows' values: rows x (d + 2), in saltelliRow order.
struct RowTable {
  std::size_t d = 0, per = 0;
  std::vector<double> v;
  std::size_t rows() const { return per ? v.size() / per : 0; }
  double a(std::size_t r) const { return v[r * per]; }
  double b(std::size_t r) const { return v[r * per + 1]; }
  double ab(std::size_t r, std::size_t i) const { return v[r * per + 2 + i]; }
};

RowTable finiteRows(std::span<const double> values, std::size_t d, std::int64_t& dropped) {
  RowTable t{d, d + 2, {}};
  dropped = 0;
  for (std::size_t r = 0; (r + 1) * t.per <= values.size(); ++r) {
    const auto row = values.subspan(r * t.per, t.per);
    if (std::all_of(row.begin(), row.end(), [](double x) { return std::isfinite(x); }))
      t.v.insert(t.v.end(), row.begin(), row.end());
    else
      ++dropped;
  }
  return t;
}

/// The point estimates over the rows `pick` (indices into the table): mean, V, S_i, ST_i.
struct Point {
  double mean = kNaN, variance = kNaN;
  std::vector<double> first, total;
};

Point estimate(const RowTable& t, const std::vector<std::size_t>& pick) {
  Point p;
  p.first.assign(t.d, kNaN);
  p.total.assign(t.d, kNaN);
  const auto n = static_cast<double>(pick.size());
  if (pick.size() < 2) return p;
  double sum = 0;
  for (const std::size_t r : pick) sum += t.a(r) + t.b(r);
  p.mean = sum / (2 * n);
  double ss = 0;  // V over the 2n values of A and B (Saltelli et al. 2010), centred first
  for (const std::size_t r : pick) ss += (t.a(r) - p.mean) * (t.a(r) - p.mean) + (t.b(r) - p.mean) * (t.b(r) - p.mean);
  p.variance = ss / (2 * n - 1);
  if (!(p.variance > 0)) return p;
  for (std::size_t i = 0; i < t.d; ++i) {
    double s = 0, st = 0;
    for (const std::size_t r : pick) {
      const double da = t.ab(r, i) - t.a(r);
      s += t.b(r) * da;  // Saltelli et al. 2010 eq (b)
      st += da * da;     // Jansen 1999
    }
    p.first[i] = s / n / p.variance;
    p.total[i] = st / (2 * n) / p.variance;
  }
  return p;
}

/// The 2.5% and 97.5% points of xs (sorted in place), NaNs left out.
std::pair<double, double> percentile95(std::vector<double>& xs) {
  xs.erase(std::remove_if(xs.begin(), xs.end(), [](double x) { return !std::isfinite(x); }), xs.end());
  if (xs.empty()) return {kNaN, kNaN};
  std::sort(xs.begin(), xs.end());
  const auto at = [&](double q) {
    const double pos = q * static_cast<double>(xs.size() - 1);
    const auto k = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(k);
    return k + 1 < xs.size() ? xs[k] * (1 - f) + xs[k + 1] * f : xs[k];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace

SobolEstimate sobolIndices(std::span<const double> values, std::size_t d, const SobolOptions& opt) {
  ICETRAJ_CHECK(d >= 1, "sobolIndices: no inputs");
  SobolEstimate e;
  const RowTable t = finiteRows(values, d, e.dropped);
  const std::size_t n = t.rows();
  e.rows = static_cast<std::int64_t>(n);
  std::vector<std::size_t> all(n);
  for (std::size_t r = 0; r < n; ++r) all[r] = r;
  const Point p = estimate(t, all);
  e.mean = p.mean;
  e.variance = p.variance;
  // Bootstrap: the same resampled rows for every input (Philox keyed by seed, counted by
  // (resample, draw)); the bound of a pick is the high word of a 64 x 64-bit product (Lemire).
  std::vector<std::vector<double>> bs_first(d), bs_total(d);
  std::vector<std::size_t> pick(n);
  for (int b = 0; b < opt.bootstrap && n >= 2; ++b) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint64_t w = detail::philoxWords(opt.seed, detail::kBootstrapStream, static_cast<std::uint64_t>(b), k, 0, 0)[0];
      pick[k] = static_cast<std::size_t>((static_cast<U128>(w) * n) >> 64);
    }
    const Point q = estimate(t, pick);
    for (std::size_t i = 0; i < d; ++i) {
      bs_first[i].push_back(q.first[i]);
      bs_total[i].push_back(q.total[i]);
    }
  }
  for (std::size_t i = 0; i < d; ++i) {
    SobolIndex s;
    s.first = p.first[i];
    s.total = p.total[i];
    std::tie(s.first_lo, s.first_hi) = percentile95(bs_first[i]);
    std::tie(s.total_lo, s.total_hi) = percentile95(bs_total[i]);
    e.inputs.push_back(s);
  }
  return e;
}

}  // namespace icetraj::io
