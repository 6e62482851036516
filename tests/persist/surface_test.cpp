// The network surface and input bounds: TCP listeners are
// loopback-only unless the user says --bind; a world file's include never
// leaves the world file's directory (`..`, absolute paths, symlinks)
// unless --allow-outside-includes; every file rprime reads has a size
// limit, and devices/FIFOs are refused instead of read forever.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "psos/sim_process.hpp"
#include "rprime/posix/files.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/sim/loader.hpp"

using Catch::Contains;
using cli_test::run_rprime;
using cli_test::temp_dir;
namespace fs = std::filesystem;

namespace {

const std::string sim_exe = RPRIME_SIM_EXE;

// Runs a program to completion. Returns its exit status (-1 if it died
// or could not start); its stdout+stderr in `output`.
int run_to_end(const std::vector<std::string>& args, std::string& output) {
  char path[] = "/tmp/rprime_surface_out_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd, 1);
  posix_spawn_file_actions_adddup2(&fa, fd, 2);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  // posix_spawn takes char* const[] but does not write through it.
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fd);
  int st = 0;
  if (rc == 0) ::waitpid(pid, &st, 0);
  output = cli_test::slurp(path);
  ::unlink(path);
  return rc == 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The local IPv4 address (network order, as /proc prints it) of the
// listening TCP socket on `port`, from /proc/net/tcp; 0xFFFFFFFF if none.
std::uint32_t listen_address(std::uint16_t port) {
  std::ifstream f("/proc/net/tcp");
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string sl, local, remote, st;
    in >> sl >> local >> remote >> st;
    const auto colon = local.find(':');
    if (colon == std::string::npos || st != "0A") continue;  // 0A: LISTEN
    const auto p = static_cast<std::uint16_t>(std::stoul(local.substr(colon + 1), nullptr, 16));
    if (p == port) return static_cast<std::uint32_t>(std::stoul(local.substr(0, colon), nullptr, 16));
  }
  return 0xFFFFFFFFu;
}

std::uint16_t port_of(const std::string& listening_line) {
  const auto colon = listening_line.rfind(':');
  return colon == std::string::npos ? 0 : static_cast<std::uint16_t>(std::stoul(listening_line.substr(colon + 1)));
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

const std::string map_text = "2D-Map\nLINES\n0 0 4000 0\n4000 0 4000 4000\n4000 4000 0 4000\n0 4000 0 0\nDATA\n";
const std::string wall = "[[wall]]\npoints = [[500, 500], [1500, 500]]\n";

}  // namespace

TEST_CASE("is_loopback: loopback addresses only", "[persist][net]") {
  using rprime::posix::endpoint;
  using rprime::posix::is_loopback;
  CHECK(is_loopback(endpoint{"127.0.0.1", 0}));
  CHECK(is_loopback(endpoint{"127.1.2.3", 0}));
  CHECK(is_loopback(endpoint{"::1", 0}));
  CHECK(is_loopback(endpoint{"::ffff:127.0.0.1", 0}));
  CHECK(is_loopback(endpoint{"localhost", 0}));
  CHECK_FALSE(is_loopback(endpoint{"0.0.0.0", 0}));
  CHECK_FALSE(is_loopback(endpoint{"::", 0}));
  CHECK_FALSE(is_loopback(endpoint{"10.1.2.3", 0}));
  CHECK_FALSE(is_loopback(endpoint{"", 0}));
  CHECK_FALSE(is_loopback(endpoint{"no-such-host.invalid", 0}));
}

TEST_CASE("tcp_server refuses a non-loopback address unless told", "[persist][net]") {
  rprime::posix::tcp_server wild;
  CHECK(wild.listen({"0.0.0.0", 0}) == rprime::core::status::invalid_argument);
  CHECK(wild.listen_fd() < 0);
  rprime::posix::tcp_server told;
  REQUIRE(told.listen({"0.0.0.0", 0}, true) == rprime::core::status::ok);
  CHECK(listen_address(told.port()) == 0u);
  rprime::posix::tcp_server local;
  REQUIRE(local.listen({"127.0.0.1", 0}) == rprime::core::status::ok);
  CHECK(listen_address(local.port()) == htonl(INADDR_LOOPBACK));
}

TEST_CASE("rprime-sim --tcp listens on 127.0.0.1 by default, elsewhere only with --bind", "[persist][net]") {
  {
    rprime::psos::test::sim_process sim;
    REQUIRE(sim.start(sim_exe, {"--tcp", "0", "--duration", "20"}));
    const std::string line = sim.wait_line("listening on");
    CHECK_THAT(line, Contains("127.0.0.1:"));
    const std::uint16_t port = port_of(line);
    REQUIRE(port != 0);
    CHECK(listen_address(port) == htonl(INADDR_LOOPBACK));
  }
  std::string out;
  CHECK(run_to_end({sim_exe, "--tcp", "0.0.0.0:0", "--duration", "1"}, out) == 2);
  CHECK_THAT(out, Contains("--bind 0.0.0.0"));
  CHECK(run_to_end({sim_exe, "--tcp", "[::]:0", "--duration", "1"}, out) == 2);
  CHECK(run_to_end({sim_exe, "--bind", "0.0.0.0", "--tcp", "127.0.0.1:0", "--duration", "1"}, out) == 2);
  CHECK_THAT(out, Contains("give the host once"));
  CHECK(run_to_end({sim_exe, "--bind", "0.0.0.0", "--pty", "--duration", "1"}, out) == 2);
  {
    rprime::psos::test::sim_process sim;
    REQUIRE(sim.start(sim_exe, {"--bind", "0.0.0.0", "--tcp", "0", "--duration", "20"}));
    const std::string line = sim.wait_line("listening on");
    CHECK_THAT(line, Contains("0.0.0.0:"));
    const std::uint16_t port = port_of(line);
    REQUIRE(port != 0);
    CHECK(listen_address(port) == 0u);  // every interface: asked for explicitly
  }
}

TEST_CASE("a world's include stays inside the world file's directory", "[persist][include]") {
  temp_dir t;
  const fs::path root = t.path;
  fs::create_directories(root / "worlds" / "maps");
  fs::create_directories(root / "elsewhere");
  write(root / "worlds" / "maps" / "inside.map", map_text);
  write(root / "elsewhere" / "outside.map", map_text);
  fs::create_symlink(root / "elsewhere" / "outside.map", root / "worlds" / "link.map");
  fs::create_directory_symlink(root / "elsewhere", root / "worlds" / "linkdir");
  fs::create_symlink(root / "worlds" / "maps" / "inside.map", root / "worlds" / "good_link.map");

  const auto world_with = [&](const std::string& name, const std::string& map) {
    fs::path p = root / "worlds" / name;
    write(p, "map = \"" + map + "\"\n" + wall);
    return p;
  };
  // Inside: loads (a subdirectory, and a symlink that stays inside).
  CHECK(rprime::sim::load_world(world_with("ok.toml", "maps/inside.map")).ok());
  CHECK(rprime::sim::load_world(world_with("ok2.toml", "good_link.map")).ok());
  CHECK(rprime::sim::load_world(world_with("ok3.toml", "maps/../maps/inside.map")).ok());

  // Outside: refused, naming the include, where it really is and the flag.
  const std::vector<std::pair<std::string, std::string>> outside{
      {"dotdot.toml", "../elsewhere/outside.map"},
      {"deep.toml", "maps/../../elsewhere/outside.map"},
      {"abs.toml", (root / "elsewhere" / "outside.map").string()},
      {"link.toml", "link.map"},
      {"linkdir.toml", "linkdir/outside.map"},
  };
  for (const auto& [name, map] : outside) {
    INFO(name << ": map = " << map);
    const fs::path w = world_with(name, map);
    const auto r = rprime::sim::load_world(w);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().line == 1);
    CHECK_THAT(r.error().message, Contains("outside the world file's directory"));
    CHECK_THAT(r.error().message, Contains("--allow-outside-includes"));
    CHECK_THAT(r.error().message, Contains((fs::canonical(root) / "elsewhere" / "outside.map").string()));
    rprime::sim::load_options allow;
    allow.allow_outside_includes = true;
    CHECK(rprime::sim::load_world(w, allow).ok());
    CHECK(rprime::sim::open_world(w.string(), allow).ok());
  }

  // Through the CLI a user runs: refused by default, followed with the flag.
  const std::string w = (root / "worlds" / "dotdot.toml").string();
  const auto no = run_rprime({"train", "--world", w, "--teacher-steps", "0", "--steps", "10", "--out",
                              t / "out", "--no-plot"});
  CHECK(no.code == 2);
  CHECK_THAT(no.err, Contains("outside the world file's directory"));
  const auto yes = run_rprime({"train", "--world", w, "--allow-outside-includes", "--teacher-steps", "0", "--steps",
                               "10", "--out", t / "out", "--no-plot"});
  CHECK(yes.code == 0);
  std::string out;
  CHECK(run_to_end({sim_exe, "--world", w, "--tcp", "0", "--duration", "0.1"}, out) == 1);
  CHECK_THAT(out, Contains("outside the world file's directory"));
}

TEST_CASE("world, map and robot files are size-bounded, and devices and FIFOs are refused", "[persist][bounds]") {
  temp_dir t;
  const fs::path root = t.path;
  // One byte over the TOML limit, valid TOML all along (a long comment).
  {
    std::ofstream f(root / "huge.toml", std::ios::binary);
    f << wall << "#";
    f << std::string(rprime::sim::max_toml_bytes - wall.size(), 'x');
  }
  REQUIRE(fs::file_size(root / "huge.toml") == rprime::sim::max_toml_bytes + 1);
  auto r = rprime::sim::load_world(root / "huge.toml");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Contains("too large"));
  CHECK_THAT(r.error().message, Contains(std::to_string(rprime::sim::max_toml_bytes)));
  CHECK_THAT(rprime::sim::parse_world_toml(std::string(rprime::sim::max_toml_bytes + 1, ' '), "big").error().message,
             Contains("too large"));
  fs::resize_file(root / "huge.toml", rprime::sim::max_toml_bytes);  // at the limit: read (and parsed)
  CHECK(rprime::sim::load_world(root / "huge.toml").ok());

  {  // robot files share the TOML limit
    std::ofstream f(root / "huge_robot.toml", std::ios::binary);
    f << std::string(rprime::sim::max_toml_bytes + 1, '\n');
  }
  CHECK_THAT(rprime::sim::load_robot(root / "huge_robot.toml").error().message, Contains("too large"));

  {
    std::ofstream f(root / "huge.map", std::ios::binary);
    f << map_text;
  }
  fs::resize_file(root / "huge.map", rprime::sim::max_map_bytes + 1);  // sparse: no disk used
  CHECK_THAT(rprime::sim::load_world(root / "huge.map").error().message, Contains("too large"));

  // Not regular files: before, /dev/zero was read until memory ran out and
  // a FIFO blocked forever.
  CHECK_THAT(rprime::sim::load_world("/dev/zero").error().message, Contains("not a regular file"));
  CHECK_THAT(rprime::sim::load_robot("/dev/zero").error().message, Contains("not a regular file"));
  REQUIRE(::mkfifo((root / "fifo.toml").c_str(), 0600) == 0);
  CHECK_THAT(rprime::sim::load_world(root / "fifo.toml").error().message, Contains("not a regular file"));
  CHECK_THAT(rprime::sim::load_world(root).error().message, Contains("not a regular file"));
  const auto cli = run_rprime({"train", "--world", "/dev/zero", "--out", t / "o", "--no-plot"});
  CHECK(cli.code == 2);
  CHECK_THAT(cli.err, Contains("not a regular file"));
  const auto cli_robot = run_rprime({"train", "--robot", (root / "fifo.toml").string(), "--out", t / "o", "--no-plot"});
  CHECK(cli_robot.code == 2);

  // Policy images: 1 MiB at most, devices refused.
  {
    std::ofstream f(root / "big.rpt", std::ios::binary);
    f << std::string((1u << 20) + 1, '\0');
  }
  const auto big = rprime::host::inspect_policy((root / "big.rpt").string());
  REQUIRE_FALSE(big.ok());
  CHECK_THAT(big.error().message, Contains("too large"));
  CHECK_FALSE(rprime::host::inspect_policy("/dev/zero").ok());
  const auto insp = run_rprime({"inspect", (root / "big.rpt").string()});
  CHECK(insp.code == 2);
  CHECK_THAT(insp.err, Contains("too large"));
}

TEST_CASE("experiment sizes are bounded: worker threads and total runs", "[persist][bounds]") {
  temp_dir t;
  // Before: --jobs was unbounded (up to one thread per run).
  const auto jobs = run_rprime({"experiment", "--jobs", "100000", "--out", t / "x", "--no-plot"});
  CHECK(jobs.code == 2);
  CHECK_THAT(jobs.err + jobs.out, Contains("--jobs"));
  const auto runs = run_rprime({"experiment", "--sweep", "--seeds", "100000", "--beta", "0.001,0.002", "--out",
                                t / "x", "--no-plot"});
  CHECK(runs.code == 2);
  CHECK_THAT(runs.err, Contains("at most 200000"));
}

TEST_CASE("experiment --merge reads bounded, regular files only", "[persist][bounds]") {
  temp_dir t;
  const fs::path dir = t / "sweep";
  fs::create_directories(dir / "runs");
  fs::create_symlink("/dev/zero", dir / "sweep.args");  // before: read line by line forever
  const auto r = run_rprime({"experiment", "--merge", dir.string(), "--out", t / "o", "--no-plot"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("not a regular file"));
}
