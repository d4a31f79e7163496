#pragma once
// The iterative alternative to SparseCholesky (potential_cholmod.hpp) for large 3D systems:
// conjugate gradients preconditioned by an incomplete Cholesky factor (Eigen's
// IncompleteCholesky: threshold ICT with limited fill, Lin & More 1999, on an AMD ordering).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flowgen/detail/potential_cholmod.hpp"

namespace icetraj::flowgen::detail {

class SparseConjugateGradient {
 public:
  /// Same input as SparseCholesky. Throws icetraj::InputError naming `source` when the incomplete
  /// factorisation breaks down.
  SparseConjugateGradient(std::int64_t n, std::vector<Triplet>&& upper, double tolerance, const std::string& source);
  ~SparseConjugateGradient();
  SparseConjugateGradient(const SparseConjugateGradient&) = delete;
  SparseConjugateGradient& operator=(const SparseConjugateGradient&) = delete;

  /// Solves each of the `count` right-hand sides in place; throws InputError when CG stalls.
  void solve(std::vector<double>& rhs, int count);
  double relativeResidual(const std::vector<double>& x, const std::vector<double>& b, int count) const;
  long long factorNonzeros() const;
  int iterations() const { return iterations_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int iterations_ = 0;
};

}  // namespace icetraj::flowgen::detail
