// The posix module's OS services: child processes, the executable's path
// and data folder, shell quoting, stop signals.
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <string>

#include "rprime/posix/process.hpp"
#include "rprime/posix/signals.hpp"

using namespace rprime;

TEST_CASE("run_process captures stdout and stderr and the exit status, without a shell", "[psos][posix]") {
  const posix::process_output r = posix::run_process({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"});
  REQUIRE(r.started);
  CHECK(r.exit_code == 3);
  CHECK(r.output == "out\nerr\n");

  // Arguments reach the program as they are: no word splitting, no globbing.
  const posix::process_output e = posix::run_process({"/bin/echo", "a b", "*", "it's"});
  REQUIRE(e.started);
  CHECK(e.exit_code == 0);
  CHECK(e.output == "a b * it's\n");

  // stdin is /dev/null: a reader sees end of file at once.
  const posix::process_output c = posix::run_process({"/bin/cat"});
  REQUIRE(c.started);
  CHECK(c.exit_code == 0);
  CHECK(c.output.empty());
}

TEST_CASE("run_process reports a program that cannot be started, and a signal's end", "[psos][posix]") {
  const posix::process_output r = posix::run_process({"/no/such/program", "x"});
  CHECK_FALSE(r.started);
  CHECK(r.output.find("/no/such/program") != std::string::npos);
  CHECK(r.output.find("No such file") != std::string::npos);
  CHECK_FALSE(posix::run_process({}).started);

  const posix::process_output k = posix::run_process({"/bin/sh", "-c", "kill -9 $$"});
  REQUIRE(k.started);
  CHECK(k.exit_code == -1);
}

TEST_CASE("executable_path names this test and data_dir finds the build tree share folder", "[psos][posix]") {
  const std::string exe = posix::executable_path();
  REQUIRE_FALSE(exe.empty());
  CHECK(exe.front() == '/');
  CHECK(std::filesystem::path(exe).filename() == "psos_posix_test");
  CHECK(posix::is_executable(exe));
  CHECK_FALSE(posix::is_executable("/no/such/program"));
  CHECK(posix::process_id() > 0);

  // The build tree mirrors an install: <build>/share/rprime with the
  // worlds, robots and the plot script.
  const std::string data = posix::data_dir();
  REQUIRE_FALSE(data.empty());
  CHECK(std::filesystem::path(data).filename() == "rprime");
  CHECK(std::filesystem::is_regular_file(data + "/worlds/corridor.toml"));
  CHECK(std::filesystem::is_directory(data + "/robots"));
  CHECK(std::filesystem::is_regular_file(data + "/plot.py"));
}

TEST_CASE("shell_quote leaves plain words alone and single-quotes the rest", "[psos][posix]") {
  CHECK(posix::shell_quote("build/dev/rprime") == "build/dev/rprime");
  CHECK(posix::shell_quote("--seeds=1,2:3+4") == "--seeds=1,2:3+4");
  CHECK(posix::shell_quote("") == "''");
  CHECK(posix::shell_quote("a b") == "'a b'");
  CHECK(posix::shell_quote("it's") == "'it'\\''s'");
  CHECK(posix::shell_quote("$HOME;rm") == "'$HOME;rm'");
  // What the shell makes of the quoted word is the word itself.
  for (const std::string w : {"a b", "it's", "$HOME", "*", "x\"y", "back\\slash"}) {
    const posix::process_output r = posix::run_process({"/bin/sh", "-c", "printf %s " + posix::shell_quote(w)});
    REQUIRE(r.started);
    CHECK(r.output == w);
  }
}

TEST_CASE("stop signals set the flag and the exit code is 128 plus the signal", "[psos][posix]") {
  posix::clear_stop();
  posix::install_stop_handlers();
  CHECK(posix::stop_signal() == 0);
  REQUIRE(std::raise(SIGHUP) == 0);  // handled: the test goes on
  CHECK(posix::stop_signal() == SIGHUP);
  CHECK(posix::signal_exit_code(posix::stop_signal()) == 129);
  CHECK(std::string(posix::signal_name(SIGHUP)) == "SIGHUP");
  posix::clear_stop();
  posix::request_interrupt();
  CHECK(posix::stop_signal() == SIGINT);
  CHECK(posix::signal_exit_code(0) == 130);
  CHECK(posix::signal_exit_code(SIGTERM) == 143);
  posix::clear_stop();
}
