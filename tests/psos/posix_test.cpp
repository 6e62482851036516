// POSIX transports: serial_port on a real pty (raw bytes both ways, bad
// baud, not a terminal, missing device, reopen after the master goes away,
// stale links refused), pty_pair's --link symlink rules.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>

#include "fakes/fake_hal.hpp"
#include "rprime/posix/serial_port.hpp"

using namespace rprime;

namespace {

std::size_t drain(hal::byte_stream& s, std::uint8_t* buf, std::size_t want) {
  std::size_t got = 0;
  for (int i = 0; i < 200 && got < want; ++i) {
    const auto r = s.read(buf + got, want - got);
    if (r.ok()) got += r.value();
    ::usleep(1000);
  }
  return got;
}

std::string tmp_name(const char* tag) { return "/tmp/rprime-posix-" + std::string(tag) + "-" + std::to_string(::getpid()); }

// A fresh directory for links, removed with everything in it.
struct link_dir {
  std::string path;
  link_dir() {
    char tmpl[] = "/tmp/rprime-posix-links-XXXXXX";
    if (::mkdtemp(tmpl) != nullptr) path = tmpl;
  }
  ~link_dir() { (void)std::system(("rm -rf '" + path + "'").c_str()); }
  link_dir(const link_dir&) = delete;
  link_dir& operator=(const link_dir&) = delete;
  [[nodiscard]] std::string operator/(const char* name) const { return path + "/" + name; }
};

// (Re)makes the symlink `link` -> `target`, dated `age_s` seconds into the
// past (as if made then) when `age_s` > 0. Returns: true on success.
bool make_link(const std::string& target, const std::string& link, int age_s = 0) {
  ::unlink(link.c_str());
  if (::symlink(target.c_str(), link.c_str()) != 0) return false;
  if (age_s == 0) return true;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const timespec then{now.tv_sec - age_s, now.tv_nsec};
  const timespec times[2] = {then, then};  // atime, mtime
  return ::utimensat(AT_FDCWD, link.c_str(), times, AT_SYMLINK_NOFOLLOW) == 0;
}

// Reads what is waiting on the terminal `path` through a descriptor of its
// own (not serial_port, which would flush it first).
std::size_t drain_raw(const std::string& path, std::uint8_t* buf, std::size_t want) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return 0;
  std::size_t got = 0;
  for (int i = 0; i < 200 && got < want; ++i) {
    const ssize_t r = ::read(fd, buf + got, want - got);
    if (r > 0) got += static_cast<std::size_t>(r);
    ::usleep(1000);
  }
  ::close(fd);
  return got;
}

}  // namespace

TEST_CASE("serial_port on a pty passes every byte value raw, both ways", "[psos][posix]") {
  posix::pty_pair robot;
  REQUIRE(robot.open() == core::status::ok);
  posix::serial_port port;
  REQUIRE(port.open(robot.slave_path()) == core::status::ok);
  CHECK(port.baud() == 9600);
  std::uint8_t all[256];
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);  // includes \r \n XON XOFF ^C
  REQUIRE(port.write(all, 256).value() == 256);
  std::uint8_t got[256]{};
  REQUIRE(drain(robot, got, 256) == 256);
  CHECK(std::equal(all, all + 256, got));
  REQUIRE(robot.write(all, 256).value() == 256);
  std::uint8_t back[256]{};
  REQUIRE(drain(port, back, 256) == 256);
  CHECK(std::equal(all, all + 256, back));
  std::uint8_t none[4];
  CHECK(port.read(none, 4).value() == 0);  // non-blocking: nothing waiting
}

TEST_CASE("serial_port rejects bad rates, non-terminals and missing devices", "[psos][posix]") {
  posix::serial_port port;
  CHECK_FALSE(posix::baud_supported(9601));
  CHECK(posix::baud_supported(9600));
  CHECK(posix::baud_supported(115200));
  CHECK(port.open("/dev/null", 9601) == core::status::invalid_argument);
  CHECK(port.open("/dev/null") == core::status::invalid_argument);  // not a tty
  CHECK(port.open("/nonexistent/ttyUSB9") == core::status::not_found);
  std::uint8_t b[1];
  CHECK(port.read(b, 1).error() == core::status::link_down);
  CHECK(port.write(b, 1).error() == core::status::link_down);
}

TEST_CASE("serial_port reports the hang-up and reopens the same path later", "[psos][posix]") {
  fakes::manual_clock clock{0};
  const std::string link = tmp_name("reopen");
  auto robot = std::make_unique<posix::pty_pair>();
  REQUIRE(robot->open(link) == core::status::ok);
  posix::serial_port port;
  REQUIRE(port.open(link) == core::status::ok);
  port.set_auto_reopen(&clock, 100);
  robot.reset();  // the simulator went away: the link is removed too
  struct stat st{};
  CHECK(::lstat(link.c_str(), &st) != 0);
  std::uint8_t b[8];
  CHECK(port.read(b, sizeof b).error() == core::status::link_down);
  CHECK(port.hung_up());
  clock.advance(100);
  CHECK(port.read(b, sizeof b).error() == core::status::link_down);  // nothing there yet
  robot = std::make_unique<posix::pty_pair>();
  REQUIRE(robot->open(link) == core::status::ok);
  clock.advance(50);
  CHECK(port.read(b, sizeof b).error() == core::status::link_down);  // rate-limited: not yet
  clock.advance(50);
  const auto r = port.read(b, sizeof b);
  REQUIRE(r.ok());
  CHECK(port.reopens() == 1);
  const std::uint8_t x[] = {0xFA, 0xFB};
  REQUIRE(robot->write(x, 2).value() == 2);
  CHECK(drain(port, b, 2) == 2);
}

TEST_CASE("pty_pair --link replaces a symlink but never a regular file", "[psos][posix]") {
  const std::string link = tmp_name("link");
  ::unlink(link.c_str());
  REQUIRE(::symlink("/nonexistent", link.c_str()) == 0);
  {
    posix::pty_pair p;
    REQUIRE(p.open(link) == core::status::ok);
    char target[256]{};
    REQUIRE(::readlink(link.c_str(), target, sizeof target - 1) > 0);
    CHECK(std::string(target) == p.slave_path());
  }
  const int fd = ::open(link.c_str(), O_CREAT | O_WRONLY, 0600);
  REQUIRE(fd >= 0);
  ::close(fd);
  posix::pty_pair q;
  CHECK(q.open(link) == core::status::invalid_argument);
  struct stat st{};
  REQUIRE(::lstat(link.c_str(), &st) == 0);
  CHECK(S_ISREG(st.st_mode));  // untouched
  ::unlink(link.c_str());
}

TEST_CASE("serial_port refuses a link made before the pty it names, without touching that pty", "[psos][posix]") {
  posix::pty_pair other;  // whoever got the number after the link's maker died
  REQUIRE(other.open() == core::status::ok);
  const link_dir dir;
  const std::string link = dir / "pioneer";
  REQUIRE(make_link(other.slave_path(), link, 3600));
  const std::uint8_t pending[] = {'l', 's', '\r'};
  REQUIRE(other.write(pending, sizeof pending).value() == sizeof pending);  // typed, not yet read
  posix::serial_port port;
  CHECK(port.open(link) == core::status::not_found);
  CHECK_FALSE(port.is_open());
  CHECK(port.stale_target() == other.slave_path());
  CHECK(port.open_failure(core::status::not_found) ==
        "stale link: " + link + " -> " + other.slave_path() +
            " was made before that terminal existed (the simulator that made it is gone); remove it or restart "
            "rprime-sim");
  std::uint8_t b[1];
  CHECK(port.write(b, 1).error() == core::status::link_down);
  std::uint8_t got[sizeof pending]{};
  CHECK(drain_raw(other.slave_path(), got, sizeof got) == sizeof pending);  // not flushed
  CHECK(std::equal(pending, pending + sizeof pending, got));
  // The last link of a chain decides: an old alias of a stale link is stale.
  const std::string alias = dir / "alias";
  REQUIRE(make_link(link, alias, 7200));
  CHECK(port.open(alias) == core::status::not_found);
  CHECK(port.stale_target() == other.slave_path());
}

TEST_CASE("serial_port opens fresh links, old aliases of them and old links to other devices", "[psos][posix]") {
  posix::pty_pair robot;
  REQUIRE(robot.open() == core::status::ok);
  const link_dir dir;
  const std::string link = dir / "pioneer";
  REQUIRE(make_link(robot.slave_path(), link));
  posix::serial_port port;
  CHECK(port.open(link) == core::status::ok);
  CHECK(port.stale_target().empty());
  const std::string alias = dir / "alias";
  REQUIRE(make_link("pioneer", alias, 3600));  // relative, older than the link it names
  CHECK(port.open(alias) == core::status::ok);
  const std::uint8_t x[] = {0xFA, 0xFB};
  REQUIRE(port.write(x, 2).value() == 2);
  std::uint8_t b[2]{};
  CHECK(drain(robot, b, 2) == 2);
  const std::string null_link = dir / "null";
  REQUIRE(make_link("/dev/null", null_link, 3600));  // not a devpts inode: the old rules
  CHECK(port.open(null_link) == core::status::invalid_argument);
  CHECK(port.stale_target().empty());
  CHECK(port.open_failure(core::status::invalid_argument) == "not a serial device or terminal");
  CHECK(port.open(link, 9601) == core::status::invalid_argument);
  CHECK(port.open_failure(core::status::invalid_argument) == "baud rate 9601 not supported");
  const std::string dangling = dir / "gone";
  REQUIRE(make_link("/dev/pts/no-such-pty", dangling, 3600));
  CHECK(port.open(dangling) == core::status::not_found);
  CHECK(port.stale_target().empty());
  CHECK(port.open_failure(core::status::not_found) == "no such device");
}

TEST_CASE("serial_port's auto-reopen skips a stale link until its maker replaces it", "[psos][posix]") {
  fakes::manual_clock clock{0};
  const link_dir dir;
  const std::string link = dir / "pioneer";
  auto robot = std::make_unique<posix::pty_pair>();
  REQUIRE(robot->open() == core::status::ok);
  REQUIRE(make_link(robot->slave_path(), link));
  posix::serial_port port;
  REQUIRE(port.open(link) == core::status::ok);
  port.set_auto_reopen(&clock, 100);
  robot.reset();  // SIGKILLed: the pty is gone, the link stays
  std::uint8_t b[8];
  CHECK(port.read(b, sizeof b).error() == core::status::link_down);
  REQUIRE(port.hung_up());
  // Someone else's pty; the link now names a terminal newer than itself
  // (dated back, as the kernel's reuse of the number would leave it).
  posix::pty_pair other;
  REQUIRE(other.open() == core::status::ok);
  REQUIRE(make_link(other.slave_path(), link, 3600));
  const std::uint8_t x[] = {0xFA, 0xFB, 0x06};
  for (int i = 0; i < 3; ++i) {
    clock.advance(100);
    CHECK(port.write(x, sizeof x).error() == core::status::link_down);
    CHECK(port.stale_target() == other.slave_path());
  }
  CHECK(port.reopens() == 0);
  CHECK(drain(other, b, sizeof b) == 0);  // nothing was written to it
  // A restarted simulator replaces the link: the next try attaches.
  posix::pty_pair restarted;
  REQUIRE(restarted.open() == core::status::ok);
  REQUIRE(make_link(restarted.slave_path(), link));
  clock.advance(100);
  REQUIRE(port.write(x, sizeof x).value() == sizeof x);
  CHECK(port.reopens() == 1);
  CHECK(port.stale_target().empty());
  std::uint8_t got[sizeof x]{};
  CHECK(drain(restarted, got, sizeof got) == sizeof x);
}
