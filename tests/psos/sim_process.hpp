// Runs rprime-sim as a child process for the PTY integration tests and the
// benchmark: spawn with arguments, wait for its "ready" line, kill.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace rprime::psos::test {

class sim_process {
 public:
  sim_process() = default;
  sim_process(const sim_process&) = delete;  // owns a child and a pipe
  sim_process& operator=(const sim_process&) = delete;
  // Starts `exe args...` (its stderr too on the same pipe with
  // `merge_stderr`); returns false if it could not be spawned.
  bool start(const std::string& exe, const std::vector<std::string>& args, bool merge_stderr = false) {
    int out[2];
    if (::pipe(out) != 0) return false;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    if (merge_stderr) posix_spawn_file_actions_adddup2(&fa, out[1], 2);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    argv.reserve(all.size() + 1);
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = ::posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(out[1]);
    out_ = out[0];
    return rc == 0;
  }
  // Reads stdout until a line containing `needle` (or timeout). Returns it.
  std::string wait_line(const std::string& needle, int timeout_ms = 5000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      std::size_t nl = 0;
      while ((nl = buf_.find('\n')) != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        if (line.find(needle) != std::string::npos) return line;
      }
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0) {
        char b[256];
        const ssize_t n = ::read(out_, b, sizeof b);
        if (n <= 0) return {};
        buf_.append(b, static_cast<std::size_t>(n));
      }
    }
    return {};
  }
  // Sends `sig` (e.g. SIGSTOP / SIGCONT to freeze and resume it).
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  void kill_hard() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  void stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  ~sim_process() {
    stop();
    if (out_ >= 0) ::close(out_);
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string buf_;
};

}  // namespace rprime::psos::test
