// POSIX transports: serial_port on a real pty (raw bytes both ways, bad
// baud, not a terminal, missing device, reopen after the master goes away),
// pty_pair's --link symlink rules.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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

}  // namespace

TEST_CASE("serial_port on a pty passes every byte value raw, both ways", "[psos][posix]") {
  posix::pty_pair robot;
  REQUIRE(robot.open() == status::ok);
  posix::serial_port port;
  REQUIRE(port.open(robot.slave_path()) == status::ok);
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
  CHECK(port.open("/dev/null", 9601) == status::invalid_argument);
  CHECK(port.open("/dev/null") == status::invalid_argument);  // not a tty
  CHECK(port.open("/nonexistent/ttyUSB9") == status::not_found);
  std::uint8_t b[1];
  CHECK(port.read(b, 1).error() == status::link_down);
  CHECK(port.write(b, 1).error() == status::link_down);
}

TEST_CASE("serial_port reports the hang-up and reopens the same path later", "[psos][posix]") {
  fakes::manual_clock clock{0};
  const std::string link = tmp_name("reopen");
  auto robot = std::make_unique<posix::pty_pair>();
  REQUIRE(robot->open(link) == status::ok);
  posix::serial_port port;
  REQUIRE(port.open(link) == status::ok);
  port.set_auto_reopen(&clock, 100);
  robot.reset();  // the simulator went away: the link is removed too
  struct stat st{};
  CHECK(::lstat(link.c_str(), &st) != 0);
  std::uint8_t b[8];
  CHECK(port.read(b, sizeof b).error() == status::link_down);
  CHECK(port.hung_up());
  clock.advance(100);
  CHECK(port.read(b, sizeof b).error() == status::link_down);  // nothing there yet
  robot = std::make_unique<posix::pty_pair>();
  REQUIRE(robot->open(link) == status::ok);
  clock.advance(50);
  CHECK(port.read(b, sizeof b).error() == status::link_down);  // rate-limited: not yet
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
    REQUIRE(p.open(link) == status::ok);
    char target[256]{};
    REQUIRE(::readlink(link.c_str(), target, sizeof target - 1) > 0);
    CHECK(std::string(target) == p.slave_path());
  }
  const int fd = ::open(link.c_str(), O_CREAT | O_WRONLY, 0600);
  REQUIRE(fd >= 0);
  ::close(fd);
  posix::pty_pair q;
  CHECK(q.open(link) == status::invalid_argument);
  struct stat st{};
  REQUIRE(::lstat(link.c_str(), &st) == 0);
  CHECK(S_ISREG(st.st_mode));  // untouched
  ::unlink(link.c_str());
}
