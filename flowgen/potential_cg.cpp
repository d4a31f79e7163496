#include "flowgen/detail/potential_cg.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>

#include "kernel/error.hpp"

namespace icetraj::flowgen::detail {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct SparseConjugateGradient::Impl {
  SpMat A;  // upper triangle only; CG and the preconditioner read it as self-adjoint
  Eigen::ConjugateGradient<SpMat, Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Upper>> cg;
  std::string source;
};

SparseConjugateGradient::SparseConjugateGradient(std::int64_t n, std::vector<Triplet>&& upper, double tolerance,
                                                 const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.source = source;
  {
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(upper.size());
    for (const Triplet& e : upper) t.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
    std::vector<Triplet>().swap(upper);
    m.A.resize(static_cast<int>(n), static_cast<int>(n));
    m.A.setFromTriplets(t.begin(), t.end());  // sums duplicates
  }
  m.cg.setTolerance(tolerance);
  m.cg.setMaxIterations(std::max<int>(1000, static_cast<int>(n / 10)));
  m.cg.compute(m.A);
  if (m.cg.preconditioner().info() != Eigen::Success)
    throw InputError(source + ": potential solver: the incomplete Cholesky factorisation failed (matrix not SPD?)");
}

SparseConjugateGradient::~SparseConjugateGradient() = default;

void SparseConjugateGradient::solve(std::vector<double>& rhs, int count) {
  Impl& m = *impl_;
  const Eigen::Index n = m.A.rows();
  // The right-hand sides are independent: one CG per OpenMP thread (the matrix and the incomplete
  // factor are only read; Eigen's solver object keeps per-solve state, so call its kernel directly).
  const auto self_adjoint = m.A.selfadjointView<Eigen::Upper>();
  const auto& precond = m.cg.preconditioner();
  const Eigen::Index max_iterations = m.cg.maxIterations();
  const double tolerance = m.cg.tolerance();
  std::vector<Eigen::Index> iterations(count, max_iterations);
  std::vector<double> error(count, tolerance);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < count; ++k) {
    Eigen::Map<Eigen::VectorXd> b(rhs.data() + k * n, n);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    Eigen::internal::conjugate_gradient(self_adjoint, b, x, precond, iterations[k], error[k]);
    b = x;
  }
  for (int k = 0; k < count; ++k) {
    iterations_ = std::max(iterations_, static_cast<int>(iterations[k]));
    if (!(error[k] <= tolerance))
      throw InputError(m.source + ": potential solver: CG did not converge in " + std::to_string(iterations[k]) +
                       " iterations (error " + std::to_string(error[k]) + ")");
  }
}

double SparseConjugateGradient::relativeResidual(const std::vector<double>& x, const std::vector<double>& b,
                                                 int count) const {
  const Impl& m = *impl_;
  const Eigen::Index n = m.A.rows();
  double worst = 0;
  for (int k = 0; k < count; ++k) {
    Eigen::Map<const Eigen::VectorXd> xk(x.data() + k * n, n), bk(b.data() + k * n, n);
    const Eigen::VectorXd r = bk - m.A.selfadjointView<Eigen::Upper>() * xk;
    const double nb = bk.norm();
    worst = std::max(worst, nb > 0 ? r.norm() / nb : r.norm());
  }
  return worst;
}

long long SparseConjugateGradient::factorNonzeros() const {
  return static_cast<long long>(impl_->cg.preconditioner().matrixL().nonZeros());
}

}  // namespace icetraj::flowgen::detail
