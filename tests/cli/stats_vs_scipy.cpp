// Checks rprime::host's Wilcoxon and Mann-Whitney against scipy.stats on a
// fixed set of cases: small and large samples, with and without ties and
// zero differences. Exit 0 pass, 1 fail, 77 skip (no scipy).
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rprime/experiment/stats.hpp"

namespace {

struct test_case {
  std::string test;
  std::vector<double> x, y;
  rprime::experiment::test_result mine;
};

std::vector<double> sample(std::mt19937_64& g, std::size_t n, bool integer, double shift) {
  std::vector<double> v(n);
  std::normal_distribution<double> d(0.0, 1.0);
  for (auto& e : v) {
    const double z = d(g) + shift;
    e = integer ? std::round(z * 3.0) : z;
  }
  return v;
}

}  // namespace

namespace {

int run(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: cli_stats_vs_scipy CASES.json\n");
    return 2;
  }
  std::mt19937_64 gen(20240601);
  std::vector<test_case> cases;
  for (std::size_t n : {4u, 6u, 9u, 12u, 20u, 30u, 50u, 51u, 80u}) {
    for (bool integer : {false, true}) {
      for (double shift : {0.0, 0.4, 1.2}) {
        test_case w{"wilcoxon", sample(gen, n, integer, shift), sample(gen, n, integer, 0.0), {}};
        w.mine = rprime::experiment::wilcoxon_signed_rank(w.x, w.y);
        if (w.mine.note.empty()) cases.push_back(w);
        test_case m{"mwu", sample(gen, n, integer, shift), sample(gen, n + n / 3, integer, 0.0), {}};
        m.mine = rprime::experiment::mann_whitney_u(m.x, m.y);
        cases.push_back(m);
      }
    }
  }
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : cases) j.push_back({{"test", c.test}, {"x", c.x}, {"y", c.y}, {"exact", c.mine.exact}});
  {
    std::ofstream f(argv[1]);
    f << j.dump();
  }
  const std::string cmd = std::string(RPRIME_PYTHON) + " " + RPRIME_SCIPY_SCRIPT + " " + argv[1];
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    std::fprintf(stderr, "cannot run %s\n", cmd.c_str());
    return 1;
  }
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int rc = ::pclose(p);
  if (WIFEXITED(rc) && WEXITSTATUS(rc) == 77) {
    std::fprintf(stderr, "SKIP: scipy not available for %s (apt-get install python3-scipy)\n", RPRIME_PYTHON);
    return 77;
  }
  if (rc != 0) {
    std::fprintf(stderr, "%s failed (status %d); install python3 and python3-scipy\n", cmd.c_str(), rc);
    return 1;
  }
  const auto ref = nlohmann::json::parse(text);
  if (ref.size() != cases.size()) {
    std::fprintf(stderr, "scipy returned %zu results for %zu cases\n", ref.size(), cases.size());
    return 1;
  }
  int failures = 0, exact = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const double stat = ref[i][0].get<double>();
    const double pv = ref[i][1].get<double>();
    exact += c.mine.exact ? 1 : 0;
    const bool ok = std::fabs(stat - c.mine.statistic) <= 1e-9 * std::fmax(1.0, std::fabs(stat)) &&
                    std::fabs(pv - c.mine.p) <= 1e-9 + 1e-7 * pv;
    if (!ok) {
      ++failures;
      std::fprintf(stderr, "case %zu (%s, n=%zu, exact=%d): mine stat=%.12g p=%.12g, scipy stat=%.12g p=%.12g\n", i,
                   c.test.c_str(), c.x.size(), c.mine.exact ? 1 : 0, c.mine.statistic, c.mine.p, stat, pv);
    }
  }
  std::printf("%zu cases (%d exact), %d mismatches against scipy\n", cases.size(), exact, failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace

// An exception nothing else handled (e.g. std::bad_alloc) ends the program
// with a message and exit status 1, not std::terminate.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cli_stats_vs_scipy: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cli_stats_vs_scipy: unknown exception\n");
  }
  return 1;
}
