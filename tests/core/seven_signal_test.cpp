// The seven-signal controller (the paper's future work): it learns through
// the same agent and round-trips through a policy image. Its own
// executable: the 262 KB table needs a host or a large target.
#include <catch2/catch.hpp>

#include "core/scenario.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
seven_signal_controller g_a;
seven_signal_controller g_b;
std::uint8_t g_img[image_size<seven_signal_encoder>()];
}  // namespace

TEST_CASE("the seven-signal controller learns and round-trips its image", "[core][seven]") {
  STATIC_REQUIRE(image_size<seven_signal_encoder>() == 88 + 16385 * 4 * 4 + 4);
  STATIC_REQUIRE(fits_ram_budget<seven_signal_encoder>());
  g_a.reset();
  test::toy_world w(3);
  std::uint32_t bumps = 0;
  for (int i = 0; i < 5000; ++i) {
    const observation o = w.observe();
    const action a = i < 1000 ? g_a.teach_step(o, test::toy_world::teacher(o)) : g_a.learn_step(o);
    CHECK(g_a.last().state < seven_signal_controller::state_count);
    bumps += g_a.last().bump ? 1u : 0u;
    w.apply(a);
  }
  CHECK(g_a.counters().updates == 4999);
  CHECK(g_a.counters().bumps == bumps);
  CHECK(g_a.saturations() == 0);
  CHECK(g_a.rho_raw().raw != 0);

  REQUIRE(save_image(g_a, 1, g_img, sizeof g_img).ok());
  g_b.reset();
  REQUIRE(load_image(g_b, g_img, sizeof g_img) == status::ok);
  CHECK(g_b.table_crc() == g_a.table_crc());
  CHECK(g_b.rho_raw() == g_a.rho_raw());
  // A seven-signal image is a mismatch for the paper controller.
  static paper_controller p;
  CHECK(load_image(p, g_img, sizeof g_img) == status::mismatch);
}
