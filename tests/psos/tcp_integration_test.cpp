// rprime-sim over TCP (as MobileSim on 8101): connect, drive, close, and a
// second client gets a fresh session.
#include <catch2/catch.hpp>

#include <chrono>
#include <functional>

#include "rprime/posix/steady_clock.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/psos/backend.hpp"
#include "sim_process.hpp"

using namespace rprime;

namespace {

bool pump(psos::robot& bot, posix::tcp_client& s, const std::function<bool()>& until, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!until() && std::chrono::steady_clock::now() < end) {
    const int fd = s.fd();
    (void)posix::wait_readable(&fd, 1, 2);
    if (bot.link().poll().sip) (void)bot.motor().set_velocity({200, 20});
  }
  return until();
}

}  // namespace

TEST_CASE("parse_endpoint accepts [HOST:]PORT and rejects the rest", "[psos][tcp]") {
  posix::endpoint ep;
  CHECK(posix::parse_endpoint("8101", ep) == core::status::ok);
  CHECK(ep.host == "127.0.0.1");
  CHECK(ep.port == 8101);
  CHECK(posix::parse_endpoint("0.0.0.0:9000", ep) == core::status::ok);
  CHECK(ep.host == "0.0.0.0");
  CHECK(ep.port == 9000);
  CHECK(posix::parse_endpoint("[::1]:81", ep) == core::status::ok);
  CHECK(ep.host == "::1");
  CHECK(posix::parse_endpoint("127.0.0.1:0", ep, "127.0.0.1", true) == core::status::ok);
  CHECK(ep.port == 0);
  for (const char* bad : {"", "0", "65536", "host:", ":80", "80x", "h:-1", "123456"}) {
    CHECK(posix::parse_endpoint(bad, ep) == core::status::invalid_argument);
  }
}

TEST_CASE("controller side against rprime-sim over TCP", "[psos][tcp][integration]") {
  psos::test::sim_process sim;
  REQUIRE(sim.start(RPRIME_SIM_EXE, {"--world", "corridor", "--tcp", "127.0.0.1:0", "--lockstep"}));
  const std::string line = sim.wait_line("listening on");
  REQUIRE_FALSE(line.empty());
  posix::endpoint ep;
  REQUIRE(posix::parse_endpoint(line.substr(line.rfind(' ') + 1), ep) == core::status::ok);

  posix::steady_clock clock;
  for (int session = 1; session <= 2; ++session) {
    posix::tcp_client s(ep, clock);
    REQUIRE(s.open() == core::status::ok);
    psos::robot bot(s, clock);
    bot.link().start();
    REQUIRE(pump(bot, s, [&] { return bot.link().sip_seq() >= 100; }, 10000));
    CHECK(bot.link().connected());
    CHECK(bot.link().latest_sip().moving());
    CHECK(bot.link().stats().still_open == 0);  // a new TCP client is a new session
    CHECK(bot.link().rx_stats().rejected() == 0);
    (void)bot.link().close();
    for (int i = 0; i < 50 && bot.link().tx_pending() > 0; ++i) (void)bot.link().flush();
  }
}
