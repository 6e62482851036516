// rprime train over TCP against rprime-sim serving a 16-sonar Pioneer
// 3-DX in the P2OS layout: it learns, the encoder's left/front/right taken
// from the P3-DX ring (discs 0 / 1-6 / 7). With the motors held off (the
// motor button), it learns nothing, says why and exits non-zero.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rprime/host/cli.hpp"
#include "sim_process.hpp"

using namespace rprime;

namespace {

// Runs the rprime program in-process; its stdout in `out`, what it wrote
// to the process's stderr (fd 2) in `err`. Returns its exit status.
int run_rprime(std::vector<std::string> args, std::string& out, std::string& err) {
  args.insert(args.begin(), "rprime");
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());
  char path[] = "/tmp/rprime-p2os-stderr-XXXXXX";
  const int tmp = ::mkstemp(path);
  REQUIRE(tmp >= 0);
  std::fflush(stderr);
  const int saved = ::dup(2);
  ::dup2(tmp, 2);
  std::ostringstream o, e;
  const int code = host::run_cli(static_cast<int>(argv.size()), argv.data(), o, e);
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(tmp);
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  err = ss.str() + e.str();
  ::unlink(path);
  out = o.str();
  return code;
}

std::string start_sim(psos::test::sim_process& sim, std::vector<std::string> extra) {
  std::vector<std::string> args{"--world", "corridor", "--tcp", "127.0.0.1:0", "--lockstep"};
  args.insert(args.end(), extra.begin(), extra.end());
  REQUIRE(sim.start(RPRIME_SIM_EXE, args));
  const std::string line = sim.wait_line("listening on");
  REQUIRE_FALSE(line.empty());
  return line.substr(line.rfind(' ') + 1);
}

}  // namespace

TEST_CASE("rprime train --tcp learns on a 16-sonar P3-DX in the P2OS layout", "[psos][cli][p2os]") {
  char tmpl[] = "/tmp/rprime-p3dx-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  psos::test::sim_process sim;
  const std::string where = start_sim(sim, {"--model", "p3dx"});
  std::string out, err;
  const int rc = run_rprime({"train", "--tcp", where, "--teacher-steps", "200", "--steps", "600", "--no-plot",
                             "--log", dir + "/steps.csv", "--out", dir},
                            out, err);
  INFO(out << err);
  REQUIRE(rc == 0);
  CHECK_THAT(out, Catch::Contains("(Pioneer/p3dx)"));
  CHECK_THAT(out, Catch::Contains("learning phase: 600 steps"));
  CHECK_THAT(err, Catch::Contains("bad SIP 0"));
  // The step log's seven ranges are the encoder's channels from the P3-DX
  // ring: real millimetres (RangeConv 1), never the Pioneer 1 scale.
  std::ifstream log(dir + "/steps.csv");
  std::string line;
  std::getline(log, line);
  int rows = 0;
  long farthest = 0;
  while (std::getline(log, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string cell;
    for (int col = 0; std::getline(fields, cell, ','); ++col) {
      if (col >= 2 && col <= 8) farthest = std::max(farthest, std::strtol(cell.c_str(), nullptr, 10));
    }
  }
  CHECK(rows >= 600);
  // Millimetres as sent (RangeConv 1): the corridor's far walls read metres
  // away. The Pioneer 1 scale (x 0.1734) would cap every range near 867 mm.
  CHECK(farthest > 2000);
  (void)std::system(("rm -rf '" + dir + "'").c_str());
}

TEST_CASE("rprime train --tcp with the robot's motors off learns nothing and exits non-zero", "[psos][cli][p2os]") {
  char tmpl[] = "/tmp/rprime-p3dx-off-XXXXXX";
  REQUIRE(::mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  psos::test::sim_process sim;
  const std::string where = start_sim(sim, {"--model", "p3dx", "--motors-off"});
  std::string out, err;
  const int rc = run_rprime({"train", "--tcp", where, "--teacher-steps", "200", "--steps", "600", "--no-plot",
                             "--log", dir + "/steps.csv", "--out", dir},
                            out, err);
  INFO(out << err);
  CHECK(rc != 0);
  CHECK_THAT(err, Catch::Contains("motors disabled on the robot (motor button or e-stop)"));
  std::ifstream log(dir + "/steps.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(log, line)) ++rows;
  CHECK(rows <= 0);  // not one step was taken
  (void)std::system(("rm -rf '" + dir + "'").c_str());
}

TEST_CASE("a Pioneer 1 (PSOS, no motors flag) that does not move while driven stops the run", "[psos][cli]") {
  psos::test::sim_process sim;
  const std::string where = start_sim(sim, {"--motors-off"});
  std::string out, err;
  const int rc = run_rprime({"train", "--tcp", where, "--teacher-steps", "200", "--steps", "600", "--no-plot",
                             "--out", "/tmp/rprime-never"},
                            out, err);
  INFO(out << err);
  CHECK(rc != 0);
  CHECK_THAT(err, Catch::Contains("the robot does not move while driven"));
  CHECK_THAT(out, !Catch::Contains("learning phase: 600 steps"));
}

TEST_CASE("a --robot-profile naming no model is refused with the known ones", "[psos][cli][p2os]") {
  psos::test::sim_process sim;
  const std::string where = start_sim(sim, {"--model", "p3dx"});
  std::string out, err;
  const int rc = run_rprime({"train", "--tcp", where, "--robot-profile", "p3dx-lms", "--steps", "10", "--no-plot",
                             "--out", "/tmp/rprime-never"},
                            out, err);
  CHECK(rc != 0);
  CHECK_THAT(err, Catch::Contains("--robot-profile 'p3dx-lms': not a known robot model; known: "));
  CHECK_THAT(err, Catch::Contains("p3dx"));
}

TEST_CASE("rprime train with --tcp to a port nobody listens on says connection refused", "[psos][cli]") {
  std::string out, err;
  const int rc = run_rprime({"train", "--tcp", "127.0.0.1:1", "--steps", "10", "--no-plot", "--out", "/tmp/rprime-never"},
                            out, err);
  CHECK(rc != 0);
  CHECK_THAT(err, Catch::Contains("--tcp 127.0.0.1:1: connection refused"));
  CHECK_THAT(err, !Catch::Contains("no PSOS robot answered"));
}
