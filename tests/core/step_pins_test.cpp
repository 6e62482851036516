// The interpolated and the shielded step, pinned: the golden scenario
// (scenario.hpp) through fuzzy_paper_controller and roaming_controller for
// every rule family, plain and φ-weighted (φ^2 of the state acted in for
// the weighted ones: every branch of the reward weighting), must reproduce
// these table CRCs and ρ. A change here is a change of the learning
// arithmetic of a step: justify it.
#include <catch2/catch.hpp>
#include <cstdint>

#include "core/scenario.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/turn_encoder.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {

fuzzy_paper_controller g_fuzzy;
roaming_controller g_roaming;

struct pin {
  algorithm algo;
  std::uint32_t crc;
  std::int64_t rho_raw;
};

agent_config config_for(algorithm algo) {
  agent_config cfg = test::golden_config();
  cfg.algo = algo;
  if (find_algorithm(algo)->weighted) {
    cfg.phi = phi_source::acted;
    cfg.phi_power = 2;
  }
  return cfg;
}

template <class Controller>
void check_pins(Controller& c, const pin (&pins)[6]) {
  for (const pin& p : pins) {
    const agent_config cfg = config_for(p.algo);
    test::run_golden_scenario(c, cfg, [](int, const observation&, action) {});
    INFO(to_string(p.algo) << ": table CRC 0x" << std::hex << c.table_crc() << std::dec << ", rho raw "
                           << c.rho_raw().raw);
    CHECK(c.table_crc() == p.crc);
    CHECK(c.rho_raw().raw == p.rho_raw);
    CHECK(c.saturations() == 0);
    CHECK(c.counters().updates == test::golden_total_steps - 1);
  }
}

}  // namespace

TEST_CASE("the interpolated step reproduces its pinned tables", "[core][golden]") {
  constexpr pin pins[] = {
      {algorithm::r, 0xE8800513u, 337080283231},      {algorithm::rprime, 0xF4F1B00Du, 252684189185},
      {algorithm::q, 0xA0ABDE98u, 0},                 {algorithm::qprime, 0x55C1CF3Au, 0},
      {algorithm::diffq, 0xA73D561Fu, 421813290286},  {algorithm::diffqprime, 0xE072B9AAu, 286741985035},
  };
  check_pins(g_fuzzy, pins);
}

// roaming_controller's shielded step (turn_encoder.hpp): the full shield on
// teacher and greedy steps, the collision rules lifted on learning steps
// (step_mask), the recovery of 5 spins after a contact.
TEST_CASE("the shielded step reproduces its pinned tables", "[core][golden]") {
  constexpr pin pins[] = {
      {algorithm::r, 0xC13EC74Fu, 379413926534},      {algorithm::rprime, 0x0960EE47u, 324938050508},
      {algorithm::q, 0x9DD54519u, 0},                 {algorithm::qprime, 0xE35D7FB0u, 0},
      {algorithm::diffq, 0x1D0BD758u, 402762918538},  {algorithm::diffqprime, 0xBF8401EDu, 325774947067},
  };
  check_pins(g_roaming, pins);
}
