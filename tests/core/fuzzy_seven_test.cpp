// The seven-signal controller with fuzzy state interpolation: up to 128
// neighbour states per step, pruned to the K heaviest. Its own executable
// (262 KB of table: hosts only).
#include <catch2/catch.hpp>

#include "core/scenario.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
fuzzy_seven_controller g_a;
fuzzy_seven_controller g_b;
seven_signal_controller g_crisp;
std::uint8_t g_img[image_size_max<seven_signal_encoder>()];

// Every reading on a band boundary: all seven signals at degree 1/2.
observation on_boundaries() {
  observation o{};
  o.valid_mask = 0x7F;
  const std::uint16_t mm[7] = {450, 900, 1675, 450, 900, 1675, 450};
  for (unsigned d = 0; d < 7; ++d) o.range_mm[d] = mm[d];
  return o;
}
}  // namespace

TEST_CASE("seven-signal fuzzy states: 128 equal neighbours on the boundaries, pruned to K", "[core][seven]") {
  const seven_signal_encoder enc;
  fuzzy_neighbour n[128];
  REQUIRE(fuzzy_neighbours(enc, on_boundaries(), 0, n) == 128);
  std::int32_t sum = 0;
  for (const auto& x : n) {
    CHECK(x.weight.raw == q16::one_raw / 128);
    CHECK(x.state < seven_signal_encoder::bump_state);
    sum += x.weight.raw;
  }
  CHECK(sum == q16::one_raw);
  for (const std::uint8_t k : {std::uint8_t{8}, std::uint8_t{16}}) {
    REQUIRE(fuzzy_neighbours(enc, on_boundaries(), k, n) == k);
    sum = 0;
    for (std::uint8_t j = 0; j < k; ++j) sum += n[j].weight.raw;
    CHECK(sum == q16::one_raw);
    CHECK(n[0].weight.raw == q16::one_raw / k);  // equal weights stay equal
  }
  // Pruned neighbours are the heaviest of the full expansion.
  test::toy_world w(11);
  fuzzy_neighbour all[128];
  for (int i = 0; i < 500; ++i) {
    observation o = w.observe();
    o.bump = false;
    const std::uint8_t count = fuzzy_neighbours(enc, o, 0, all);
    const std::uint8_t kept = fuzzy_neighbours(enc, o, 8, n);
    REQUIRE(kept == (count < 8 ? count : 8));
    std::int32_t lightest_kept = q16::one_raw;
    sum = 0;
    for (std::uint8_t j = 0; j < kept; ++j) {
      sum += n[j].weight.raw;
      for (std::uint8_t k = 0; k < count; ++k) {
        if (all[k].state == n[j].state && all[k].weight.raw < lightest_kept) lightest_kept = all[k].weight.raw;
      }
    }
    CHECK(sum == q16::one_raw);
    int heavier_dropped = 0;
    for (std::uint8_t k = 0; k < count; ++k) {
      bool kept_k = false;
      for (std::uint8_t j = 0; j < kept; ++j) kept_k = kept_k || n[j].state == all[k].state;
      if (!kept_k && all[k].weight.raw > lightest_kept + 1) ++heavier_dropped;
    }
    CHECK(heavier_dropped == 0);
  }
}

TEST_CASE("the interpolating seven-signal controller learns and round-trips a version-2 image", "[core][seven]") {
  for (const std::uint8_t prune : {std::uint8_t{0}, std::uint8_t{8}}) {
    INFO("prune " << int{prune});
    agent_config cfg;
    cfg.algo = algorithm::q;
    cfg.interpolate = true;
    cfg.prune = prune;
    g_a.reset();
    REQUIRE(g_a.configure(cfg) == status::ok);
    test::toy_world w(3);
    int max_count = 0;
    for (int i = 0; i < 3000; ++i) {
      const observation o = w.observe();
      const action a = i < 1000 ? g_a.teach_step(o, test::toy_world::teacher(o)) : g_a.learn_step(o);
      max_count = g_a.neighbour_count() > max_count ? g_a.neighbour_count() : max_count;
      w.apply(a);
    }
    CHECK(g_a.counters().updates == 2999);
    CHECK(g_a.saturations() == 0);
    if (prune == 0) {
      CHECK(max_count > 8);
    } else {
      CHECK(max_count == 8);
    }
    const auto n = save_image(g_a, 2, g_img, sizeof g_img);
    REQUIRE(n.ok());
    CHECK(n.value() == image_size_max<seven_signal_encoder>());
    g_b.reset();
    REQUIRE(load_image(g_b, g_img, n.value()) == status::ok);
    CHECK(g_b.table_crc() == g_a.table_crc());
    const auto info = inspect_image<seven_signal_encoder>(g_img, n.value());
    REQUIRE(info.ok());
    CHECK(info.value().config.prune == prune);
    CHECK(info.value().config.interpolate);
  }
}
