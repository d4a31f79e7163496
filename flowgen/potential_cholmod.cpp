#include "flowgen/detail/potential_cholmod.hpp"

#include <cholmod.h>

#include <cmath>

#include "kernel/error.hpp"

namespace icetraj::flowgen::detail {

// The 64-bit-index interface (cholmod_l_*): a 3D factor can pass 2^31 entries.
struct SparseCholesky::Impl {
  cholmod_common common{};
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  std::int64_t n = 0;
  double lnz = 0;
  Impl() { cholmod_l_start(&common); }
  ~Impl() {
    if (L) cholmod_l_free_factor(&L, &common);
    if (A) cholmod_l_free_sparse(&A, &common);
    cholmod_l_finish(&common);
  }
};

namespace {
[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": potential solver: " + what);
}
}  // namespace

SparseCholesky::SparseCholesky(std::int64_t n, std::vector<Triplet>&& upper, const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = n;
  m.common.print = 0;  // errors come back through common.status, not stderr
  const std::size_t nnz = upper.size();
  cholmod_triplet* T = cholmod_l_allocate_triplet(n, n, nnz, /*stype: upper*/ 1, CHOLMOD_REAL, &m.common);
  if (!T) fail(source, "out of memory for " + std::to_string(nnz) + " matrix entries");
  auto* ti = static_cast<SuiteSparse_long*>(T->i);
  auto* tj = static_cast<SuiteSparse_long*>(T->j);
  auto* tx = static_cast<double*>(T->x);
  for (std::size_t k = 0; k < nnz; ++k) ti[k] = upper[k].row, tj[k] = upper[k].col, tx[k] = upper[k].value;
  T->nnz = nnz;
  std::vector<Triplet>().swap(upper);
  m.A = cholmod_l_triplet_to_sparse(T, nnz, &m.common);  // sums duplicates
  cholmod_l_free_triplet(&T, &m.common);
  if (!m.A) fail(source, "out of memory assembling the matrix");
  m.L = cholmod_l_analyze(m.A, &m.common);
  if (!m.L) fail(source, "CHOLMOD analysis failed (status " + std::to_string(m.common.status) + ")");
  m.lnz = m.common.lnz;
  const int ok = cholmod_l_factorize(m.A, m.L, &m.common);
  if (!ok || m.common.status == CHOLMOD_NOT_POSDEF || m.L->minor < static_cast<std::size_t>(n))
    fail(source, "the system matrix is singular or not positive definite (column " + std::to_string(m.L->minor) +
                     " of " + std::to_string(n) +
                     "): a part of the domain without a far-field node, or degenerate cells");
  if (m.common.status != CHOLMOD_OK)
    fail(source, "CHOLMOD factorisation failed (status " + std::to_string(m.common.status) + ")");
}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::solve(std::vector<double>& rhs, int count) const {
  Impl& m = *impl_;
  cholmod_dense B{};
  B.nrow = m.n, B.ncol = count, B.nzmax = m.n * count, B.d = m.n;
  B.x = rhs.data(), B.xtype = CHOLMOD_REAL, B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_l_solve(CHOLMOD_A, m.L, &B, &m.common);
  ICETRAJ_CHECK(X != nullptr, "cholmod_l_solve failed");
  const auto* x = static_cast<const double*>(X->x);
  for (std::size_t k = 0; k < rhs.size(); ++k) rhs[k] = x[k];
  cholmod_l_free_dense(&X, &m.common);
}

double SparseCholesky::relativeResidual(const std::vector<double>& x, const std::vector<double>& b, int count) const {
  Impl& m = *impl_;
  std::vector<double> r = b, xc = x;
  auto dense = [&](std::vector<double>& v) {
    cholmod_dense D{};
    D.nrow = m.n, D.ncol = count, D.nzmax = m.n * count, D.d = m.n;
    D.x = v.data(), D.xtype = CHOLMOD_REAL, D.dtype = CHOLMOD_DOUBLE;
    return D;
  };
  cholmod_dense X = dense(xc), R = dense(r);
  double minus_one[2] = {-1, 0}, one[2] = {1, 0};
  cholmod_l_sdmult(m.A, 0, minus_one, one, &X, &R, &m.common);  // R = b - A x
  double worst = 0;
  for (int c = 0; c < count; ++c) {
    double rr = 0, bb = 0;
    for (std::int64_t i = 0; i < m.n; ++i) rr += r[c * m.n + i] * r[c * m.n + i], bb += b[c * m.n + i] * b[c * m.n + i];
    worst = std::fmax(worst, bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr));
  }
  return worst;
}

long long SparseCholesky::factorNonzeros() const { return static_cast<long long>(impl_->lnz); }

}  // namespace icetraj::flowgen::detail
