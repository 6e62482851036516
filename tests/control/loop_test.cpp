// The controller loop against the HAL fakes: observation building (age,
// validity, missing discs), the three modes, and the stop-once rule on
// link loss, with injected time.
#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
struct rig {
  fakes::manual_clock clock{1000};
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  paper_controller ctrl;
  control::loop<paper_controller> loop;

  explicit rig(control::loop_config lcfg = {}, std::uint8_t discs = sonar_count)
      : sonar{discs}, loop{ctrl, sonar, bump, motor, clock, lcfg} {
    sonar.set_all(3000);
    agent_config cfg;
    cfg.epsilon = q30{};  // greedy: deterministic given the table
    (void)ctrl.configure(cfg);
  }
};

action always_backward(void* ctx, const observation&) {
  ++*static_cast<int*>(ctx);
  return action::backward;
}
}  // namespace

TEST_CASE("a tick reads all discs and the bump, steps and drives", "[control][loop]") {
  rig r;
  r.sonar.set(3, 400);
  REQUIRE(r.loop.tick_learn() == status::ok);
  const control::tick_record& t = r.loop.last();
  CHECK(t.stepped);
  CHECK(t.time_ms == 1000);
  CHECK(t.obs.valid_mask == 0x7F);
  CHECK(t.obs.range_mm[3] == 400);
  CHECK(t.step.state == three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::nearest, fuzzy_set::farthest));
  CHECK(t.step.phi.raw < q16::one_raw);  // 400 mm is inside the nearest/near band
  REQUIRE(r.motor.log.size() == 1);
  CHECK(r.motor.last() == r.loop.config().actions.of(t.step.act));
  CHECK(r.sonar.reads == 7);
  CHECK(r.loop.counters().steps == 1);
}

TEST_CASE("with stale_policy::invalid, stale and invalid readings are marked invalid", "[control][loop]") {
  control::loop_config cfg;
  cfg.on_stale = control::stale_policy::invalid;
  rig r{cfg};
  r.sonar.set(0, 300, true, 300);   // exactly max age: still valid
  r.sonar.set(6, 300, true, 301);   // too old
  r.sonar.set(2, 300, false, 0);    // no echo
  REQUIRE(r.loop.tick_eval() == status::ok);
  const observation& o = r.loop.last().obs;
  CHECK(o.valid_mask == (0x7F & ~(1u << 6) & ~(1u << 2)));
  CHECK(r.loop.counters().stale_readings == 1);
  CHECK(r.loop.counters().invalid_readings == 1);
  CHECK(r.loop.last().step.state ==
        three_signal_encoder::state_of(fuzzy_set::nearest, fuzzy_set::farthest, fuzzy_set::farthest));
}

TEST_CASE("the max age is configurable", "[control][loop]") {
  rig r{control::loop_config{50, control::stale_policy::invalid}};
  r.sonar.set_all(600);
  r.sonar.set(0, 600, true, 51);
  REQUIRE(r.loop.tick_eval() == status::ok);
  CHECK(r.loop.last().obs.valid_mask == 0x7E);
}

TEST_CASE("a valid reading older than one sweep stops the robot: no step, no motion", "[control][loop][stale]") {
  rig r;
  r.sonar.set(0, 3000, true, 300);  // exactly max age: still fresh
  REQUIRE(r.loop.tick_learn() == status::ok);
  REQUIRE(r.motor.log.size() == 1);
  CHECK_FALSE(r.motor.log.back().stop);
  r.sonar.set(4, 3000, true, 301);  // one disc missed its sweep
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK_FALSE(r.loop.last().stepped);
  CHECK(r.loop.last().result == status::timeout);
  REQUIRE(r.motor.log.size() == 2);
  CHECK(r.motor.log.back().stop);  // stopped once
  CHECK_FALSE(r.loop.driving());
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK(r.motor.log.size() == 2);  // and nothing more while stale
  CHECK(r.loop.counters().stale_ticks == 2);
  CHECK(r.loop.counters().stale_readings == 2);
  CHECK(r.loop.counters().outages == 1);
  CHECK(r.loop.counters().steps == 1);
  CHECK(r.ctrl.counters().updates == 0);  // no update spans the gap either
  // An invalid (no echo) disc with an old stamp does not stop it; only
  // readings that claim to be valid must be fresh.
  r.sonar.set(4, 5000, false, 900);
  r.sonar.set(1, 5000, false, 250);
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.driving());
  CHECK_FALSE(r.motor.log.back().stop);
  CHECK(r.loop.counters().steps == 2);
}

TEST_CASE("no fresh reading for over two periods stops the robot", "[control][loop][stale]") {
  rig r;
  for (std::uint8_t d = 0; d < 7; ++d) r.sonar.set(d, 5000, false, 200);  // all no-echo, 2 periods old
  REQUIRE(r.loop.tick_learn() == status::ok);
  for (std::uint8_t d = 0; d < 7; ++d) r.sonar.set(d, 5000, false, 201);
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK(r.loop.counters().silent_ticks == 1);
  CHECK(r.loop.counters().stale_ticks == 0);
  CHECK(r.motor.log.back().stop);
  r.sonar.set(3, 1000, true, 0);  // one fresh packet
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK_FALSE(r.motor.log.back().stop);
  CHECK(r.loop.counters().stops == 1);
}

TEST_CASE("an unread front disc stops the robot until it reports", "[control][loop][unread]") {
  rig r;
  r.sonar.set(3, 0, false, hal::never);  // no report since the connect
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK_FALSE(r.loop.last().stepped);
  REQUIRE(r.motor.log.size() == 1);
  CHECK(r.motor.log.back().stop);  // stopped once
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK(r.motor.log.size() == 1);  // and nothing more while unread
  CHECK(r.loop.counters().unread_ticks == 2);
  CHECK(r.loop.counters().invalid_readings == 2);
  CHECK(r.loop.counters().stale_ticks == 0);
  CHECK(r.loop.counters().silent_ticks == 0);
  CHECK(r.loop.counters().steps == 0);

  r.sonar.set(3, 400, true, 0);  // it reported
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.last().stepped);
  CHECK_FALSE(r.motor.log.back().stop);
  CHECK(r.loop.last().obs.valid_mask == 0x7F);
  CHECK(r.loop.counters().unread_ticks == 2);
  CHECK(r.loop.counters().steps == 1);
}

TEST_CASE("unread discs are not fresh: silence is seen while some discs are unread", "[control][loop][unread]") {
  rig r;
  for (std::uint8_t d = 0; d < 7; ++d) r.sonar.set(d, 0, false, hal::never);
  CHECK(r.loop.tick_learn() == status::timeout);  // nothing reported yet: unread, not silent
  CHECK(r.loop.counters().unread_ticks == 1);
  CHECK(r.loop.counters().silent_ticks == 0);
  for (std::uint8_t d = 0; d < 3; ++d) r.sonar.set(d, 2000, true, 201);  // one packet, 2+ periods ago
  CHECK(r.loop.tick_learn() == status::timeout);
  CHECK(r.loop.counters().silent_ticks == 1);
  CHECK(r.loop.counters().unread_ticks == 1);
  CHECK(r.motor.stops() == 1);
  CHECK(r.loop.counters().steps == 0);
}

TEST_CASE("with stale_policy::invalid an unread disc is invalid (farthest) and the loop drives",
          "[control][loop][unread]") {
  control::loop_config cfg;
  cfg.on_stale = control::stale_policy::invalid;
  rig r{cfg};
  r.sonar.set(3, 0, false, hal::never);
  REQUIRE(r.loop.tick_eval() == status::ok);
  CHECK(r.loop.last().stepped);
  CHECK(r.loop.last().obs.valid_mask == (0x7F & ~(1u << 3)));
  CHECK(r.loop.counters().invalid_readings == 1);
  CHECK(r.loop.counters().unread_ticks == 0);
  CHECK(r.loop.last().step.state ==
        three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::farthest, fuzzy_set::farthest));
}

TEST_CASE("max_silence_ms is configurable", "[control][loop][stale]") {
  control::loop_config cfg;
  cfg.max_age_ms = 1000;
  cfg.max_silence_ms = 500;
  rig r{cfg};
  for (std::uint8_t d = 0; d < 7; ++d) r.sonar.set(d, 800, true, 500);
  REQUIRE(r.loop.tick_eval() == status::ok);
  for (std::uint8_t d = 0; d < 7; ++d) r.sonar.set(d, 800, true, 501);
  CHECK(r.loop.tick_eval() == status::timeout);
  CHECK(r.loop.counters().silent_ticks == 1);
}

TEST_CASE("a sonar with fewer discs leaves the missing ones invalid", "[control][loop]") {
  rig r{{}, 5};
  r.sonar.set_all(600);
  REQUIRE(r.loop.tick_eval() == status::ok);
  CHECK(r.loop.last().obs.valid_mask == 0x1F);
  CHECK(r.loop.counters().invalid_readings == 2);
  CHECK(r.loop.counters().unread_ticks == 0);  // missing discs never report: not unread, no stop
  CHECK(r.loop.last().stepped);
}

TEST_CASE("bump is read into the observation and gives the collision state", "[control][loop]") {
  rig r;
  r.bump.state.right = true;
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.last().obs.bump);
  CHECK(r.loop.last().step.state == paper_controller::bump_state);
}

TEST_CASE("teach mode drives the teacher's action and learns from it", "[control][loop]") {
  rig r;
  REQUIRE(r.loop.tick_teach(action::spin_left) == status::ok);
  CHECK(r.motor.last() == r.loop.config().actions.spin_left);
  REQUIRE(r.loop.tick_teach(action::spin_left) == status::ok);
  CHECK(r.loop.last().step.updated);
  CHECK(r.loop.last().step.reward == q16::from_int(50));
  int calls = 0;
  REQUIRE(r.loop.tick_teach(&always_backward, &calls) == status::ok);
  CHECK(calls == 1);
  CHECK(r.motor.last() == r.loop.config().actions.backward);
  CHECK(r.loop.last().step.kind == step_kind::teach);
}

TEST_CASE("eval mode does not learn", "[control][loop]") {
  rig r;
  for (int i = 0; i < 5; ++i) REQUIRE(r.loop.tick_eval() == status::ok);
  CHECK(r.ctrl.counters().updates == 0);
  CHECK(r.motor.log.size() == 5);
}

TEST_CASE("link down stops the motors once and drives nothing until readings return", "[control][loop]") {
  rig r;
  REQUIRE(r.loop.tick_learn() == status::ok);
  REQUIRE(r.loop.tick_learn() == status::ok);
  const std::uint32_t updates = r.ctrl.counters().updates;
  r.sonar.fail_with = status::link_down;
  for (int i = 0; i < 4; ++i) {
    r.clock.advance(100);
    CHECK(r.loop.tick_learn() == status::link_down);
    CHECK_FALSE(r.loop.last().stepped);
  }
  CHECK_FALSE(r.loop.driving());
  REQUIRE(r.motor.log.size() == 3);  // two drives, then one stop
  CHECK(r.motor.log.back().stop);
  CHECK(r.motor.stops() == 1);
  CHECK(r.loop.counters().read_failures == 4);
  CHECK(r.loop.counters().link_down == 4);
  CHECK(r.loop.counters().outages == 1);
  CHECK(r.loop.counters().stops == 1);
  CHECK(r.ctrl.counters().updates == updates);

  // Readings are back: the loop drives again, without an update across the gap.
  r.sonar.fail_with = status::ok;
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.driving());
  CHECK_FALSE(r.loop.last().step.updated);
  CHECK(r.motor.log.size() == 4);
  CHECK_FALSE(r.motor.log.back().stop);
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.last().step.updated);

  // A second outage, from the bump this time, stops again (once).
  r.bump.fail_with = status::io_error;
  CHECK(r.loop.tick_learn() == status::io_error);
  CHECK(r.loop.tick_learn() == status::io_error);
  CHECK(r.motor.stops() == 2);
  CHECK(r.loop.counters().outages == 2);
  CHECK(r.loop.counters().read_failures == 6);
  CHECK(r.loop.counters().link_down == 4);
}

TEST_CASE("a failed drive is counted and handled like a read failure", "[control][loop]") {
  rig r;
  r.motor.reply = status::link_down;
  CHECK(r.loop.tick_learn() == status::link_down);
  CHECK(r.loop.counters().drive_failures == 1);
  CHECK(r.loop.counters().outages == 1);
  CHECK(r.motor.stops() == 1);
  CHECK_FALSE(r.loop.driving());
  CHECK(r.loop.tick_learn() == status::link_down);
  CHECK(r.motor.stops() == 1);  // already stopped: no second stop
  r.motor.reply = status::ok;
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.driving());
}

TEST_CASE("halt stops and forgets the previous step", "[control][loop]") {
  rig r;
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK(r.loop.halt() == status::ok);
  CHECK(r.motor.log.back().stop);
  REQUIRE(r.loop.tick_learn() == status::ok);
  CHECK_FALSE(r.loop.last().step.updated);
}

TEST_CASE("the loop commands each action as its loop_config velocity", "[control][loop]") {
  const control::action_profile defaults{};
  CHECK(defaults.of(action::forward) == hal::velocity{250, 0});
  CHECK(defaults.of(action::spin_right) == hal::velocity{0, -60});
  CHECK(defaults.of(action::spin_left) == hal::velocity{0, 60});
  CHECK(defaults.of(action::backward) == hal::velocity{-150, 0});

  control::loop_config cfg;
  cfg.actions.spin_left = {0, 25};
  cfg.actions.backward = {-80, 5};
  rig r{cfg};
  REQUIRE(r.loop.tick_teach(action::spin_left) == status::ok);
  CHECK(r.motor.last() == hal::velocity{0, 25});
  REQUIRE(r.loop.tick_teach(action::backward) == status::ok);
  CHECK(r.motor.last() == hal::velocity{-80, 5});
  CHECK(r.motor.stops() == 0);
}
