#include <catch2/catch.hpp>

#include "rprime/experiment/stats.hpp"

using rprime::experiment::describe;
using rprime::experiment::holm_adjust;
using rprime::experiment::mann_whitney_u;
using rprime::experiment::rank_average;
using rprime::experiment::wilcoxon_signed_rank;

TEST_CASE("describe gives mean, sample sd, min, max and median") {
  const auto s = describe({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  CHECK(s.n == 8);
  CHECK(s.mean == Approx(5.0));
  CHECK(s.sd == Approx(2.138089935));
  CHECK(s.min == 2.0);
  CHECK(s.max == 9.0);
  CHECK(s.median == Approx(4.5));
  CHECK(describe({}).n == 0);
  CHECK(describe({3.0}).sd == 0.0);
}

TEST_CASE("rank_average gives tied values the mean of their ranks") {
  const auto r = rank_average({10.0, 20.0, 10.0, 30.0, 20.0, 20.0});
  const std::vector<double> want{1.5, 4.0, 1.5, 6.0, 4.0, 4.0};
  CHECK(r == want);
}

TEST_CASE("wilcoxon exact p for all-positive differences is 2/2^n") {
  const auto r = wilcoxon_signed_rank({2, 4, 6, 8, 10}, {1, 2, 3, 4, 5});
  CHECK(r.exact);
  CHECK(r.n == 5);
  CHECK(r.statistic == 0.0);
  CHECK(r.p == Approx(2.0 / 32.0));
}

TEST_CASE("wilcoxon drops zero differences and is symmetric in its arguments") {
  const std::vector<double> x{5, 3, 8, 1, 9, 4, 7};
  const std::vector<double> y{5, 1, 2, 2, 3, 4, 1};
  const auto a = wilcoxon_signed_rank(x, y);
  const auto b = wilcoxon_signed_rank(y, x);
  CHECK(a.n == 5);
  CHECK(a.p == Approx(b.p));
  CHECK(a.statistic == b.statistic);
}

TEST_CASE("wilcoxon reports why it cannot run") {
  CHECK_FALSE(wilcoxon_signed_rank({1, 2}, {1}).note.empty());
  const auto z = wilcoxon_signed_rank({1, 2, 3}, {1, 2, 3});
  CHECK(z.p == 1.0);
  CHECK_FALSE(z.note.empty());
}

TEST_CASE("mann-whitney exact p for fully separated samples is 2/C(n,m)") {
  const auto r = mann_whitney_u({1, 2, 3}, {4, 5, 6});
  CHECK(r.exact);
  CHECK(r.statistic == 0.0);
  CHECK(r.p == Approx(2.0 / 20.0));
}

TEST_CASE("mann-whitney with ties falls back to the normal approximation") {
  const auto r = mann_whitney_u({1, 2, 2, 3, 3, 3}, {2, 3, 4, 4, 5, 6});
  CHECK_FALSE(r.exact);
  CHECK(r.p > 0.0);
  CHECK(r.p < 1.0);
  CHECK(mann_whitney_u({}, {1}).p == 1.0);
  CHECK(mann_whitney_u({2, 2}, {2, 2}).p == 1.0);
}

TEST_CASE("holm adjusts step-down, keeps monotonicity and input order, and caps at 1") {
  // Hand-computed: sorted 0.005, 0.01, 0.03, 0.04 -> 4*0.005, 3*0.01, 2*0.03, max(1*0.04, 0.06).
  const auto a = holm_adjust({0.01, 0.04, 0.03, 0.005});
  REQUIRE(a.size() == 4);
  CHECK(a[0] == Approx(0.03));
  CHECK(a[1] == Approx(0.06));
  CHECK(a[2] == Approx(0.06));
  CHECK(a[3] == Approx(0.02));
  const auto capped = holm_adjust({0.5, 0.6});
  CHECK(capped[0] == 1.0);
  CHECK(capped[1] == 1.0);
  CHECK(holm_adjust({0.0123}) == std::vector<double>{0.0123});
  CHECK(holm_adjust({}).empty());
  // Equal p-values get equal adjusted values: 3 * 0.01 for all three.
  const auto tied = holm_adjust({0.01, 0.01, 0.01});
  for (double v : tied) CHECK(v == Approx(0.03));
}
