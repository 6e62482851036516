// What runs on several threads in rprime, for ThreadSanitizer (stage
// 22-tsan; label `threads`): the experiment's worker pool, and the
// interrupt flag that those workers poll while another thread (a signal
// handler, or request_interrupt()) sets it.
#include <catch2/catch.hpp>

#include <atomic>
#include <string>
#include <thread>

#include "cli/cli_test_support.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"

using Catch::Contains;
using cli_test::run_rprime;
using cli_test::temp_dir;

TEST_CASE("experiment workers: the same results on 1 and 3 threads", "[persist][threads]") {
  temp_dir d;
  const auto one = run_rprime({"experiment", "--seeds", "3", "--teacher-steps", "100", "--steps", "300",
                               "--eval-episodes", "1", "--eval-steps", "100", "--jobs", "1", "--no-plot", "--out",
                               d / "j1"});
  const auto three = run_rprime({"experiment", "--seeds", "3", "--teacher-steps", "100", "--steps", "300",
                                 "--eval-episodes", "1", "--eval-steps", "100", "--jobs", "3", "--no-plot", "--out",
                                 d / "j3"});
  REQUIRE(one.code == 0);
  REQUIRE(three.code == 0);
  CHECK(cli_test::slurp(d / "j1/runs.csv") == cli_test::slurp(d / "j3/runs.csv"));
  CHECK_FALSE(cli_test::slurp(d / "j1/runs.csv").empty());
}

TEST_CASE("an interrupt from another thread stops the experiment's workers", "[persist][threads]") {
  temp_dir d;
  std::atomic<bool> running{true};
  // Keeps interrupting until the experiment returns (run_cli clears the
  // flag once at its start, so a single early request could be lost).
  std::thread interrupter([&] {
    while (running.load()) {
      rprime::experiment::request_interrupt();
      std::this_thread::yield();
    }
  });
  const auto r = run_rprime({"experiment", "--seeds", "200", "--jobs", "2", "--no-plot", "--out", d / "x"});
  running.store(false);
  interrupter.join();
  rprime::experiment::clear_interrupt();
  CHECK(r.code == rprime::host::exit_interrupted);
  CHECK_THAT(r.out, Contains("interrupted after"));
}
