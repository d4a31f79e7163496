#pragma once
// A symmetric positive definite sparse matrix factorised once by CHOLMOD (SuiteSparse), then
// solved for any number of right-hand sides. CHOLMOD's types stay in potential_cholmod.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace icetraj::flowgen::detail {

/// One entry of the upper triangle (row <= col); duplicates are summed.
struct Triplet {
  std::int64_t row, col;
  double value;
};

class SparseCholesky {
 public:
  /**
   * Assembles the n x n matrix from its upper-triangle triplets (consumed: the vector is freed
   * once CHOLMOD has its copy), orders it (CHOLMOD's default: AMD, METIS when it predicts less
   * fill) and factorises it (supernodal LL^T where CHOLMOD judges it worth it).
   * @warning throws icetraj::InputError naming `source` when the matrix is not positive definite.
   */
  SparseCholesky(std::int64_t n, std::vector<Triplet>&& upper, const std::string& source);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Solves A x = b for `count` right-hand sides stored one after the other (n each), in place.
  void solve(std::vector<double>& rhs, int count) const;
  /// max over the columns of ||b - A x|| / ||b|| (columns with b = 0: ||b - A x||).
  double relativeResidual(const std::vector<double>& x, const std::vector<double>& b, int count) const;
  /// Nonzeros of the factor L (CHOLMOD's count, after analysis).
  long long factorNonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace icetraj::flowgen::detail
