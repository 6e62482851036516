// turn_memory_encoder: the turn memory, the shield's rules and the
// recovery after a contact; roaming_controller drives only allowed actions.
#include <catch2/catch.hpp>

#include <cstdint>

#include "rprime/core/turn_encoder.hpp"

namespace {

using rprime::action;
using rprime::observation;
using rprime::core::turn_memory_encoder;

constexpr unsigned bit(action a) { return 1u << static_cast<unsigned>(a); }

// Every disc valid at `mm`, except the left disc (0) at `left_mm`.
observation reading(std::uint16_t mm, std::uint16_t left_mm, bool bump) {
  observation o;
  for (auto& r : o.range_mm) r = mm;
  o.range_mm[0] = left_mm;
  o.valid_mask = 0x7F;
  o.bump = bump;
  return o;
}

observation open_space(bool bump = false) { return reading(3000, 3000, bump); }

}  // namespace

TEST_CASE("turn memory: the state is 3 * paper state + the turn in progress", "[core]") {
  turn_memory_encoder e;
  const auto none = e.encode_shielded(open_space());
  e.note(action::spin_right, false);
  const auto right = e.encode_shielded(open_space());
  e.note(action::spin_left, false);
  const auto left = e.encode_shielded(open_space());
  e.note(action::forward, false);
  const auto fwd = e.encode_shielded(open_space());
  CHECK(right.state == none.state + 1);
  CHECK(left.state == none.state + 2);
  CHECK(fwd.state == none.state);
  e.note(action::spin_left, false);
  const auto bumped = e.encode_shielded(open_space(true));
  CHECK(bumped.bump);
  CHECK(bumped.state == turn_memory_encoder::bump_state + 2);
}

TEST_CASE("shield: no reversing spin, backward only on a bump, no forward into a nearest front", "[core]") {
  turn_memory_encoder e;
  const auto free_run = e.encode_shielded(open_space());
  CHECK(free_run.allowed == (bit(action::forward) | bit(action::spin_right) | bit(action::spin_left)));
  e.note(action::spin_right, false);
  CHECK((e.encode_shielded(open_space()).allowed & bit(action::spin_left)) == 0);
  e.note(action::spin_left, false);
  CHECK((e.encode_shielded(open_space()).allowed & bit(action::spin_right)) == 0);
  e.forget();
  const auto wall = e.encode_shielded(reading(300, 3000, false));  // front nearest
  CHECK((wall.allowed & bit(action::forward)) == 0);
  CHECK((wall.allowed & bit(action::backward)) == 0);
  CHECK((e.encode_shielded(open_space(true)).allowed & bit(action::backward)) != 0);
}

TEST_CASE("shield: after a contact, no forward until recovery_spins() spins, even where every sonar reads far",
          "[core]") {
  turn_memory_encoder e;
  REQUIRE(e.recovery_spins() == 5);
  // A contact between the cones: every reading far, the bump flag set.
  const auto contact = e.encode_shielded(open_space(true));
  e.note(action::backward, contact.bump);
  CHECK(e.recovery_left() == 5);
  // The bump has cleared and every sonar reads far: forward still waits.
  for (int spin = 0; spin < 5; ++spin) {
    const auto s = e.encode_shielded(open_space());
    INFO("spin " << spin);
    CHECK((s.allowed & bit(action::forward)) == 0);
    CHECK((s.allowed & (bit(action::spin_right) | bit(action::spin_left))) != 0);
    e.note(action::spin_left, false);
  }
  CHECK(e.recovery_left() == 0);
  CHECK((e.encode_shielded(open_space()).allowed & bit(action::forward)) != 0);
}

TEST_CASE("shield: a contact that persists may still drive out forward (front not nearest)", "[core]") {
  turn_memory_encoder e;
  e.note(action::backward, true);
  e.note(action::spin_left, true);
  REQUIRE(e.recovery_left() == 5);
  CHECK((e.encode_shielded(open_space(true)).allowed & bit(action::forward)) != 0);
  CHECK((e.encode_shielded(reading(300, 3000, true)).allowed & bit(action::forward)) == 0);
}

TEST_CASE("shield: a new contact while recovering restarts the count, forget() ends it, 0 disables it",
          "[core]") {
  turn_memory_encoder e;
  e.note(action::backward, true);
  e.note(action::spin_right, false);
  e.note(action::spin_right, false);
  CHECK(e.recovery_left() == 3);
  e.note(action::spin_right, true);
  CHECK(e.recovery_left() == 5);
  e.forget();
  CHECK(e.recovery_left() == 0);
  CHECK(e.turn() == 0);
  e.set_recovery_spins(0);
  e.note(action::backward, true);
  CHECK(e.recovery_left() == 0);
  CHECK((e.encode_shielded(open_space()).allowed & bit(action::forward)) != 0);
}

TEST_CASE("roaming_controller: every action it returns is one its step's mask allowed", "[core]") {
  // Greedy steps: the full shield; learning steps: the shield without the
  // collision rules (step_mask adds forward).
  rprime::core::roaming_controller c;
  turn_memory_encoder shadow;  // the same memory, replayed from the returned actions
  std::uint32_t lcg = 12345;
  int learn_forward_vetoed = 0;  // learning steps that drove forward where the full shield forbids it
  for (int t = 0; t < 5000; ++t) {
    lcg = lcg * 1664525u + 1013904223u;
    const auto mm = static_cast<std::uint16_t>(200 + (lcg >> 8) % 3000);
    const auto left = static_cast<std::uint16_t>(200 + (lcg >> 4) % 3000);
    const observation o = reading(mm, left, (lcg >> 28) == 0);
    const auto s = shadow.encode_shielded(o);
    const bool greedy = t % 3 == 2;
    const action a = greedy ? c.eval_step(o) : c.learn_step(o);
    INFO("step " << t << (greedy ? " greedy" : " learning"));
    if (greedy) {
      REQUIRE((s.allowed & bit(a)) != 0);
    } else {
      REQUIRE((turn_memory_encoder::step_mask(rprime::core::step_kind::learn, s.allowed) & bit(a)) != 0);
      if ((s.allowed & bit(a)) == 0) ++learn_forward_vetoed;
    }
    shadow.note(a, s.bump);
  }
  CHECK(learn_forward_vetoed > 0);  // the lifted rules are really lifted
}
