// Helpers for the vcan tests: skip (exit 77, with the reason) where the
// kernel has no CAN or there is no vcan0, spawn and kill rprime-sim, read
// its CSV trace. Linux host only.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rprime/can/socketcan_port.hpp"

namespace rprime::vcan_test {

// The bus the tests use (RPRIME_VCAN_IFACE, default vcan0).
inline const char* iface() {
  const char* e = std::getenv("RPRIME_VCAN_IFACE");
  return e != nullptr && e[0] != '\0' ? e : "vcan0";
}

// Returns when `name` can be opened; otherwise prints why and exits 77
// (ctest SKIP_RETURN_CODE), or fails when RPRIME_VCAN_REQUIRED=1 (CI, the VM).
inline void require_can(const char* name) {
  can::socketcan_port p;
  if (p.open(name, nullptr, 0) == core::status::ok) return;
  const char* req = std::getenv("RPRIME_VCAN_REQUIRED");
  if (req != nullptr && std::string(req) == "1") FAIL("vcan required but unavailable: " << p.error_message());
  std::printf("SKIP: %s. The vcan tests need a kernel with CAN and %s up "
              "(ip link add dev %s type vcan && ip link set up %s); on a machine without CAN run them in a VM: "
              "tests/vcan/run-in-vm -- ctest -L vcan\n",
              p.error_message(), name, name, name);
  std::fflush(stdout);
  std::_Exit(77);
}

// A child process (rprime-sim) with its output in a log file.
class child {
 public:
  child() = default;
  child(const child&) = delete;
  child& operator=(const child&) = delete;
  ~child() { kill_now(); }

  void spawn(const std::vector<std::string>& argv, const std::string& log) {
    log_ = log;
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      std::FILE* f = std::freopen(log.c_str(), "w", stdout);
      if (f != nullptr) ::dup2(::fileno(stdout), 2);
      std::vector<char*> args;
      args.reserve(argv.size() + 1);
      // execv takes char* const[] but does not write through it.
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      std::_Exit(126);
    }
  }
  // SIGKILL: the simulator vanishes without a goodbye.
  void kill_now() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  // SIGTERM and wait. Returns the exit status (-1 if it did not exit normally).
  int stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  [[nodiscard]] std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  pid_t pid_ = -1;
  std::string log_;
};

struct trace_row {
  unsigned cycle = 0;
  double x = 0, y = 0, theta = 0;
  unsigned range[7]{};
  unsigned valid = 0;
  unsigned state = 0;
};

// Reads rprime-sim's --can-trace CSV.
inline std::vector<trace_row> read_trace(const std::string& path) {
  std::vector<trace_row> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    trace_row r;
    unsigned wall = 0, bump = 0;
    unsigned long long sim_ms = 0;
    const int n = std::sscanf(line.c_str(), "%u,%u,%llu,%lf,%lf,%lf,%u,%u,%u,%u,%u,%u,%u,%u,%u,%u", &r.cycle, &wall,
                              &sim_ms, &r.x, &r.y, &r.theta, &r.range[0], &r.range[1], &r.range[2], &r.range[3],
                              &r.range[4], &r.range[5], &r.range[6], &r.valid, &bump, &r.state);
    if (n == 16) rows.push_back(r);
  }
  return rows;
}

inline std::string temp_path(const char* stem) {
  return std::string("/tmp/rprime-vcan-") + stem + "-" + std::to_string(::getpid());
}

inline void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

}  // namespace rprime::vcan_test
