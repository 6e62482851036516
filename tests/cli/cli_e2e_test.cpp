// The rprime command end to end, in-process, on the simulator: short runs
// so the suite stays fast in Debug builds.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "rprime/core/agent.hpp"

using cli_test::exists;
using cli_test::run_rprime;
using cli_test::slurp;
using cli_test::temp_dir;

namespace {
const std::vector<std::string> short_train{"--teacher-steps", "300", "--steps", "700", "--no-plot"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
}  // namespace

TEST_CASE("train saves a table, eval runs it, train --resume continues from it") {
  temp_dir d;
  REQUIRE(!d.path.empty());
  const auto t = run_rprime(with({"train", "--out", d.path, "--seed", "3"}, short_train));
  INFO(t.out << t.err);
  REQUIRE(t.code == 0);
  CHECK(t.out.find("teacher phase: 300 steps") != std::string::npos);
  CHECK(t.out.find("learning phase: 700 steps") != std::string::npos);
  CHECK(t.out.find("final rho") != std::string::npos);
  for (const char* f : {"table.rpt", "windows.csv", "trajectory.csv", "world.json", "summary.json"}) {
    CHECK(exists(d / f));
  }
  const auto summary = nlohmann::json::parse(slurp(d / "summary.json"));
  CHECK(summary["schema"] == "rprime-train/1");
  CHECK(summary["learn_steps"] == 700);

  const auto e = run_rprime({"eval", d / "table.rpt", "--episodes", "2", "--steps", "300"});
  INFO(e.out << e.err);
  REQUIRE(e.code == 0);
  CHECK(e.out.find("collisions per 1000 steps") != std::string::npos);
  CHECK(e.out.find("stuck episodes") != std::string::npos);

  const auto r = run_rprime({"train", "--resume", d / "table.rpt", "--save", d / "resumed.rpt", "--out", d / "resumed",
                         "--steps", "400", "--no-plot"});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("resumed from") != std::string::npos);
  CHECK(r.out.find("teacher phase: 0 steps") != std::string::npos);  // the teacher already played
  CHECK(exists(d / "resumed.rpt"));
  CHECK(slurp(d / "resumed.rpt") != slurp(d / "table.rpt"));

  const auto insp = run_rprime({"inspect", d / "resumed.rpt"});
  CHECK(insp.code == 0);
  CHECK(insp.out.find("algo qprime") != std::string::npos);  // the default learner (--variant default)
}

TEST_CASE("a whole train run is bit-identical for a seed and differs across seeds") {
  temp_dir d;
  const auto a = run_rprime(with({"train", "--paper", "--out", d / "a", "--seed", "7", "--algo", "r"}, short_train));
  const auto b = run_rprime(with({"train", "--paper", "--out", d / "b", "--seed", "7", "--algo", "r"}, short_train));
  const auto c = run_rprime(with({"train", "--paper", "--out", d / "c", "--seed", "8", "--algo", "r"}, short_train));
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  REQUIRE(c.code == 0);
  CHECK(slurp(d / "a/table.rpt") == slurp(d / "b/table.rpt"));
  CHECK(slurp(d / "a/windows.csv") == slurp(d / "b/windows.csv"));
  CHECK(slurp(d / "a/trajectory.csv") == slurp(d / "b/trajectory.csv"));
  CHECK(slurp(d / "a/table.rpt") != slurp(d / "c/table.rpt"));
}

TEST_CASE("run --learn --log records every step and --save keeps the table") {
  temp_dir d;
  const auto r = run_rprime({"run", "--learn", "--steps", "250", "--log", d / "log.csv", "--save", d / "t.rpt"});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const std::string log = slurp(d / "log.csv");
  std::size_t lines = 0;
  for (char ch : log) lines += ch == '\n' ? 1 : 0;
  CHECK(lines == 251);  // header + one row per step
  CHECK(log.rfind("step,phase,r0,r1,r2,r3,r4,r5,r6,valid_mask,bump_in,state,phi,action", 0) == 0);
  CHECK(exists(d / "t.rpt"));
  const auto g = run_rprime({"run", "--table", d / "t.rpt", "--steps", "100"});
  CHECK(g.code == 0);
  CHECK(g.out.find("greedy: 100 steps") != std::string::npos);
}

TEST_CASE("bad command lines and bad files fail with a clear message and exit 2") {
  temp_dir d;
  auto bad = [](const cli_test::outcome& o, const std::string& want) {
    INFO(o.out << o.err);
    CHECK(o.code == 2);
    CHECK(o.err.find(want) != std::string::npos);
  };
  bad(run_rprime({}), "");
  bad(run_rprime({"fly"}), "fly");
  bad(run_rprime({"train", "--algo", "sarsa"}), "sarsa");
  bad(run_rprime({"train", "--steps", "lots"}), "lots");
  bad(run_rprime({"train", "--world", "no_such_world_anywhere", "--out", d.path}), "no_such_world_anywhere");
  bad(run_rprime({"train", "--beta", "2", "--out", d.path}), "--beta");
  bad(run_rprime({"train", "--half-widths", "150,300,500", "--out", d.path}), "fuzzy bands");
  bad(run_rprime({"eval", d / "missing.rpt"}), "missing.rpt");
  bad(run_rprime({"experiment", "--beta", "0.001,0.0001"}), "--sweep");
  bad(run_rprime({"experiment", "--algo", "r,banana", "--out", d.path}), "banana");
  bad(run_rprime({"run", "--serial", "/dev/ttyS0", "--tcp", "localhost:8101"}), "mutually exclusive");
  {
    std::ofstream junk(d / "junk.rpt");
    junk << "this is not a table";
  }
  bad(run_rprime({"eval", d / "junk.rpt"}), "not an rprime policy image");
  bad(run_rprime({"train", "--resume", d / "junk.rpt", "--out", d.path}), "junk.rpt");
  const auto help = run_rprime({"experiment", "--help"});
  CHECK(help.code == 0);
  CHECK(help.out.find("--sweep") != std::string::npos);
}

TEST_CASE("the arms --algo accepts are the registered algorithms, in its help and its errors") {
  const auto help = run_rprime({"experiment", "--help"});
  REQUIRE(help.code == 0);
  const std::string::size_type at = help.out.find("--algo");
  REQUIRE(at != std::string::npos);
  const std::string algo_line = help.out.substr(at, help.out.find('\n', at) - at);
  const auto bad = run_rprime({"experiment", "--algo", "banana"});
  CHECK(bad.code == 2);
  for (const rprime::core::algorithm_info& a : rprime::core::algorithms) {
    INFO(a.name << " in: " << algo_line << " / " << bad.err);
    CHECK(algo_line.find(a.name) != std::string::npos);
    CHECK(bad.err.find(a.name) != std::string::npos);
  }
}

TEST_CASE("experiment --merge reads sweep.args itself: a bad argument there names the file") {
  temp_dir d;
  std::filesystem::create_directories(d / "res");
  {
    std::ofstream args(d / "res/sweep.args");
    args << "--sweep\n--seeds\nmany\n";
  }
  const auto o = run_rprime({"experiment", "--merge", d / "res", "--out", d / "merged", "--no-plot"});
  INFO(o.out << o.err);
  CHECK(o.code == 2);
  CHECK(o.err.find("sweep.args") != std::string::npos);
  CHECK(o.err.find("many") != std::string::npos);
  CHECK_FALSE(exists(d / "merged/summary.json"));
}

TEST_CASE("experiment writes runs, windows and summary, and results do not depend on the thread count") {
  temp_dir d;
  const std::vector<std::string> common{"experiment", "--seeds", "3", "--teacher-steps", "200", "--steps", "600",
                                        "--eval-episodes", "2", "--eval-steps", "200", "--no-plot"};
  const auto one = run_rprime(with(common, {"--jobs", "1", "--out", d / "j1"}));
  const auto two = run_rprime(with(common, {"--jobs", "2", "--out", d / "j2"}));
  INFO(one.out << one.err);
  REQUIRE(one.code == 0);
  REQUIRE(two.code == 0);
  CHECK(slurp(d / "j1/runs.csv") == slurp(d / "j2/runs.csv"));
  CHECK(slurp(d / "j1/windows.csv") == slurp(d / "j2/windows.csv"));
  CHECK(one.out.find("Wilcoxon p") != std::string::npos);

  const auto s = nlohmann::json::parse(slurp(d / "j1/summary.json"));
  CHECK(s["schema"] == "rprime-experiment/3");
  REQUIRE(s["conditions"].size() == 1);
  const auto& c = s["conditions"][0];
  CHECK(c["arms"]["r"]["learn_collisions"]["n"] == 3);
  CHECK(c["arms"]["rprime"].contains("eval_stuck"));
  const auto& t = c["tests"][0];
  CHECK(t["a"] == "r");
  CHECK(t["b"] == "rprime");
  const double p = t["metrics"]["learn_collisions"]["wilcoxon_p"];
  CHECK(p >= 0.0);
  CHECK(p <= 1.0);
  std::size_t rows = 0;
  for (char ch : slurp(d / "j1/runs.csv")) rows += ch == '\n' ? 1 : 0;
  CHECK(rows == 1 + 2 * 3);
}

TEST_CASE("experiment --sweep runs every combination") {
  temp_dir d;
  const auto r = run_rprime({"experiment", "--sweep", "--seeds", "2", "--algo", "q,qprime", "--phi", "reached,acted",
                         "--noise", "0,0.02", "--teacher-steps", "100", "--steps", "300", "--eval-episodes", "0",
                         "--no-plot", "--out", d.path});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const auto s = nlohmann::json::parse(slurp(d / "summary.json"));
  CHECK(s["conditions"].size() == 4);
  std::size_t rows = 0;
  for (char ch : slurp(d / "runs.csv")) rows += ch == '\n' ? 1 : 0;
  CHECK(rows == 1 + 4 * 2 * 2);
}

TEST_CASE("train runs the default learner unless --paper, which reproduces the paper table, and learner options need --paper") {
  temp_dir d;
  REQUIRE(!d.path.empty());
  // The paper's R' at its settings, seed 1 (2000 teacher + 8000 learning steps).
  const auto p = run_rprime({"train", "--paper", "--seed", "1", "--out", d / "p", "--no-plot"});
  INFO(p.out << p.err);
  REQUIRE(p.code == 0);
  CHECK(p.out.find("table CRC 107bcb1b") != std::string::npos);
  CHECK(p.out.find("2000 teacher steps (scripted avoider) + 8000 learning steps") != std::string::npos);
  CHECK(nlohmann::json::parse(slurp(d / "p/summary.json"))["learner"] == "paper");

  const auto q = run_rprime(with({"train", "--seed", "1", "--out", d / "q"}, short_train));
  INFO(q.out << q.err);
  REQUIRE(q.code == 0);
  CHECK(q.out.find("learner: --variant default") != std::string::npos);
  CHECK(q.out.find("encoder turn") != std::string::npos);
  CHECK(nlohmann::json::parse(slurp(d / "q/summary.json"))["learner"] == "default");

  const auto bad = run_rprime({"train", "--epsilon", "0.2", "--out", d / "x", "--no-plot"});
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--epsilon sets the paper's learner: add --paper") != std::string::npos);
  const auto both = run_rprime({"train", "--paper", "--variant", "q", "--out", d / "y", "--no-plot"});
  CHECK(both.code == 2);
  const auto unknown = run_rprime({"train", "--variant", "sarsa", "--out", d / "z", "--no-plot"});
  CHECK(unknown.code == 2);
  CHECK(unknown.err.find("sarsa") != std::string::npos);
}
