// The in-process PSOS fault rig: the corridor simulator served by
// psos_server (real-time mode, a SIP every 100 ms of a manual clock), the
// fault proxy, and the controller (psos::robot + control::loop, R' from
// scratch) ticking on its own 100 ms timer, not on SIP arrival, so stale
// and missing SIPs reach the loop's freshness rules.
#pragma once

#include <catch2/catch.hpp>

#include <memory>

#include "../fakes/fake_hal.hpp"
#include "../psos/sim_fixture.hpp"
#include "psos_fault_proxy.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/psos_server.hpp"

namespace rprime::faults::test {

inline sim::simulator corridor_sim(std::uint64_t seed) {
  auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  return sim::simulator(w.value(), sim::robot_config{}, seed);
}

// After a faulty run, for either rig (a loop and run_ms): the loop takes at
// least 5 steps in the next second (10 ticks), i.e. it drives again.
template <class Rig>
void check_drives_again(Rig& r) {
  const auto steps = r.loop.counters().steps;
  r.run_ms(1000);
  CHECK(r.loop.counters().steps >= steps + 5);
}

struct psos_rig {
  static constexpr hal::millis step_ms = 10;     // simulation of the host's poll cadence
  static constexpr hal::millis tick_ms = 100;    // the controller's own period
  static constexpr hal::millis tick_phase = 40;  // ticks fall 40 ms after a SIP boundary

  fakes::manual_clock clock{0};
  psos::test::duplex pipe;
  sim::simulator sim;
  sim::psos_server server;
  psos_fault_proxy proxy;
  psos::robot bot;
  std::unique_ptr<core::paper_controller> ctrl = std::make_unique<core::paper_controller>();
  control::loop<core::paper_controller> loop;
  std::uint32_t failed_ticks = 0;

  explicit psos_rig(const psos_fault_config& cfg, std::uint64_t seed = 4)
      : sim(corridor_sim(seed)),
        server(pipe.a, sim, clock),
        proxy(pipe.b, clock, cfg),
        bot(proxy.controller_end(), clock),
        loop(*ctrl, bot.sonar(), bot.bump(), bot.motor(), clock) {
    core::agent_config ac;
    ac.seed = seed;
    REQUIRE(ctrl->configure(ac) == core::status::ok);
    bot.link().start();
  }

  // One poll cadence step: robot, proxy, client, maybe a control tick.
  void step() {
    clock.advance(step_ms);
    server.poll();
    (void)proxy.pump();
    (void)bot.link().poll();
    if (clock.now_ms() % tick_ms == tick_phase) {
      if (loop.tick_learn() != core::status::ok) ++failed_ticks;
    }
    (void)proxy.pump();  // the commands go out in the same instant
  }
  void run_ms(hal::millis ms) {
    for (hal::millis t = 0; t < ms; t += step_ms) step();
  }
  bool run_until_connected(hal::millis limit_ms) {
    for (hal::millis t = 0; t < limit_ms && !bot.link().connected(); t += step_ms) step();
    failed_ticks = 0;  // ticks before the first connect fail with link_down
    return bot.link().connected();
  }
};

}  // namespace rprime::faults::test
