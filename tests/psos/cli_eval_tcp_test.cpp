// rprime eval over a PSOS robot link (TCP to rprime-sim): a robot gives no
// ground truth, so the report says the distance is not measured rather
// than printing 0.0 m and 0 collisions per metre.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "rprime/host/cli.hpp"
#include "sim_process.hpp"

using namespace rprime;

namespace {

// Runs the rprime program in-process; its stdout in `out`. Returns its exit status.
int run_rprime(std::vector<std::string> args, std::string& out) {
  args.insert(args.begin(), "rprime");
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  const int code = host::run_cli(static_cast<int>(argv.size()), argv.data(), o, e);
  out = o.str();
  UNSCOPED_INFO(e.str());
  return code;
}

}  // namespace

TEST_CASE("rprime eval over a robot link says the distance is not measured", "[psos][cli]") {
  char tmpl[] = "/tmp/rprime-eval-tcp-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  std::string out;
  REQUIRE(run_rprime({"train", "--teacher-steps", "100", "--steps", "100", "--no-plot", "--out", dir}, out) == 0);

  psos::test::sim_process sim;
  REQUIRE(sim.start(RPRIME_SIM_EXE, {"--world", "corridor", "--tcp", "127.0.0.1:0", "--lockstep"}));
  const std::string line = sim.wait_line("listening on");
  REQUIRE_FALSE(line.empty());
  const std::string where = line.substr(line.rfind(' ') + 1);
  REQUIRE(run_rprime({"eval", dir + "/table.rpt", "--tcp", where, "--steps", "200"}, out) == 0);
  INFO(out);
  CHECK_THAT(out, Catch::Contains("steps: 200,"));
  CHECK_THAT(out, Catch::Contains("distance travelled: not measured"));
  CHECK_THAT(out, Catch::Contains("collisions per metre: not measured"));
  CHECK_THAT(out, !Catch::Contains("0.0 m"));
  (void)std::system(("rm -rf '" + dir + "'").c_str());
}
