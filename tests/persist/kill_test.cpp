// Crash-safe checkpoints: `rprime train --save F
// --checkpoint-every 50` is killed with SIGKILL at random moments, again
// and again on the same F. After every kill F must be the previous valid
// table (byte for byte) or a newer valid one written by the killed run
// (CRC ok, it loads, `rprime inspect` accepts it); never corrupt, never
// missing once it existed. Kills that land between the temporary file's
// creation and its rename leave that temporary behind: they are counted,
// as proof that kills do land mid-write, and the next successful save
// must remove them.
//
// RPRIME_KILLS sets the number of kills (default RPRIME_DEFAULT_KILLS: 50
// in the ctest; tools/kill-test runs 200 on the release build); RPRIME_BIN is the rprime
// binary (set by CMake).
#include <catch2/catch.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "rprime/posix/files.hpp"
#include "rprime/host/policy_file.hpp"

extern char** environ;

namespace {

using cli_test::temp_dir;

pid_t spawn(const std::vector<std::string>& args, const std::string& out_file) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  // posix_spawn takes char* const[] but does not write through it.
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
  }
  return st;
}

void sleep_us(long us) {
  timespec ts{us / 1000000, (us % 1000000) * 1000};
  while (::nanosleep(&ts, &ts) != 0) {
  }
}

// Names in `dir` starting with `prefix`.
std::vector<std::string> entries(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.compare(0, prefix.size(), prefix) == 0) out.push_back(n);
  }
  ::closedir(d);
  return out;
}

unsigned kills_wanted() {
  const char* v = std::getenv("RPRIME_KILLS");
  if (v == nullptr || *v == '\0') return RPRIME_DEFAULT_KILLS;
  const long n = std::strtol(v, nullptr, 10);
  return n > 0 && n < 100000 ? static_cast<unsigned>(n) : RPRIME_DEFAULT_KILLS;
}

}  // namespace

TEST_CASE("SIGKILL during rprime train --checkpoint-every never corrupts or loses the table", "[persist][kill]") {
  const std::string bin = RPRIME_BIN;
  temp_dir d;
  REQUIRE(!d.path.empty());
  const std::string table = d / "table.rpt";
  const std::string log = d / "out.txt";
  const unsigned kills = kills_wanted();

  const std::vector<std::string> train{bin, "train", "--world", "corridor", "--teacher-steps", "100", "--steps",
                                       "100000000", "--checkpoint-every", "50", "--save", table, "--out",
                                       d / "out", "--no-plot", "--seed", "1"};

  // Calibrate on this machine and build: start-up (a run of 0 steps) and
  // the time per step (a run of 2000 steps), so that kill delays spread
  // from before the first checkpoint over the next ~20 checkpoint periods.
  auto timed_run = [&](const std::string& steps) {
    std::vector<std::string> a{bin, "train", "--world", "corridor", "--teacher-steps", "0", "--steps", steps,
                               "--checkpoint-every", "50", "--save", d / "calib.rpt", "--out", d / "calib",
                               "--no-plot"};
    timespec t0{}, t1{};
    ::clock_gettime(CLOCK_MONOTONIC, &t0);
    const pid_t p = spawn(a, log);
    const int s = p > 0 ? wait_exit(p) : -1;
    ::clock_gettime(CLOCK_MONOTONIC, &t1);
    REQUIRE(WIFEXITED(s));
    REQUIRE(WEXITSTATUS(s) == 0);
    return (t1.tv_sec - t0.tv_sec) * 1000000L + (t1.tv_nsec - t0.tv_nsec) / 1000;
  };
  const long startup_us = timed_run("1");
  const long run_us = timed_run("2000");
  const long period_us = std::max(1L, (run_us - startup_us) * 50 / 2000);
  const long lo = startup_us / 2, hi = startup_us + 20 * period_us;
  std::printf("kill test: start-up %ld us, checkpoint period %ld us: kill delays %ld..%ld us\n", startup_us,
              period_us, lo, hi);

  std::mt19937 rng(12345);  // NOLINT(cert-msc51-cpp): the same delay sequence every run, for reproducibility
  std::vector<std::uint8_t> previous;  // F before this kill (empty: none yet)
  unsigned old_kept = 0, new_seen = 0, mid_write = 0, before_first = 0, inspected = 0;
  unsigned max_stale = 0;
  for (unsigned k = 0; k < kills; ++k) {
    const long delay = std::uniform_int_distribution<long>(lo, hi)(rng);
    const pid_t pid = spawn(train, log);
    REQUIRE(pid > 0);
    sleep_us(delay);
    ::kill(pid, SIGKILL);
    const int st = wait_exit(pid);
    INFO("kill " << k << " after " << delay << " us");
    REQUIRE(WIFSIGNALED(st));  // it was still running: it never reached 1e8 steps
    CHECK(WTERMSIG(st) == SIGKILL);

    const auto temps = entries(d.path, "table.rpt.tmp.");
    if (!temps.empty()) ++mid_write;
    if (temps.size() > max_stale) max_stale = static_cast<unsigned>(temps.size());

    const auto r = rprime::posix::read_file(table);
    if (previous.empty()) {
      if (!r) {
        ++before_first;
        continue;  // killed before the very first checkpoint: nothing to keep yet
      }
    } else {
      REQUIRE(r.ok());  // never missing once it existed
    }
    const std::vector<std::uint8_t>& now = r.value();
    const auto v = rprime::host::inspect_policy(table);
    INFO((v ? std::string() : v.error().message));
    REQUIRE(v.ok());  // CRC and header valid
    const rprime::core::image_info& info = v.value();
    REQUIRE(info.generation >= 1);
    if (now == previous) {
      ++old_kept;
    } else {
      ++new_seen;
    }
    // The image is the g-th checkpoint of its run: 50 g steps in, and every
    // step but the first (which has no previous state) updated the table.
    CHECK(info.updates == 50u * info.generation - 1u);
    rprime::core::image_info saved;  // the variant the image was saved from (train's default)
    REQUIRE(rprime::host::load_policy_as_saved(table, saved).ok());
    // Every 10th kill, and every kill that landed mid-write, also through
    // the CLI a user would run.
    if (k % 10 == 0 || !temps.empty()) {
      const auto out = cli_test::run_rprime({"inspect", table});
      CHECK(out.code == 0);
      CHECK(out.out.find("rprime policy image") != std::string::npos);
      ++inspected;
    }
    previous = now;
  }
  // The next save, by a run that is not killed, removes every temporary
  // file the kills left behind.
  const std::vector<std::string> finish{bin, "train", "--world", "corridor", "--teacher-steps", "100", "--steps",
                                        "100", "--checkpoint-every", "50", "--save", table, "--out", d / "out",
                                        "--no-plot", "--seed", "1"};
  const pid_t pid = spawn(finish, log);
  REQUIRE(pid > 0);
  const int st = wait_exit(pid);
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(entries(d.path, "table.rpt.tmp.").empty());

  std::printf("kill test: %u SIGKILLs: %u kept the old table, %u left a newer valid one, %u before the first "
              "checkpoint; %u landed mid-write (temporary file present, at most %u at once); %u checked with "
              "rprime inspect; 0 corrupt, 0 missing\n",
              kills, old_kept, new_seen, before_first, mid_write, max_stale, inspected);
  CHECK(old_kept + new_seen + before_first == kills);
  CHECK(mid_write > 0);  // proof that kills did land between create and rename
}
