// Determinism: the same seed and inputs give a bit-identical table, and the
// golden scenario (scenario.hpp) reproduces a checked-in CRC on every target.
#include <catch2/catch.hpp>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
paper_controller g_a;
paper_controller g_b;

void run(paper_controller& c, const agent_config& cfg) {
  test::run_golden_scenario(c, cfg, [](int, const observation&, action) {});
}
}  // namespace

TEST_CASE("the golden scenario reproduces its table CRC and rho", "[core][golden]") {
  run(g_a, test::golden_config());
  INFO("table CRC 0x" << std::hex << g_a.table_crc() << std::dec << ", rho raw " << g_a.rho_raw().raw);
  CHECK(g_a.table_crc() == test::golden_table_crc);
  CHECK(g_a.rho_raw().raw == test::golden_rho_raw);
  CHECK(g_a.saturations() == 0);
  CHECK(g_a.counters().steps == 10000);
  CHECK(g_a.counters().updates == 9999);
}

TEST_CASE("same seed and inputs give a bit-identical table", "[core][golden]") {
  for (const algorithm algo : {algorithm::r, algorithm::rprime, algorithm::q, algorithm::qprime}) {
    agent_config cfg = test::golden_config();
    cfg.algo = algo;
    run(g_a, cfg);
    run(g_b, cfg);
    INFO("algorithm " << to_string(algo));
    CHECK(g_a.table_crc() == g_b.table_crc());
    CHECK(g_a.rho_raw() == g_b.rho_raw());
    bool same = true;
    for (std::size_t i = 0; i < g_a.table_entries(); ++i) same = same && g_a.table()[i] == g_b.table()[i];
    CHECK(same);
  }
  // A different seed explores differently.
  agent_config other = test::golden_config();
  other.seed = test::golden_agent_seed + 1;
  run(g_a, test::golden_config());
  run(g_b, other);
  CHECK(g_a.table_crc() != g_b.table_crc());
}
