#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "rprime/control/safety_reflex.hpp"

using namespace rprime;

namespace {
// The loop's command for action `a`: its velocity in the default profile.
core::status drive(hal::motor& m, core::action a) { return m.set_velocity(control::action_profile{}.of(a)); }

struct rig {
  fakes::manual_clock clock{1000};
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  control::safety_reflex reflex{sonar, bump, motor, clock};

  // One control period as the loop does it: every disc, then the bump.
  void sense() {
    for (std::uint8_t d = 0; d < core::sonar_count; ++d) (void)reflex.sonar().read(d);
    (void)reflex.bump().read();
  }
};
}  // namespace

TEST_CASE("the reflex replaces forward with backward only when front is nearest and a bump was just seen") {
  rig r;
  r.sonar.set_all(3000);
  r.sonar.set(3, 300);  // front disc nearest
  r.sense();            // no bump yet
  REQUIRE_FALSE(r.reflex.blocking());
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});

  r.bump.state.left = true;
  r.sense();
  CHECK(r.reflex.blocking());
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{-150, 0});
  CHECK(r.reflex.counters().overrides == 1);
  // Spins and backward pass unchanged while blocking.
  CHECK(drive(r.reflex.motor(), core::action::spin_left) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{0, 60});

  // Contact ends; still "just seen" for hold_ms (1000 ms), then forward is allowed again.
  r.bump.state.left = false;
  r.clock.advance(1000);
  r.sense();
  CHECK(r.reflex.blocking());
  r.clock.advance(1);
  r.sense();
  CHECK_FALSE(r.reflex.blocking());
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});
  CHECK(r.reflex.counters().overrides == 1);
}

TEST_CASE("the reflex lets forward through after a bump when the front is not nearest") {
  rig r;
  r.sonar.set_all(3000);
  r.sonar.set(0, 100);  // side disc 0 is not a front disc
  r.sonar.set(6, 100);
  r.sonar.set(2, 450);  // exactly the boundary: not nearest
  r.bump.state.right = true;
  r.sense();
  CHECK(r.reflex.front_mm() == 450);
  CHECK_FALSE(r.reflex.blocking());
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});
}

TEST_CASE("invalid and stale front readings count as far") {
  rig r;
  r.sonar.set_all(3000);
  r.sonar.set(1, 200, false);      // invalid
  r.sonar.set(2, 200, true, 301);  // older than max_age_ms (300)
  r.bump.state.left = true;
  r.sense();
  CHECK(r.reflex.front_mm() == 3000);
  CHECK_FALSE(r.reflex.blocking());
  // A fresh nearest reading ages out too if not refreshed.
  r.sonar.set(2, 200);
  r.sense();
  CHECK(r.reflex.blocking());
  r.clock.advance(301);
  CHECK_FALSE(r.reflex.blocking());
}

TEST_CASE("the reflex forwards stop, failures and commands, and a custom replacement") {
  fakes::manual_clock clock;
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  control::reflex_config cfg;
  cfg.replace_with_backward = false;
  cfg.replacement = {0, 0};
  control::safety_reflex reflex(sonar, bump, motor, clock, cfg);
  sonar.set_all(200);
  bump.state.left = true;
  for (std::uint8_t d = 0; d < core::sonar_count; ++d) (void)reflex.sonar().read(d);
  (void)reflex.bump().read();
  CHECK(drive(reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(motor.last() == hal::velocity{0, 0});
  CHECK(reflex.motor().stop() == core::status::ok);
  CHECK(motor.stops() == 1);
  motor.reply = core::status::link_down;
  CHECK(drive(reflex.motor(), core::action::backward) == core::status::link_down);
  sonar.fail_with = core::status::link_down;
  CHECK(reflex.sonar().read(0).error() == core::status::link_down);
  bump.fail_with = core::status::link_down;
  CHECK(reflex.bump().read().error() == core::status::link_down);
  CHECK(reflex.sonar().channel_count() == core::sonar_count);
  // Forward at the commanded speed when not blocking.
  control::safety_reflex free_reflex(sonar, bump, motor, clock);
  motor.reply = core::status::ok;
  CHECK(free_reflex.motor().set_velocity({300, 0}) == core::status::ok);
  CHECK(motor.last() == hal::velocity{300, 0});
}

TEST_CASE("the reflex substitutes the backward and spin velocities of its action profile") {
  fakes::manual_clock clock{1000};
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  control::reflex_config cfg;
  cfg.actions.backward = {-90, 0};
  cfg.actions.spin_left = {0, 35};
  cfg.actions.spin_right = {0, -35};
  control::safety_reflex reflex(sonar, bump, motor, clock, cfg);
  sonar.set_all(3000);
  sonar.set(3, 300);
  sonar.set(6, 200);  // the right side is nearer: escape spins turn left
  bump.state.left = true;
  auto sense = [&] {
    for (std::uint8_t d = 0; d < core::sonar_count; ++d) (void)reflex.sonar().read(d);
    (void)reflex.bump().read();
  };
  sense();
  REQUIRE(reflex.blocking());
  CHECK(reflex.motor().set_velocity({250, 0}) == core::status::ok);
  CHECK(motor.last() == hal::velocity{-90, 0});
  sense();  // still in contact: the backward override failed
  CHECK(reflex.motor().set_velocity({250, 0}) == core::status::ok);
  CHECK(motor.last() == hal::velocity{0, 35});
}

// The deadlock: a wall behind, a box ahead. The front reads nearest, so
// every forward becomes backward; the wall blocks backward, so the bump
// stays set, and so does "just seen". The reflex must not hold the robot
// there: after an override that left the bump set, it replaces forward with
// a spin (away from the nearer side, one direction until the bump clears);
// after max_failed_overrides such overrides in a row it lets the command
// through until a bump read reports no contact.
TEST_CASE("an override that did not clear the bump lets a spin through, then the command itself") {
  rig r;
  r.sonar.set_all(3000);
  r.sonar.set(3, 160);  // box ahead
  r.sonar.set(4, 300);  // the right side is nearer: escape to the left
  r.bump.state.left = true;  // the wall behind: backward cannot clear it
  r.sense();
  REQUIRE(r.reflex.blocking());
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{-150, 0});  // first: backward, as before
  r.sense();  // still in contact: that override failed
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{0, 60});  // a spin, away from the nearer (right) side
  r.sonar.set(4, 3000);
  r.sonar.set(2, 200);  // the left now reads nearer: the escape keeps its direction
  r.sense();
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{0, 60});
  CHECK(r.reflex.counters().overrides == 3);
  CHECK(r.reflex.counters().failed_overrides == 2);

  // Up to max_failed_overrides (default 60: a full turn at 6 degrees a
  // period) failed overrides in a row; then forward goes through.
  const std::uint32_t limit = r.reflex.config().max_failed_overrides;
  REQUIRE(limit == 60);
  for (;;) {
    r.sense();
    if (r.reflex.counters().failed_overrides >= limit) break;
    CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
    REQUIRE(r.motor.last() == hal::velocity{0, 60});
  }
  CHECK(r.reflex.counters().escape_spins == limit - 1);  // every failed override but the first backward
  CHECK(r.reflex.blocking());  // the rule still holds, but it has failed `limit` times: released
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});
  CHECK(r.reflex.counters().released == 1);
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});

  // Contact ends: the reflex is armed again, and overrides with backward.
  r.bump.state.left = false;
  r.sense();
  r.bump.state.right = true;
  r.sense();
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{-150, 0});
}

TEST_CASE("an override that cleared the bump keeps the next one a backward") {
  rig r;
  r.sonar.set_all(3000);
  r.sonar.set(3, 300);
  r.bump.state.left = true;
  r.sense();
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);
  CHECK(r.motor.last() == hal::velocity{-150, 0});
  r.bump.state.left = false;  // backing off worked
  r.sense();
  CHECK(drive(r.reflex.motor(), core::action::forward) == core::status::ok);  // still "just seen": backward again
  CHECK(r.motor.last() == hal::velocity{-150, 0});
  CHECK(r.reflex.counters().failed_overrides == 0);
}
