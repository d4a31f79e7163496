#pragma once
// Global sensitivity by Sobol indices (pure estimators, no campaign): the Saltelli design's rows
// and the first-order (Saltelli et al. 2010) and total (Jansen 1999) index estimators, with
// bootstrap intervals from a counter-based stream (deterministic for a seed).
//
// A Saltelli design of N base rows and d inputs draws two N x d matrices A and B from one
// 2d-dimensional design (A: columns 0 .. d-1, B: columns d .. 2d-1) and d more, AB_i: A with
// its column i taken from B. Its N (d + 2) rows are ordered by base row: row r's A, B, AB_0, ...,
// AB_(d-1) are rows r (d + 2) + 0, 1, 2, ..., d + 1, so any prefix of whole base rows is a smaller
// design of its own.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace icetraj::io {

/// Which matrix a row of a Saltelli design belongs to.
enum class SaltelliMatrix : std::uint8_t { A, B, AB };

/// One row of a Saltelli design: its base row r and matrix (AB: with `column` from B).
struct SaltelliRow {
  std::int64_t base = 0;
  SaltelliMatrix matrix = SaltelliMatrix::A;
  std::size_t column = 0;  // AB_i: i
};

/// The row `sample` (0 .. N (d + 2) - 1) of a Saltelli design of d inputs.
SaltelliRow saltelliRow(std::int64_t sample, std::size_t d);
/// The column of the 2d-dimensional base design that input j of `row` takes: j (from A) or
/// d + j (from B).
std::size_t saltelliColumn(const SaltelliRow& row, std::size_t j, std::size_t d);
/// "A", "B" or "AB<i>".
std::string saltelliLabel(const SaltelliRow& row);

/// One input's indices with their bootstrap 95% percentile intervals.
struct SobolIndex {
  double first = 0, first_lo = 0, first_hi = 0;  // S_i (Saltelli 2010)
  double total = 0, total_lo = 0, total_hi = 0;  // ST_i (Jansen 1999)
};

/// The indices of one output: every input's, the base rows used, and the output's mean and
/// variance (over the A and B rows). A constant output (variance 0) or fewer than 2 rows: NaN
/// indices.
struct SobolEstimate {
  std::int64_t rows = 0;      // base rows used (those whose d + 2 values are all finite)
  std::int64_t dropped = 0;   // base rows left out: a non-finite value among their d + 2
  double mean = 0, variance = 0;
  std::vector<SobolIndex> inputs;
};

struct SobolOptions {
  int bootstrap = 500;         // resamples of the base rows (0: no intervals, NaN bounds)
  std::uint64_t seed = 1;      // of the resampling stream
};

/**
 * Sobol indices of one output from its values at the rows of a Saltelli design (saltelliRow
 * order; a trailing incomplete base row is ignored). With V the variance of the A and B values:
 * S_i = mean(f_B (f_ABi - f_A)) / V (Saltelli et al. 2010, Table 2 (b)) and
 * ST_i = mean((f_A - f_ABi)^2) / (2 V) (Jansen 1999). A base row with a non-finite value (NaN:
 * the output does not exist for that trajectory) is left out of every index. The intervals
 * resample the base rows with replacement (the same resamples for every input and, for one seed,
 * for every output), each draw from Philox keyed by (seed, resample, draw).
 */
SobolEstimate sobolIndices(std::span<const double> values, std::size_t d, const SobolOptions& opt = {});

}  // namespace icetraj::io
