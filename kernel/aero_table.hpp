#pragma once
// Tabulated 3/4-DOF aerodynamics: CL, CD, Cm and CSF versus the angle of attack (thesis section
// 3.4.1: the rectangular plate and semicircular shell data of Figs 3.35-3.40 come as such tables).
// The table covers one 360-deg period and is interpolated linearly and periodically.
#include <cstddef>
#include <string>
#include <vector>

#include "kernel/error.hpp"

namespace icetraj::kernel {

/**
 * Bad table data, found by a table constructor. The message reads "row 14: <detail>"; row() and
 * otherRow() (1-based data rows, 0 when the fault is not one row's) let a file reader restate
 * the fault with file line numbers.
 */
class TableRowError : public InputError {
 public:
  TableRowError(std::string who, int row, int other_row, std::string detail);
  int row() const noexcept { return row_; }                       ///< 1-based data row at fault; 0: the whole table
  int otherRow() const noexcept { return other_row_; }            ///< the row it clashes with (duplicates); 0: none
  const std::string& detail() const noexcept { return detail_; }  ///< what is wrong, without the row

 private:
  int row_;
  int other_row_;
  std::string detail_;
};

/// Aerodynamic coefficients of the 3/4-DOF models at one angle of attack.
struct AeroCoeffs1 {
  double cl, cd, cm, csf;
};

/**
 * CL, CD, Cm, CSF versus alpha, periodic with period 2 pi, linearly interpolated.
 *
 * eval() is O(1): a uniform bucket index over the period gives the segment directly (no binary
 * search), and it neither allocates nor throws, so it can sit in the RK4 stage loop.
 *
 * @param alpha_rad strictly increasing; the rows span one period: last < first + 2 pi, or
 *                  last == first + 2 pi (within 1e-9 rad) with that row equal to the first
 *                  (it is then dropped)
 * @param cl,cd,cm,csf one value per row, finite
 * @warning throws TableRowError (an InputError) naming the 1-based row at fault.
 */
class AeroTable1D {
 public:
  AeroTable1D(std::vector<double> alpha_rad, std::vector<double> cl, std::vector<double> cd, std::vector<double> cm,
              std::vector<double> csf);

  /// Coefficients at alpha (radians, any value: wrapped into the period). NaN in, NaN out.
  AeroCoeffs1 eval(double alpha_rad) const noexcept;

  /// Number of distinct rows kept (the closing row at first + 2 pi is dropped).
  std::size_t size() const noexcept { return alpha_.size(); }
  /// Row i (0-based) as stored: alpha in radians, increasing from alphaRad(0).
  double alphaRad(std::size_t i) const { return alpha_[i]; }
  AeroCoeffs1 row(std::size_t i) const;

 private:
  // Segment i runs from row i to row i + 1 (the last one to row 0, one period on).
  struct Segment {
    double t0;      // start, radians after alpha_[0]
    double inv_dt;  // 1 / length
    double v[4];    // cl, cd, cm, csf at the start
    double dv[4];   // change over the segment
  };
  std::vector<double> alpha_;
  std::vector<AeroCoeffs1> rows_;
  std::vector<Segment> seg_;
  std::vector<int> bucket_;  // bucket k covers [k h, (k+1) h): first segment that can hold it
  double alpha0_ = 0.0;
  double inv_h_ = 0.0;
};

}  // namespace icetraj::kernel
