#include "io/analysis/subset_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "io/analysis/detail/philox_stream.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

namespace {

/// A level's N points: z (N x d), g, and the chain and step of each (chain-major).
struct Population {
  std::vector<double> z, g;
  std::vector<std::int64_t> chain, step;
  std::size_t size() const { return g.size(); }
};

/// The Philox words of (level, chain, step, dimension).
std::array<std::uint64_t, 4> words(const SubsetOptions& opt, int level, std::int64_t chain, std::int64_t step, std::size_t j) {
  return detail::philoxWords(opt.seed, detail::kSubsetStream, static_cast<std::uint64_t>(level),
                             static_cast<std::uint64_t>(chain), static_cast<std::uint64_t>(step), j);
}

/// Evaluates the batch and checks the callback's answer.
std::vector<double> evaluate(const LimitStateBatch& limit, const SubsetBatch& batch) {
  std::vector<double> g;
  limit(batch, g);
  if (g.size() != batch.count()) throw Error("subset simulation: the limit state returned the wrong number of values");
  for (const double x : g)
    if (std::isnan(x)) throw Error("subset simulation: the limit state returned NaN");
  return g;
}

/// Level 0: N independent standard normal points (Box-Muller on two deviates of each
/// (0, k, 0, j)), evaluated in one batch.
Population levelZero(std::size_t d, const SubsetOptions& opt, const LimitStateBatch& limit) {
  SubsetBatch b;
  b.level = 0;
  b.d = d;
  const auto n = static_cast<std::size_t>(opt.samples_per_level);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < d; ++j) {
      const auto w = words(opt, 0, static_cast<std::int64_t>(k), 0, j);
      b.z.push_back(std::sqrt(-2 * std::log(detail::unitOpen(w[0]))) * std::cos(2 * M_PI * detail::unitOpen(w[1])));
    }
    b.chain.push_back(static_cast<std::int64_t>(k));
    b.step.push_back(0);
  }
  Population p{b.z, evaluate(limit, b), b.chain, b.step};
  return p;
}

/// The population's indices from best (smallest g) to worst, ties by index: deterministic.
std::vector<std::size_t> ranked(const Population& p) {
  std::vector<std::size_t> idx(p.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p.g[a] < p.g[b]; });
  return idx;
}

/// The correlation factor gamma of a population made of chains of length ns (chain-major), for
/// the indicator g <= b (Au & Beck 2001 eqs 25-29); its fraction p.
double chainGamma(const Population& pop, std::size_t ns, double b, double p) {
  const std::size_t n = pop.size(), nc = n / ns;
  const double r0 = p * (1 - p);
  if (ns < 2 || !(r0 > 0)) return 0;
  double gamma = 0;
  for (std::size_t k = 1; k < ns; ++k) {
    double sum = 0;
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t l = 0; l + k < ns; ++l)
        sum += double(pop.g[c * ns + l] <= b) * double(pop.g[c * ns + l + k] <= b);
    const double rk = sum / double(n - k * nc) - p * p;  // eq 27
    gamma += 2 * (1 - double(k) / double(ns)) * rk / r0;  // eq 29
  }
  return gamma;
}

/// The next population: nc chains of ns states from the seeds (the nc best), advanced in lockstep
/// by modified Metropolis in {g <= b}; one batch per step holds the candidates that moved.
Population nextLevel(const Population& prev, const std::vector<std::size_t>& order, double b, int level, std::size_t d,
                     const SubsetOptions& opt, const LimitStateBatch& limit, SubsetLevel& stats) {
  const auto n = prev.size();
  const auto ns = static_cast<std::size_t>(std::lround(1 / opt.p0)), nc = n / ns;
  Population pop{std::vector<double>(n * d), std::vector<double>(n), std::vector<std::int64_t>(n), std::vector<std::int64_t>(n)};
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t s = order[c];
    std::copy_n(prev.z.begin() + static_cast<std::ptrdiff_t>(s * d), d, pop.z.begin() + static_cast<std::ptrdiff_t>(c * ns * d));
    pop.g[c * ns] = prev.g[s];
  }
  std::int64_t proposed = 0, accepted = 0;
  std::vector<double> cand(d);
  for (std::size_t l = 1; l < ns; ++l) {
    SubsetBatch batch;
    batch.level = level;
    batch.d = d;
    std::vector<std::size_t> moved;  // chains whose candidate differs from the state
    for (std::size_t c = 0; c < nc; ++c) {
      const double* cur = &pop.z[(c * ns + l - 1) * d];
      bool any = false;
      for (std::size_t j = 0; j < d; ++j) {
        // Each component on its own: a uniform proposal about it, kept with probability
        // min(1, phi(xi) / phi(z_j)) (Au & Beck 2001 section 4, step 1).
        const auto w = words(opt, level, static_cast<std::int64_t>(c), static_cast<std::int64_t>(l), j);
        const double xi = cur[j] + opt.proposal_width * (detail::unitOpen(w[0]) - 0.5);
        const double ratio = std::exp(0.5 * (cur[j] * cur[j] - xi * xi));
        const bool keep = detail::unitOpen(w[1]) < ratio;
        cand[j] = keep ? xi : cur[j];
        any = any || keep;
      }
      std::copy(cand.begin(), cand.end(), pop.z.begin() + static_cast<std::ptrdiff_t>((c * ns + l) * d));
      pop.g[c * ns + l] = pop.g[c * ns + l - 1];
      if (!any) continue;
      moved.push_back(c);
      batch.z.insert(batch.z.end(), cand.begin(), cand.end());
      batch.chain.push_back(static_cast<std::int64_t>(c));
      batch.step.push_back(static_cast<std::int64_t>(l));
    }
    proposed += static_cast<std::int64_t>(nc);
    if (moved.empty()) continue;
    const std::vector<double> g = evaluate(limit, batch);
    stats.evaluations += static_cast<std::int64_t>(g.size());
    for (std::size_t k = 0; k < moved.size(); ++k) {
      const std::size_t at = moved[k] * ns + l;
      if (g[k] <= b) {  // step 2: the candidate stays in F_j, or the chain repeats its state
        pop.g[at] = g[k];
        ++accepted;
      } else {
        std::copy_n(pop.z.begin() + static_cast<std::ptrdiff_t>((at - 1) * d), d, pop.z.begin() + static_cast<std::ptrdiff_t>(at * d));
      }
    }
  }
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t l = 0; l < ns; ++l) {
      pop.chain[c * ns + l] = static_cast<std::int64_t>(c);
      pop.step[c * ns + l] = static_cast<std::int64_t>(l);
    }
  stats.acceptance = proposed > 0 ? double(accepted) / double(proposed) : 0;
  return pop;
}

void checkOptions(const SubsetOptions& opt) {
  if (!(opt.p0 > 0 && opt.p0 <= 0.5)) throw InputError("subset simulation: p0 must be in (0, 0.5]");
  const double ns = 1 / opt.p0;
  if (std::abs(ns - std::round(ns)) > 1e-9) throw InputError("subset simulation: 1/p0 must be a whole number");
  const double nc = double(opt.samples_per_level) * opt.p0;
  if (opt.samples_per_level < 2 || std::abs(nc - std::round(nc)) > 1e-9)
    throw InputError("subset simulation: samples_per_level times p0 must be a whole number >= 1");
  if (opt.max_levels < 1) throw InputError("subset simulation: max_levels must be >= 1");
}

}  // namespace

SubsetResult subsetSimulation(std::size_t d, const SubsetOptions& opt, const LimitStateBatch& limit) {
  checkOptions(opt);
  ICETRAJ_CHECK(d >= 1, "subsetSimulation: no dimensions");
  const auto n = static_cast<std::size_t>(opt.samples_per_level);
  const auto ns = static_cast<std::size_t>(std::lround(1 / opt.p0)), nc = n / ns;
  SubsetResult res;
  SubsetLevel stats;
  stats.acceptance = 1;
  stats.evaluations = static_cast<std::int64_t>(n);
  Population pop = levelZero(d, opt, limit);
  double var = 0;
  for (int level = 0;; ++level) {
    const std::vector<std::size_t> order = ranked(pop);
    // The threshold between the nc-th and the next best point; the last level's is 0.
    const double gq = pop.g[order[nc - 1]], gn = pop.g[order[nc]];
    if (!std::isfinite(gq))
      throw SubsetUnreachable("at level " + std::to_string(level) + " fewer than N p0 = " + std::to_string(nc) + " of " +
                              std::to_string(n) + " points have a finite limit state");
    const bool last = gq <= 0 || level + 1 >= opt.max_levels;
    stats.threshold = last ? 0 : (std::isfinite(gn) ? 0.5 * (gq + gn) : gq);
    std::size_t inside = 0;
    for (const double g : pop.g) inside += g <= stats.threshold;
    stats.probability = double(inside) / double(n);
    stats.gamma = level == 0 ? 0 : chainGamma(pop, ns, stats.threshold, stats.probability);
    stats.cov = stats.probability > 0
                    ? std::sqrt((1 - stats.probability) / (stats.probability * double(n)) * (1 + stats.gamma))  // eq 28
                    : INFINITY;
    var += stats.cov * stats.cov;
    res.levels.push_back(stats);
    res.evaluations += stats.evaluations;
    if (last) {
      res.reached = gq <= 0;
      break;
    }
    SubsetLevel next;
    pop = nextLevel(pop, order, stats.threshold, level + 1, d, opt, limit, next);
    stats = next;
  }
  res.probability = 1;
  for (const SubsetLevel& l : res.levels) res.probability *= l.probability;
  res.cov = std::sqrt(var);
  return res;
}

}  // namespace icetraj::io
