// The analysis estimators (io/analysis/): Sobol indices on the Ishigami function (analytic
// indices, Ishigami & Homma 1990; Saltelli et al. 2010) and on a linear function (indices = the
// variance shares), through the campaign's own design (SampleDesign, saltelliRow); subset
// simulation (Au & Beck 2001) on a linear limit state in standard normal space, P = Phi(-beta).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "io/analysis/sobol_indices.hpp"
#include "io/analysis/subset_simulation.hpp"
#include "io/campaign/sampling.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {
namespace {

/// A Saltelli design of n base rows over d unit inputs, from a 2d-dimensional SampleDesign,
/// with f evaluated at every row (in saltelliRow order).
template <class F>
std::vector<double> saltelliValues(SamplingMethod m, std::int64_t n, std::size_t d, F f) {
  const SampleDesign base(m, 7, n, 2 * d);
  std::vector<double> values, u(d);
  for (std::int64_t s = 0; s < n * static_cast<std::int64_t>(d + 2); ++s) {
    const SaltelliRow row = saltelliRow(s, d);
    for (std::size_t j = 0; j < d; ++j) u[j] = base.uniform(row.base, saltelliColumn(row, j, d));
    values.push_back(f(u));
  }
  return values;
}

double ishigami(const std::vector<double>& u) {
  const double x1 = M_PI * (2 * u[0] - 1), x2 = M_PI * (2 * u[1] - 1), x3 = M_PI * (2 * u[2] - 1);
  return std::sin(x1) + 7 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
}

TEST(SaltelliDesign, RowsTakeTheirColumnsFromAOrB) {
  // d = 3: rows A, B, AB0, AB1, AB2 per base row; AB1 takes column 1 from B (design column 4).
  EXPECT_EQ(saltelliRow(12, 3).base, 2);
  EXPECT_EQ(saltelliLabel(saltelliRow(10, 3)), "A");
  EXPECT_EQ(saltelliLabel(saltelliRow(11, 3)), "B");
  EXPECT_EQ(saltelliLabel(saltelliRow(13, 3)), "AB1");
  const SaltelliRow ab1 = saltelliRow(13, 3);
  EXPECT_EQ(saltelliColumn(ab1, 0, 3), 0u);
  EXPECT_EQ(saltelliColumn(ab1, 1, 3), 4u);
  EXPECT_EQ(saltelliColumn(ab1, 2, 3), 2u);
  EXPECT_EQ(saltelliColumn(saltelliRow(11, 3), 2, 3), 5u);
}

TEST(SobolIndices, IshigamiWithinTwoHundredthsAtTwoToTheFourteen) {
  // a = 7, b = 0.1: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2,
  // V2 = a^2/8, V13 = b^2 pi^8 (1/18 - 1/50).
  const double b = 0.1, pi4 = std::pow(M_PI, 4), pi8 = pi4 * pi4;
  const double v = 49.0 / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5;
  const double v1 = 0.5 * std::pow(1 + b * pi4 / 5, 2), v2 = 49.0 / 8, v13 = b * b * pi8 * (1.0 / 18 - 1.0 / 50);
  const double s[3] = {v1 / v, v2 / v, 0}, st[3] = {(v1 + v13) / v, v2 / v, v13 / v};
  EXPECT_NEAR(s[0], 0.3139, 1e-4);
  EXPECT_NEAR(st[2], 0.2437, 1e-4);
  for (const SamplingMethod m : {SamplingMethod::Sobol, SamplingMethod::Random}) {
    const auto values = saltelliValues(m, 1 << 14, 3, ishigami);
    const SobolEstimate e = sobolIndices(values, 3, {200, 3});
    EXPECT_EQ(e.rows, 1 << 14);
    EXPECT_NEAR(e.variance, v, 0.02 * v);
    for (std::size_t i = 0; i < 3; ++i) {
      SCOPED_TRACE("input " + std::to_string(i) + (m == SamplingMethod::Sobol ? " sobol" : " random"));
      std::printf("ishigami %s S%zu %.4f (exact %.4f) ST%zu %.4f (exact %.4f)\n", m == SamplingMethod::Sobol ? "sobol" : "random",
                  i + 1, e.inputs[i].first, s[i], i + 1, e.inputs[i].total, st[i]);
      EXPECT_NEAR(e.inputs[i].first, s[i], 0.02);
      EXPECT_NEAR(e.inputs[i].total, st[i], 0.02);
      // The 95% intervals hold the estimate and are narrow at this size.
      EXPECT_LE(e.inputs[i].first_lo, e.inputs[i].first);
      EXPECT_GE(e.inputs[i].first_hi, e.inputs[i].first);
      EXPECT_LT(e.inputs[i].total_hi - e.inputs[i].total_lo, 0.1);
    }
  }
}

TEST(SobolIndices, LinearFunctionGivesTheVarianceShares) {
  // f = sum c_i u_i, u_i uniform: additive, so S_i = ST_i = c_i^2 / sum c_j^2.
  const std::vector<double> c = {1, 2, 3, 0};
  const auto f = [&](const std::vector<double>& u) { return std::inner_product(c.begin(), c.end(), u.begin(), 0.0); };
  const SobolEstimate e = sobolIndices(saltelliValues(SamplingMethod::Sobol, 1 << 12, 4, f), 4, {100, 1});
  const double sum = 1 + 4 + 9;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(e.inputs[i].first, c[i] * c[i] / sum, 0.01);
    EXPECT_NEAR(e.inputs[i].total, c[i] * c[i] / sum, 0.01);
  }
  EXPECT_NEAR(e.variance, sum / 12, 0.01 * sum / 12);
}

TEST(SobolIndices, NonFiniteRowsAreDroppedAndConstantOutputsHaveNoIndices) {
  const auto f = [](const std::vector<double>& u) { return u[0] < 0.1 ? NAN : u[0] + 0.5 * u[1]; };
  const SobolEstimate e = sobolIndices(saltelliValues(SamplingMethod::Random, 2000, 2, f), 2, {50, 1});
  EXPECT_GT(e.dropped, 0);
  EXPECT_EQ(e.rows + e.dropped, 2000);
  EXPECT_TRUE(std::isfinite(e.inputs[0].first));
  const SobolEstimate k = sobolIndices(std::vector<double>(400, 1.0), 2, {10, 1});
  EXPECT_TRUE(std::isnan(k.inputs[0].first));
  EXPECT_EQ(k.variance, 0);
}

TEST(SobolIndices, BootstrapIsDeterministicForASeed) {
  const auto v = saltelliValues(SamplingMethod::Random, 500, 3, ishigami);
  const SobolEstimate a = sobolIndices(v, 3, {100, 5}), b = sobolIndices(v, 3, {100, 5}), c = sobolIndices(v, 3, {100, 6});
  EXPECT_EQ(a.inputs[1].first_lo, b.inputs[1].first_lo);
  EXPECT_NE(a.inputs[1].first_lo, c.inputs[1].first_lo);
}

/// g(z) = beta - z . a / |a| with a = (1, 2, ..., d): P = Phi(-beta).
LimitStateBatch linearLimitState(double beta, std::int64_t* evaluated = nullptr) {
  return [=](const SubsetBatch& b, std::vector<double>& g) {
    g.resize(b.count());
    double norm = 0;
    for (std::size_t j = 0; j < b.d; ++j) norm += double(j + 1) * double(j + 1);
    norm = std::sqrt(norm);
    for (std::size_t k = 0; k < b.count(); ++k) {
      double s = 0;
      for (std::size_t j = 0; j < b.d; ++j) s += b.z[k * b.d + j] * double(j + 1);
      g[k] = beta - s / norm;
    }
    if (evaluated) *evaluated += static_cast<std::int64_t>(b.count());
  };
}

TEST(SubsetSimulation, LinearLimitStateGivesPhiOfMinusBeta) {
  // Several seeds per beta: the mean is within 3 standard errors of Phi(-beta) (allowing for
  // the estimator's O(1/N) bias), and the spread of the estimates matches the CoV that the
  // estimator reports to within a factor 2 (Au & Beck's estimate takes the levels as
  // uncorrelated).
  constexpr int kSeeds = 24;
  for (const double beta : {2.0, 3.0, 4.0, 5.0}) {
    SCOPED_TRACE("beta " + std::to_string(beta));
    const double exact = 0.5 * std::erfc(beta / std::sqrt(2.0));
    double sum = 0, sum2 = 0, cov = 0;
    for (int s = 0; s < kSeeds; ++s) {
      SubsetOptions opt;
      opt.samples_per_level = 1000;
      opt.seed = 100 + static_cast<std::uint64_t>(s);
      std::int64_t evaluated = 0;
      const SubsetResult r = subsetSimulation(10, opt, linearLimitState(beta, &evaluated));
      ASSERT_TRUE(r.reached);
      EXPECT_EQ(r.evaluations, evaluated);
      // Level 0's N, then at most N (1 - p0) per level (a chain's unmoved steps cost nothing).
      EXPECT_LE(evaluated, 1000 + 900 * static_cast<std::int64_t>(r.levels.size() - 1));
      sum += r.probability;
      sum2 += r.probability * r.probability;
      cov += r.cov / kSeeds;
    }
    const double mean = sum / kSeeds, sd = std::sqrt((sum2 - kSeeds * mean * mean) / (kSeeds - 1));
    std::printf("beta %.0f: P %.4g, mean of %d seeds %.4g, observed CoV %.3f, reported CoV %.3f\n", beta, exact, kSeeds, mean,
                sd / mean, cov);
    EXPECT_NEAR(mean / exact, 1, 3 * cov / std::sqrt(double(kSeeds)) + 0.05);
    EXPECT_GT(sd / mean, cov / 2);
    EXPECT_LT(sd / mean, cov * 2);
  }
}

TEST(SubsetSimulation, LevelsAndDeterminism) {
  SubsetOptions opt;
  opt.samples_per_level = 500;
  const SubsetResult a = subsetSimulation(3, opt, linearLimitState(3.5));
  const SubsetResult b = subsetSimulation(3, opt, linearLimitState(3.5));
  EXPECT_EQ(a.probability, b.probability);
  ASSERT_GE(a.levels.size(), 3u);
  for (std::size_t j = 0; j + 1 < a.levels.size(); ++j) {
    EXPECT_DOUBLE_EQ(a.levels[j].probability, 0.1);
    EXPECT_GT(a.levels[j].threshold, a.levels[j + 1].threshold);
  }
  EXPECT_EQ(a.levels.back().threshold, 0);
  for (std::size_t j = 1; j < a.levels.size(); ++j) EXPECT_GT(a.levels[j].acceptance, 0.2);
}

TEST(SubsetSimulation, RefusesBadOptionsAndInfiniteThresholds) {
  SubsetOptions opt;
  opt.p0 = 0.6;
  EXPECT_THROW(subsetSimulation(2, opt, linearLimitState(3)), InputError);
  opt.p0 = 0;
  EXPECT_THROW(subsetSimulation(2, opt, linearLimitState(3)), InputError);
  opt.p0 = 0.1;
  const LimitStateBatch never = [](const SubsetBatch& b, std::vector<double>& g) { g.assign(b.count(), INFINITY); };
  EXPECT_THROW(subsetSimulation(2, opt, never), SubsetUnreachable);
}

}  // namespace
}  // namespace icetraj::io
