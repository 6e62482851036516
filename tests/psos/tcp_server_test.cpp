// rprime-sim's PSOS TCP server as other clients meet it: a client that
// dies stops the robot at once (not after the 2 s watchdog), a second
// client is refused at once instead of waiting in silence, an idle or
// half-packet session is dropped, parallel connects are all answered, and
// a P2OS model ends the connection on CLOSE (MobileSim) with the client
// reopening it.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "rprime/posix/steady_clock.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/psos/backend.hpp"
#include "sim_process.hpp"

using namespace rprime;

namespace {

using ms = std::chrono::milliseconds;

// Starts rprime-sim on a free loopback port; returns the endpoint.
posix::endpoint start_sim(psos::test::sim_process& sim, std::vector<std::string> extra) {
  std::vector<std::string> args{"--world", "corridor", "--tcp", "127.0.0.1:0"};
  args.insert(args.end(), extra.begin(), extra.end());
  REQUIRE(sim.start(RPRIME_SIM_EXE, args, true));
  const std::string line = sim.wait_line("listening on");
  REQUIRE_FALSE(line.empty());
  posix::endpoint ep;
  REQUIRE(posix::parse_endpoint(line.substr(line.rfind(' ') + 1), ep) == core::status::ok);
  return ep;
}

// ep's port on the loopback address.
sockaddr_in loopback(const posix::endpoint& ep) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(ep.port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

// A blocking socket connected to ep; -1 on failure.
int raw_connect(const posix::endpoint& ep) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const sockaddr_in a = loopback(ep);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// true when the peer closes `fd` (read() returns 0 or fails) within timeout_ms.
bool closed_by_peer(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  const auto end = std::chrono::steady_clock::now() + ms(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    if (::poll(&p, 1, 20) > 0) {
      char b[512];
      const ssize_t n = ::read(fd, b, sizeof b);
      if (n <= 0) return true;
    }
  }
  return false;
}

// A PSOS client of the simulator at ep: the TCP socket open, the link started.
struct client {
  posix::steady_clock clock;
  posix::tcp_client s;
  psos::robot bot;

  explicit client(const posix::endpoint& ep) : s(ep, clock), bot(s, clock) {
    REQUIRE(s.open() == core::status::ok);
    bot.link().start();
  }

  // Polls the link (commanding `drive` after every SIP while the motors are
  // enabled) until `until` holds or timeout_ms pass. Returns: until().
  bool pump(const std::function<bool()>& until, int timeout_ms, hal::velocity drive = {200, 0}) {
    const auto end = std::chrono::steady_clock::now() + ms(timeout_ms);
    while (!until() && std::chrono::steady_clock::now() < end) {
      const int fd = s.fd();
      (void)posix::wait_readable(&fd, 1, 2);
      if (bot.link().poll().sip && bot.link().motors_enabled()) (void)bot.motor().set_velocity(drive);
    }
    return until();
  }
};

}  // namespace

TEST_CASE("rprime-sim TCP: a client that dies stops the robot at once, counted", "[psos][sim][tcp]") {
  psos::test::sim_process sim;
  const posix::endpoint ep = start_sim(sim, {});
  {
    client c(ep);
    REQUIRE(c.pump([&] { return c.bot.link().sip_seq() >= 5 && c.bot.link().latest_sip().moving(); }, 5000));
  }  // the socket closes with no CLOSE and no stop: a kill -9
  const auto t0 = std::chrono::steady_clock::now();
  const std::string line = sim.wait_line("closed the connection", 1500);
  const auto waited = std::chrono::duration_cast<ms>(std::chrono::steady_clock::now() - t0).count();
  INFO("waited " << waited << " ms");
  CHECK_THAT(line, Catch::Contains("robot stopped"));
  CHECK(waited < 1000);  // well inside the 2 s watchdog the robot used to drive on
}

TEST_CASE("rprime-sim TCP: a second client is refused at once, the first keeps its session", "[psos][sim][tcp]") {
  psos::test::sim_process sim;
  const posix::endpoint ep = start_sim(sim, {"--lockstep"});
  client c(ep);
  psos::robot& bot = c.bot;
  REQUIRE(c.pump([&] { return bot.link().sip_seq() >= 3; }, 5000));
  const int second = raw_connect(ep);
  REQUIRE(second >= 0);
  const std::uint8_t sync0[6] = {0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00};
  (void)::write(second, sync0, sizeof sync0);
  CHECK(closed_by_peer(second, 1000));
  ::close(second);
  CHECK_THAT(sim.wait_line("refused", 1000), Catch::Contains("one client at a time"));
  const std::uint32_t before = bot.link().sip_seq();
  REQUIRE(c.pump([&] { return bot.link().sip_seq() >= before + 20; }, 5000));
  CHECK(bot.link().stats().link_losses == 0);
}

TEST_CASE("rprime-sim TCP: a session that sends no valid packet is dropped", "[psos][sim][tcp]") {
  psos::test::sim_process sim;
  const posix::endpoint ep = start_sim(sim, {"--idle-drop", "0.5"});
  const int idle = raw_connect(ep);
  REQUIRE(idle >= 0);
  const std::uint8_t half[3] = {0xFA, 0xFB, 0x03};  // half a packet, then nothing
  (void)::write(idle, half, sizeof half);
  CHECK(closed_by_peer(idle, 2000));
  ::close(idle);
  CHECK_THAT(sim.wait_line("dropped TCP client", 1000), Catch::Contains("no valid packet"));
  // The session is free again: a real client connects.
  client c(ep);
  CHECK(c.pump([&] { return c.bot.link().connected(); }, 3000));
}

TEST_CASE("rprime-sim TCP: 100 parallel connects are all answered while one client holds the session",
          "[psos][sim][tcp]") {
  psos::test::sim_process sim;
  const posix::endpoint ep = start_sim(sim, {"--lockstep"});
  client c(ep);
  psos::robot& bot = c.bot;
  REQUIRE(c.pump([&] { return bot.link().sip_seq() >= 3; }, 5000));
  std::vector<int> fds;
  for (int i = 0; i < 100; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    const sockaddr_in a = loopback(ep);
    (void)::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    fds.push_back(fd);
  }
  int answered = 0;
  const auto end = std::chrono::steady_clock::now() + ms(5000);
  std::vector<bool> done(fds.size(), false);
  while (answered < 100 && std::chrono::steady_clock::now() < end) {
    c.pump([] { return false; }, 5);
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (done[i]) continue;
      pollfd p{fds[i], POLLIN, 0};
      if (::poll(&p, 1, 0) > 0) {
        char b[16];
        if (::read(fds[i], b, sizeof b) <= 0) {  // closed by the server (EOF or reset)
          done[i] = true;
          ++answered;
        }
      }
    }
  }
  for (const int fd : fds) ::close(fd);
  CHECK(answered == 100);
  CHECK(bot.link().stats().link_losses == 0);
}

TEST_CASE("a P2OS model ends the connection on CLOSE, the client reopens it and reconnects",
          "[psos][sim][tcp]") {
  psos::test::sim_process sim;
  const posix::endpoint ep = start_sim(sim, {"--model", "p3dx"});
  client c(ep);
  psos::robot& bot = c.bot;
  REQUIRE(c.pump([&] { return bot.link().connected() && bot.link().motors_enabled(); }, 5000));
  CHECK(bot.link().stats().enables >= 1);
  CHECK(std::string(bot.link().robot_subclass()) == "p3dx");
  CHECK(&bot.link().profile() == &psos::p3dx);
  // The simulator freezes for 1.5 s: the client's link times out while the
  // robot's session stays open. On resuming, the robot answers the sync
  // with SIPs (still open); the client sends CLOSE, the robot ends the
  // connection, and the client reopens it and connects afresh.
  sim.signal(SIGSTOP);
  (void)c.pump([] { return false; }, 1500);
  CHECK(bot.link().lost());
  sim.signal(SIGCONT);
  REQUIRE(c.pump([&] { return bot.link().stats().connects >= 2 && bot.link().motors_enabled(); }, 8000));
  CHECK(bot.link().stats().link_losses == 1);
  CHECK(bot.link().stats().still_open >= 1);
  CHECK(bot.link().stats().reopens >= 1);
  CHECK_THAT(sim.wait_line("CLOSE ends TCP session", 1000), Catch::Contains("MobileSim"));
}
