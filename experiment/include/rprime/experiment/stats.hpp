// Descriptive statistics and the two rank tests the experiment reports.
// Host-only (double precision, std::vector).
//
// Both tests are two-sided and drop nothing but what is stated below.
//
// Wilcoxon signed-rank (paired): d_i = x_i - y_i; zero differences are
// dropped (Wilcoxon's method). With n <= 50 remaining differences and no
// ties among |d|, the p-value is exact (the null distribution of W+ by
// dynamic programming). Otherwise it is the normal approximation with the
// tie correction of the variance and a continuity correction of 0.5.
// These match scipy.stats.wilcoxon(x, y, method="exact") and
// (method="approx", correction=True) respectively.
//
// Mann-Whitney U (unpaired): U1 is x's statistic. With both samples of size
// <= 50 and no ties in the pooled sample the p-value is exact; otherwise the
// normal approximation with tie and continuity corrections. These match
// scipy.stats.mannwhitneyu(x, y, method="exact"/"asymptotic").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rprime::experiment {

// Descriptive statistics of a sample.
struct summary_stats {
  std::size_t n = 0;  // sample size
  double mean = 0.0;  // arithmetic mean
  double sd = 0.0;  // sample standard deviation (n - 1); 0 when n < 2
  double min = 0.0;  // smallest value
  double max = 0.0;  // largest value
  double median = 0.0;  // middle value (mean of the two middle ones for even n)
};

// Returns: n, mean, sd, min, max, median of xs (all 0 when xs is empty).
summary_stats describe(const std::vector<double>& xs);

// The outcome of a two-sided rank test.
struct test_result {
  double statistic = 0.0;  // Wilcoxon: min(W+, W-); Mann-Whitney: U1 of x
  double p = 1.0;          // two-sided; 1.0 when the test is undefined
  bool exact = false;      // exact null distribution, not the normal approximation
  std::size_t n = 0;       // Wilcoxon: non-zero differences; Mann-Whitney: n_x + n_y
  std::string note;        // non-empty when the test could not be run, and why
};

// Paired two-sided Wilcoxon signed-rank test of x against y.
// pre-condition checked: x.size() == y.size(); otherwise note says so, p = 1.
// All-zero differences give p = 1 with a note.
test_result wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y);

// Unpaired two-sided Mann-Whitney U test of x against y.
// Empty samples give p = 1 with a note.
test_result mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

// Mid-ranks (1-based, ties get the mean of their positions), as
// scipy.stats.rankdata(method="average").
std::vector<double> rank_average(const std::vector<double>& xs);

// Holm-Bonferroni step-down adjustment of m p-values (family-wise error
// control). Sorting p ascending, adjusted p_(i) = max over j <= i of
// min(1, (m - j + 1) * p_(j)) (1-based i, j); returned in the input order.
// Ties keep their input order. Matches
// statsmodels.stats.multitest.multipletests(p, method="holm")[1].
std::vector<double> holm_adjust(const std::vector<double>& p);

// Upper tail of the standard normal, P(Z >= z).
double normal_sf(double z);

}  // namespace rprime::experiment
