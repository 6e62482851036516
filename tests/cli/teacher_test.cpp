#include <catch2/catch.hpp>

#include "rprime/experiment/teacher.hpp"

using rprime::core::action;
using rprime::core::observation;
using rprime::experiment::reactive_teacher;

namespace {

observation open_space() {
  observation o;
  for (auto& r : o.range_mm) r = 3000;
  o.valid_mask = 0x7F;
  return o;
}

}  // namespace

TEST_CASE("teacher drives forward in open space and treats no-echo as far") {
  reactive_teacher t;
  CHECK(t.choose(open_space()) == action::forward);
  observation none;  // every disc invalid: nothing in range
  none.range_mm[3] = 100;  // a stale value on an invalid disc is ignored
  CHECK(t.choose(none) == action::forward);
}

TEST_CASE("teacher turns away from the nearer side and keeps turning until clear") {
  reactive_teacher t;
  observation o = open_space();
  o.range_mm[3] = 500;  // wall ahead
  o.range_mm[5] = 600;  // nearer on the right
  CHECK(t.choose(o) == action::spin_left);
  o.range_mm[3] = 800;  // still not clear (clear_mm 900): same direction, no dithering
  o.range_mm[5] = 3000;
  o.range_mm[1] = 700;  // now the left looks nearer, but it keeps its turn
  CHECK(t.choose(o) == action::spin_left);
  CHECK(t.choose(open_space()) == action::forward);
}

TEST_CASE("teacher backs off after a bump, then turns") {
  reactive_teacher t;
  observation o = open_space();
  o.bump = true;
  o.range_mm[3] = 250;
  o.range_mm[1] = 300;  // left is nearer: it will turn right
  CHECK(t.choose(o) == action::backward);
  o.bump = false;
  CHECK(t.choose(o) == action::backward);
  CHECK(t.choose(o) == action::backward);
  CHECK(t.choose(o) == action::spin_right);
}

TEST_CASE("teacher turns away from a side wall that is too close") {
  reactive_teacher t;
  observation o = open_space();
  o.range_mm[6] = 250;  // right disc nearly touching
  CHECK(t.choose(o) == action::spin_left);
}

TEST_CASE("teacher escapes a tight spot where no heading reads clear") {
  reactive_teacher t;
  observation o = open_space();
  // Every heading is blocked at 600 mm except one, a little more open
  // (800 mm), seen once per revolution (60 steps).
  auto at = [](int spins) {
    observation v = open_space();
    for (auto& r : v.range_mm) r = static_cast<std::uint16_t>(spins % 60 == 20 ? 800 : 600);
    return v;
  };
  int spins = 0;
  action a = t.choose(at(0));
  while (a != action::forward && spins < 500) a = t.choose(at(++spins));
  CHECK(a == action::forward);
  CHECK(spins == 80);  // a full turn first, then the most open heading when it comes round again
  // While escaping, 400 mm ahead no longer makes it turn.
  for (auto& r : o.range_mm) r = 400;
  CHECK(t.choose(o) == action::forward);
}
