// docs/PORTING.md §3's encoder example, compiled as written (CMake
// extracts the block after <!-- porting-encoder-example --> into
// porting_encoder.hpp) and run under both controllers: crisp and
// interpolated steps stay in its table, its fuzzy states sum to one, and a
// reading outside every band is its crisp state.
#include <catch2/catch.hpp>

#include "core/scenario.hpp"
#include "porting_encoder.hpp"
#include "rprime/core/interpolating_agent.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
controller<front_side_encoder> g_crisp;
fuzzy_controller<front_side_encoder> g_fuzzy;
}  // namespace

TEST_CASE("the PORTING.md encoder learns under controller and fuzzy_controller", "[core][porting]") {
  test::toy_world w(4242);
  const front_side_encoder enc;
  int interpolated = 0;
  for (int i = 0; i < 3000; ++i) {
    const observation o = w.observe();
    const state_phi s = enc.encode_state(o);
    REQUIRE(s.state < front_side_encoder::state_count);
    CHECK(s.phi >= q16::from_ratio(1, 2));
    CHECK(s.bump == (s.state == front_side_encoder::bump_state));
    fuzzy_neighbour n[4];
    const std::uint8_t count = enc.neighbours(o, 0, n);
    REQUIRE(count >= 1);
    REQUIRE(count <= 4);
    std::int32_t sum = 0;
    for (std::uint8_t j = 0; j < count; ++j) {
      CHECK(n[j].state < front_side_encoder::state_count);
      sum += n[j].weight.raw;
    }
    CHECK(sum == q16::one_raw);
    interpolated += count > 1 ? 1 : 0;
    const action a = i < 500 ? g_crisp.teach_step(o, test::toy_world::teacher(o)) : g_crisp.learn_step(o);
    (void)(i < 500 ? g_fuzzy.teach_step(o, test::toy_world::teacher(o)) : g_fuzzy.learn_step(o));
    w.apply(a);
  }
  CHECK(interpolated > 0);
  CHECK(g_crisp.counters().updates > 0);
  CHECK(g_fuzzy.counters().updates > 0);
  CHECK(g_crisp.saturations() == 0);
  CHECK(g_fuzzy.saturations() == 0);

  observation far{};
  for (auto& r : far.range_mm) r = 3000;
  far.valid_mask = 0x7F;
  fuzzy_neighbour n[4];
  REQUIRE(enc.neighbours(far, 0, n) == 1);
  CHECK(n[0].state == enc.encode_state(far).state);
  CHECK(n[0].state == ((3u << 2) | 3u));
}
