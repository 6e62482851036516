#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "rprime/control/safety_reflex.hpp"

using namespace rprime;

namespace {
struct rig {
  fakes::manual_clock clock{1000};
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  control::safety_reflex reflex{sonar, bump, motor, clock};

  // One control period as the loop does it: every disc, then the bump.
  void sense() {
    for (std::uint8_t d = 0; d < sonar_count; ++d) (void)reflex.sonar().read(d);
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
  CHECK(r.reflex.motor().drive(action::forward) == status::ok);
  CHECK(r.motor.last() == hal::velocity{250, 0});

  r.bump.state.left = true;
  r.sense();
  CHECK(r.reflex.blocking());
  CHECK(r.reflex.motor().drive(action::forward) == status::ok);
  CHECK(r.motor.last() == hal::velocity{-150, 0});
  CHECK(r.reflex.counters().overrides == 1);
  // Spins and backward pass unchanged while blocking.
  CHECK(r.reflex.motor().drive(action::spin_left) == status::ok);
  CHECK(r.motor.last() == hal::velocity{0, 60});

  // Contact ends; still "just seen" for hold_ms (1000 ms), then forward is allowed again.
  r.bump.state.left = false;
  r.clock.advance(1000);
  r.sense();
  CHECK(r.reflex.blocking());
  r.clock.advance(1);
  r.sense();
  CHECK_FALSE(r.reflex.blocking());
  CHECK(r.reflex.motor().drive(action::forward) == status::ok);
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
  CHECK(r.reflex.motor().drive(action::forward) == status::ok);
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

TEST_CASE("the reflex forwards stop, failures and the profile, and a custom replacement") {
  fakes::manual_clock clock;
  fakes::fake_sonar sonar;
  fakes::fake_bump bump;
  fakes::fake_motor motor;
  hal::action_profile p;
  p.forward = {300, 0};
  motor.set_profile(p);
  control::reflex_config cfg;
  cfg.replace_with_backward = false;
  cfg.replacement = {0, 0};
  control::safety_reflex reflex(sonar, bump, motor, clock, cfg);
  sonar.set_all(200);
  bump.state.left = true;
  for (std::uint8_t d = 0; d < sonar_count; ++d) (void)reflex.sonar().read(d);
  (void)reflex.bump().read();
  CHECK(reflex.motor().drive(action::forward) == status::ok);
  CHECK(motor.last() == hal::velocity{0, 0});
  CHECK(reflex.motor().stop() == status::ok);
  CHECK(motor.stops() == 1);
  motor.reply = status::link_down;
  CHECK(reflex.motor().drive(action::backward) == status::link_down);
  sonar.fail_with = status::link_down;
  CHECK(reflex.sonar().read(0).error() == status::link_down);
  bump.fail_with = status::link_down;
  CHECK(reflex.bump().read().error() == status::link_down);
  CHECK(reflex.sonar().channel_count() == sonar_count);
  // Forward at the copied profile's speed when not blocking.
  control::safety_reflex free_reflex(sonar, bump, motor, clock);
  motor.reply = status::ok;
  CHECK(free_reflex.motor().drive(action::forward) == status::ok);
  CHECK(motor.last() == hal::velocity{300, 0});
}
