// The control loop over the PSOS backend, against a scripted robot: after a
// connect no tick drives until a SIP carried every disc, and discs no SIP
// carried yet do not hide a silent robot from the loop's silence check.
#include <catch2/catch.hpp>

#include <vector>

#include "fakes/fake_hal.hpp"
#include "psos/psos_test_util.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/psos/backend.hpp"

using namespace rprime;

namespace {

struct rig : psos::test::wire_rig {
  psos::robot bot{wire, clock};
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop{ctrl, bot.sonar(), bot.bump(), bot.motor(), clock};

  rig() : wire_rig(1000) {
    core::agent_config cfg;
    cfg.epsilon = core::q30{};
    REQUIRE(ctrl.configure(cfg) == core::status::ok);
  }
  void reply(const std::vector<std::uint8_t>& b) {
    wire.push(b);
    (void)bot.link().poll();
  }
  // Handshake to connected; the first SIP carries no sonar reading.
  void connect() {
    bot.link().start();
    reply(psos::test::bytes_of(psos::pulse()));
    reply(psos::test::bytes_of(psos::open()));
    reply(psos::test::sync2_reply("r", "Pioneer", "psos1m"));
    reply(psos::test::sip_bytes());
    REQUIRE(bot.link().connected());
    (void)take();
  }
  // VEL/RVEL packets written since the last take(), with their arguments.
  std::vector<int> motion() {
    std::vector<int> args;
    for (const auto& p : take()) {
      if (p.type == 11 || p.type == 21) args.push_back(p.int_arg());
    }
    return args;
  }
};

}  // namespace

TEST_CASE("over PSOS the loop drives only once a SIP of this session carried every disc", "[control][psos][unread]") {
  rig r;
  r.connect();
  CHECK(r.loop.tick_learn() == core::status::timeout);
  CHECK(r.motion() == std::vector<int>{0, 0});  // the one stop
  const std::vector<std::vector<std::pair<std::uint8_t, std::uint16_t>>> sweep{{{0, 9000}, {1, 9000}, {2, 9000}},
                                                                               {{3, 9000}, {4, 9000}, {5, 9000}}};
  for (const auto& readings : sweep) {  // a Pioneer SIP carries 3 of the 7 discs
    r.clock.advance(100);
    r.reply(psos::test::sip_bytes(readings));
    CHECK(r.loop.tick_learn() == core::status::timeout);
    CHECK(r.motion().empty());
  }
  CHECK(r.loop.counters().unread_ticks == 3);
  CHECK(r.loop.counters().steps == 0);
  r.clock.advance(100);
  r.reply(psos::test::sip_bytes({{6, 9000}, {0, 9000}, {1, 9000}}));
  REQUIRE(r.loop.tick_learn() == core::status::ok);
  CHECK(r.loop.last().obs.valid_mask == 0x7F);
  CHECK(r.motion().size() == 2);  // VEL + RVEL of the chosen action
  CHECK(r.loop.counters().unread_ticks == 3);

  // A reconnect forgets the discs: no motion until the next full sweep.
  r.clock.advance(1000);
  (void)r.bot.link().poll();
  REQUIRE(r.bot.link().lost());
  (void)r.take();
  r.reply(psos::test::bytes_of(psos::pulse()));
  r.reply(psos::test::bytes_of(psos::open()));
  r.reply(psos::test::sync2_reply("r", "Pioneer", "psos1m"));
  r.reply(psos::test::sip_bytes({{0, 9000}, {1, 9000}, {2, 9000}}));
  REQUIRE(r.bot.link().connected());
  (void)r.take();
  CHECK(r.loop.tick_learn() == core::status::timeout);
  CHECK(r.motion() == std::vector<int>{0, 0});  // the loop's stop: it had not ticked during the outage
  CHECK(r.loop.counters().unread_ticks == 4);
  r.clock.advance(100);
  r.reply(psos::test::sip_bytes({{3, 9000}, {4, 9000}, {5, 9000}}));
  CHECK(r.loop.tick_learn() == core::status::timeout);
  CHECK(r.motion().empty());
  CHECK(r.loop.counters().unread_ticks == 5);
  CHECK(r.loop.counters().steps == 1);
}

TEST_CASE("over PSOS unread discs do not hide a silent robot", "[control][psos][unread]") {
  rig r;
  r.connect();
  r.reply(psos::test::sip_bytes({{0, 9000}, {1, 9000}, {2, 9000}}));
  r.clock.advance(250);  // no SIP for 2.5 periods; the link holds for 1 s
  (void)r.bot.link().poll();
  REQUIRE(r.bot.link().connected());
  CHECK(r.loop.tick_learn() == core::status::timeout);
  CHECK(r.loop.counters().silent_ticks == 1);
  CHECK(r.loop.counters().unread_ticks == 0);
  CHECK(r.loop.counters().steps == 0);
}
