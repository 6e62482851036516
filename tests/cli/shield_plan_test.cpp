// The host controller's shield plan (experiment/runtime_controller.hpp): with every
// rule it is the product's shield, each rule lifts alone, and the recovery
// in progress enters the state as the plan says.
#include <catch2/catch.hpp>

#include <cstdint>

#include "rprime/core/turn_encoder.hpp"
#include "rprime/experiment/runtime_controller.hpp"

namespace {

using rprime::core::action;
using rprime::core::observation;
using rprime::core::encoded_state;
using rprime::core::fuzzy_set;
using rprime::core::turn_memory_encoder;
using rprime::experiment::runtime_controller;
using rprime::experiment::encoder_kind;
using rprime::experiment::shield_plan;

constexpr unsigned bit(action a) { return 1u << static_cast<unsigned>(a); }

encoded_state reading(unsigned l, unsigned f, unsigned r, bool bump) {
  encoded_state e;
  e.signal_count = 3;
  e.set[0] = static_cast<fuzzy_set>(l);
  e.set[1] = static_cast<fuzzy_set>(f);
  e.set[2] = static_cast<fuzzy_set>(r);
  e.bump = bump;
  return e;
}

observation open_space(bool bump) {
  observation o;
  for (auto& r : o.range_mm) r = 3000;
  o.valid_mask = 0x7F;
  o.bump = bump;
  return o;
}

// Calls check(e, turn, recovering) for every paper-encoder reading (4^3
// classes x bump), turn memory and recovery flag; returns how many (768).
template <class Check>
int for_every_input(Check check) {
  int checked = 0;
  for (unsigned l = 0; l < 4; ++l) {
    for (unsigned f = 0; f < 4; ++f) {
      for (unsigned r = 0; r < 4; ++r) {
        for (int bump = 0; bump < 2; ++bump) {
          for (std::uint8_t turn = 0; turn < 3; ++turn) {
            for (int rec = 0; rec < 2; ++rec) {
              INFO("l " << l << " f " << f << " r " << r << " bump " << bump << " turn " << int{turn} << " rec " << rec);
              check(reading(l, f, r, bump != 0), turn, rec != 0);
              ++checked;
            }
          }
        }
      }
    }
  }
  return checked;
}

}  // namespace

TEST_CASE("shield_mask with every rule is the core shield, for every reading, turn and recovery", "[cli]") {
  const int checked = for_every_input([](const encoded_state& e, std::uint8_t turn, bool rec) {
    CHECK(rprime::experiment::shield_mask(e, turn, rec, rprime::experiment::shield_all) == turn_memory_encoder::allowed(e, turn, rec));
  });
  CHECK(checked == 768);
}

TEST_CASE("a learning step's mask is the product plan's: every rule but front, side and recovery", "[cli]") {
  const int checked = for_every_input([](const encoded_state& e, std::uint8_t turn, bool rec) {
    const std::uint8_t full = turn_memory_encoder::allowed(e, turn, rec);
    CHECK(turn_memory_encoder::step_mask(rprime::core::step_kind::learn, full) ==
          rprime::experiment::shield_mask(e, turn, rec, rprime::experiment::shield_learning));
    CHECK(turn_memory_encoder::step_mask(rprime::core::step_kind::teach, full) == full);
    CHECK(turn_memory_encoder::step_mask(rprime::core::step_kind::eval, full) == full);
  });
  CHECK(checked == 768);
  CHECK(shield_plan{}.is_default());
  CHECK(shield_plan{}.learn == rprime::experiment::shield_learning);
}

TEST_CASE("shield_mask: each rule lifts alone", "[cli]") {
  using namespace rprime::experiment;
  const unsigned all = bit(action::forward) | bit(action::spin_right) | bit(action::spin_left) | bit(action::backward);
  const encoded_state wall = reading(3, 0, 3, false);  // front nearest
  CHECK((shield_mask(wall, 0, false, shield_all) & bit(action::forward)) == 0);
  CHECK((shield_mask(wall, 0, false, shield_all & ~shield_front) & bit(action::forward)) != 0);
  const encoded_state side = reading(0, 1, 3, false);  // left nearest, front near
  CHECK((shield_mask(side, 0, false, shield_all & ~shield_front) & bit(action::forward)) == 0);
  CHECK((shield_mask(side, 0, false, shield_all & ~shield_side) & bit(action::forward)) != 0);
  const encoded_state open = reading(3, 3, 3, false);
  CHECK((shield_mask(open, 0, true, shield_all) & bit(action::forward)) == 0);
  CHECK((shield_mask(open, 0, true, shield_all & ~shield_recovery) & bit(action::forward)) != 0);
  CHECK((shield_mask(open, 1, false, shield_all) & bit(action::spin_left)) == 0);
  CHECK((shield_mask(open, 1, false, shield_all & ~shield_reversal) & bit(action::spin_left)) != 0);
  CHECK((shield_mask(open, 0, false, shield_all) & bit(action::backward)) == 0);
  CHECK(shield_mask(open, 0, false, shield_all & ~shield_backward) == all);
  CHECK(shield_mask(wall, 2, true, 0) == all);
}

TEST_CASE("shield plan: the recovery in progress enters the state as the plan says", "[cli]") {
  // Open space: every signal farthest (paper state 63), no turn in progress.
  constexpr std::uint16_t open_none = 63 * turn_memory_encoder::turn_values;
  SECTION("hidden: the product's 195 rows") {
    runtime_controller c(encoder_kind::turn, shield_plan{});
    CHECK(c.state_count() == 195);
  }
  SECTION("doubled: a recovering non-contact state is 195 rows further") {
    shield_plan p;
    p.recovery_state = shield_plan::recovery::doubled;
    runtime_controller c(encoder_kind::turn, p);
    CHECK(c.state_count() == 390);
    (void)c.eval_step(open_space(false));
    CHECK(c.last().state == open_none);
    (void)c.eval_step(open_space(true));  // contact: recovery starts
    CHECK(c.last().state >= turn_memory_encoder::bump_state);
    CHECK(c.last().state < turn_memory_encoder::state_count);
    const action a = c.eval_step(open_space(false));
    CHECK(c.last().state >= turn_memory_encoder::state_count);
    CHECK(c.last().state - turn_memory_encoder::state_count < turn_memory_encoder::bump_state);
    CHECK(a != action::forward);  // the recovery rule still holds in this plan's evaluation
  }
  SECTION("merged: the memory reads recovering (2) while recovering") {
    shield_plan p;
    p.recovery_state = shield_plan::recovery::merged;
    runtime_controller c(encoder_kind::turn, p);
    CHECK(c.state_count() == 195);
    (void)c.eval_step(open_space(true));
    (void)c.eval_step(open_space(false));
    CHECK(c.last().state == open_none + 2);
  }
}
