#include "rprime/experiment/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace rprime::experiment {
namespace {

constexpr std::size_t exact_limit = 50;

// Sum over tie groups of (t^3 - t), from sorted ranks/values.
double tie_term(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < xs.size();) {
    std::size_t j = i;
    while (j < xs.size() && xs[j] == xs[i]) ++j;
    const auto t = static_cast<double>(j - i);
    sum += t * t * t - t;
    i = j;
  }
  return sum;
}

bool has_ties(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  return std::adjacent_find(xs.begin(), xs.end()) != xs.end();
}

// Null distribution of W+ for n untied ranks: pmf[k] = P(W+ = k).
std::vector<double> signed_rank_pmf(std::size_t n) {
  const std::size_t max_sum = n * (n + 1) / 2;
  std::vector<double> count(max_sum + 1, 0.0);
  count[0] = 1.0;
  for (std::size_t r = 1; r <= n; ++r) {
    for (std::size_t k = max_sum; k >= r; --k) count[k] += count[k - r];
  }
  const double total = std::ldexp(1.0, static_cast<int>(n));
  for (double& c : count) c /= total;
  return count;
}

// Null distribution of U for samples of size m and n, no ties:
// pmf[u] = P(U = u), u in 0..m*n.
std::vector<double> mann_whitney_pmf(std::size_t m, std::size_t n) {
  const std::size_t width = m * n + 1;
  // f[i][u] holds the number of arrangements of i x's and j y's with U = u,
  // for the current j; f(i,j,u) = f(i-1,j,u-j) + f(i,j-1,u).
  std::vector<std::vector<double>> f(m + 1, std::vector<double>(width, 0.0));
  for (std::size_t i = 0; i <= m; ++i) f[i][0] = 1.0;  // j = 0
  for (std::size_t j = 1; j <= n; ++j) {
    for (std::size_t i = 1; i <= m; ++i) {
      for (std::size_t u = width; u-- > j;) f[i][u] += f[i - 1][u - j];
    }
  }
  std::vector<double> pmf = f[m];
  const double total = std::accumulate(pmf.begin(), pmf.end(), 0.0);
  for (double& p : pmf) p /= total;
  return pmf;
}

}  // namespace

double normal_sf(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

summary_stats describe(const std::vector<double>& xs) {
  summary_stats s;
  s.n = xs.size();
  if (xs.empty()) return s;
  const double n = static_cast<double>(xs.size());
  s.mean = std::accumulate(xs.begin(), xs.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : xs) ss += (x - s.mean) * (x - s.mean);
  s.sd = xs.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  std::vector<double> sorted = xs;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const std::size_t h = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[h] : 0.5 * (sorted[h - 1] + sorted[h]);
  return s;
}

std::vector<double> rank_average(const std::vector<double>& xs) {
  std::vector<std::size_t> idx(xs.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  std::vector<double> ranks(xs.size(), 0.0);
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j < idx.size() && xs[idx[j]] == xs[idx[i]]) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1..j
    for (std::size_t k = i; k < j; ++k) ranks[idx[k]] = mid;
    i = j;
  }
  return ranks;
}

test_result wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y) {
  test_result res;
  if (x.size() != y.size()) {
    res.note = "paired samples differ in size";
    return res;
  }
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] != y[i]) d.push_back(x[i] - y[i]);
  }
  res.n = d.size();
  if (d.empty()) {
    res.note = "all paired differences are zero";
    return res;
  }
  std::vector<double> mag(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) mag[i] = std::fabs(d[i]);
  const std::vector<double> r = rank_average(mag);
  double w_plus = 0.0;
  double w_minus = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) (d[i] > 0 ? w_plus : w_minus) += r[i];
  res.statistic = std::min(w_plus, w_minus);
  const auto n = static_cast<double>(d.size());

  if (d.size() <= exact_limit && !has_ties(mag)) {
    res.exact = true;
    const std::vector<double> pmf = signed_rank_pmf(d.size());
    const auto k = static_cast<std::size_t>(std::lround(w_plus));
    if (k == (pmf.size() - 1) / 2) {
      res.p = 1.0;
    } else {
      const double lower = std::accumulate(pmf.begin(), pmf.begin() + static_cast<std::ptrdiff_t>(k) + 1, 0.0);
      const double upper = std::accumulate(pmf.begin() + static_cast<std::ptrdiff_t>(k), pmf.end(), 0.0);
      res.p = std::clamp(2.0 * std::min(lower, upper), 0.0, 1.0);
    }
    return res;
  }
  const double mean = n * (n + 1.0) / 4.0;
  const double var = (n * (n + 1.0) * (2.0 * n + 1.0) - 0.5 * tie_term(r)) / 24.0;
  if (var <= 0.0) {
    res.note = "zero variance";
    return res;
  }
  const double t = res.statistic;
  const double cc = t > mean ? 0.5 : (t < mean ? -0.5 : 0.0);
  const double z = (t - mean - cc) / std::sqrt(var);
  res.p = std::clamp(2.0 * normal_sf(std::fabs(z)), 0.0, 1.0);
  return res;
}

test_result mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  test_result res;
  res.n = x.size() + y.size();
  if (x.empty() || y.empty()) {
    res.note = "a sample is empty";
    return res;
  }
  std::vector<double> pooled = x;
  pooled.insert(pooled.end(), y.begin(), y.end());
  const std::vector<double> r = rank_average(pooled);
  const auto n1 = static_cast<double>(x.size());
  const auto n2 = static_cast<double>(y.size());
  const double r1 = std::accumulate(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(x.size()), 0.0);
  const double u1 = r1 - n1 * (n1 + 1.0) / 2.0;
  const double u2 = n1 * n2 - u1;
  const double u = std::max(u1, u2);
  res.statistic = u1;

  if (x.size() <= exact_limit && y.size() <= exact_limit && !has_ties(pooled)) {
    res.exact = true;
    const std::vector<double> pmf = mann_whitney_pmf(x.size(), y.size());
    const auto k = static_cast<std::size_t>(std::lround(u));
    const double sf = std::accumulate(pmf.begin() + static_cast<std::ptrdiff_t>(k), pmf.end(), 0.0);
    res.p = std::clamp(2.0 * sf, 0.0, 1.0);
    return res;
  }
  const double n = n1 + n2;
  const double var = n1 * n2 / 12.0 * ((n + 1.0) - tie_term(pooled) / (n * (n - 1.0)));
  if (var <= 0.0) {
    res.note = "zero variance (all values equal)";
    return res;
  }
  const double z = (u - n1 * n2 / 2.0 - 0.5) / std::sqrt(var);
  res.p = std::clamp(2.0 * normal_sf(z), 0.0, 1.0);
  return res;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m, 1.0);
  double running = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const double scaled = std::min(1.0, static_cast<double>(m - i) * p[order[i]]);
    running = std::max(running, scaled);
    adj[order[i]] = running;
  }
  return adj;
}

}  // namespace rprime::experiment
