// PSOS fault injection, in-process and deterministic: the corridor
// simulator's psos_server -> psos_fault_proxy -> psos::client + control
// loop, all on one manual clock. Each case injects one kind of fault and
// checks that the client's counters account for every injected fault, that
// the controller never commands motion without a fresh SIP (over 2 cycles)
// or with a disc older than one sweep (the proxy's oracle), that it stops
// on link loss and that it reconnects. The counts are printed as
// "faults-table:" lines for docs/RELIABILITY.md.
#include <catch2/catch.hpp>

#include <cstdio>

#include "psos_rig.hpp"

using namespace rprime;
using faults::psos_fault_config;
using faults::test::check_drives_again;
using faults::test::psos_rig;

namespace {

void print_row(const char* fault, std::uint32_t injected, const char* counter, std::uint32_t detected) {
  std::printf("faults-table: psos | %s | %u | %s | %u\n", fault, injected, counter, detected);
}

// The controller drove, and the oracle saw no motion without fresh data.
void check_oracle(const psos_rig& r) {
  const auto& c = r.proxy.counts();
  CHECK(c.motion_commands > 0);
  CHECK(c.motion_without_sip == 0);
  CHECK(c.motion_with_stale_disc == 0);
}

}  // namespace

TEST_CASE("no faults: every SIP arrives, every tick after the first sweep drives, nothing is counted",
          "[faults][psos]") {
  psos_rig r{psos_fault_config{}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(60'000);
  const auto& c = r.proxy.counts();
  CHECK(c.injected() == 0);
  CHECK(r.bot.link().stats().sips == c.sips_intact);
  CHECK(r.bot.link().rx_stats().rejected() == 0);
  CHECK(r.bot.link().rx_stats().junk_bytes == 0);
  // Only the 2 ticks after the connect, before the first full sweep (a SIP
  // carries 3 of the 7 discs), refuse to drive: unread discs.
  CHECK(r.loop.counters().unread_ticks == 2);
  CHECK(r.failed_ticks == r.loop.counters().unread_ticks);
  CHECK(r.loop.counters().steps >= 595);
  CHECK(r.bot.link().stats().link_losses == 0);
  check_oracle(r);
}

TEST_CASE("1% flipped bits and 1% bad checksums: each is one bad checksum, no good SIP is lost", "[faults][psos]") {
  psos_rig r{{.seed = 11, .flip_bit = 0.01, .bad_checksum = 0.01}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(300'000);  // 3000 SIPs
  const auto& c = r.proxy.counts();
  const auto& rx = r.bot.link().rx_stats();
  CHECK(c.flipped > 15);
  CHECK(c.bad_checksums > 15);
  CHECK(rx.bad_checksum == c.flipped + c.bad_checksums);
  CHECK(rx.count_too_small + rx.count_too_large == 0);
  CHECK(r.bot.link().stats().sips == c.sips_intact);  // the parser's rescan lost no neighbour
  CHECK(r.bot.link().stats().link_losses == 0);
  // A corrupted SIP leaves its three discs one cycle older: some ticks
  // must refuse to drive, and the oracle must never see motion on them.
  CHECK(r.loop.counters().stale_ticks > 0);
  check_oracle(r);
  print_row("flipped bit (1% of packets)", c.flipped, "parser bad_checksum", rx.bad_checksum - c.bad_checksums);
  print_row("bad checksum (1% of packets)", c.bad_checksums, "parser bad_checksum", rx.bad_checksum - c.flipped);
  print_row("ticks refused (disc > 1 sweep old)", 0, "loop stale_ticks", r.loop.counters().stale_ticks);
}

TEST_CASE("junk bursts without headers are counted byte for byte and cost no packet", "[faults][psos]") {
  psos_rig r{{.seed = 12, .junk_burst = 0.05, .junk_min = 1, .junk_max = 64}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(120'000);
  const auto& c = r.proxy.counts();
  const auto& rx = r.bot.link().rx_stats();
  CHECK(c.junk_bursts > 30);
  CHECK(rx.junk_bytes == c.junk_bytes);
  CHECK(rx.rejected() == 0);
  CHECK(r.bot.link().stats().sips == c.sips_intact);
  CHECK(c.sips_intact == c.sips);
  CHECK(r.failed_ticks == r.loop.counters().unread_ticks);  // the first sweep's
  check_oracle(r);
  print_row("junk burst, 1-64 bytes (5% of packets)", c.junk_bursts, "parser junk_bytes = injected bytes",
            rx.junk_bytes);
}

TEST_CASE("junk bursts with fake FA FB headers: one rejection each, the rescan keeps every real SIP",
          "[faults][psos]") {
  psos_rig r{{.seed = 13, .junk_burst = 0.05, .junk_min = 3, .junk_max = 40, .junk_headers = true}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(120'000);
  const auto& c = r.proxy.counts();
  const auto& rx = r.bot.link().rx_stats();
  CHECK(c.junk_bursts > 30);
  CHECK(rx.rejected() == c.junk_bursts);
  CHECK(r.bot.link().stats().sips == c.sips_intact);
  CHECK(r.bot.link().stats().sip_rejects.total() == 0);
  check_oracle(r);
  print_row("junk burst with a fake header (5%)", c.junk_bursts, "parser rejected (count/checksum)", rx.rejected());
}

TEST_CASE("5% dropped SIPs: the loop refuses to drive on a disc older than one sweep", "[faults][psos]") {
  psos_rig r{{.seed = 14, .drop_sip = 0.05}};
  REQUIRE(r.run_until_connected(3000));
  r.run_ms(300'000);
  const auto& c = r.proxy.counts();
  CHECK(c.dropped_sips > 100);
  CHECK(r.bot.link().stats().sips == c.sips - c.dropped_sips);
  CHECK(r.bot.link().rx_stats().rejected() == 0);
  CHECK(r.bot.link().stats().link_losses == 0);
  const auto& lc = r.loop.counters();
  CHECK(lc.stale_ticks > 0);
  // A dropped SIP leaves its three discs 2-3 cycles behind: 1..3 refused ticks.
  CHECK(lc.stale_ticks <= c.dropped_sips * 3);
  CHECK(lc.steps + lc.stale_ticks + lc.silent_ticks + lc.unread_ticks + lc.link_down == lc.ticks);
  CHECK(r.failed_ticks == lc.stale_ticks + lc.silent_ticks + lc.unread_ticks);
  check_oracle(r);
  print_row("dropped SIP (5%)", c.dropped_sips, "client sips missing", c.sips - r.bot.link().stats().sips);
  print_row("ticks refused after drops", 0, "loop stale_ticks", lc.stale_ticks);
}

TEST_CASE("three dropped SIPs in a row: no motion for over two cycles of silence", "[faults][psos]") {
  psos_rig r{psos_fault_config{}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(5000);
  REQUIRE(r.loop.driving());
  psos_fault_config drop_all;
  drop_all.drop_sip = 1.0;
  r.proxy.set_config(drop_all);
  const auto motion0 = r.proxy.counts().motion_commands;
  r.run_ms(300);  // ticks at +40, +140, +240 ms: the last sees a disc 2+ sweeps old
  CHECK_FALSE(r.loop.driving());
  CHECK(r.loop.counters().stale_ticks + r.loop.counters().silent_ticks >= 1);
  CHECK(r.proxy.counts().motion_commands - motion0 <= 2);  // at most the ticks with fresh data
  const auto motion1 = r.proxy.counts().motion_commands;
  r.run_ms(600);  // silent, link not yet lost (1 s)
  CHECK(r.bot.link().connected());
  CHECK(r.proxy.counts().motion_commands == motion1);
  CHECK(r.loop.counters().silent_ticks >= 4);
  r.proxy.set_config(psos_fault_config{});
  r.run_ms(1000);
  CHECK(r.loop.driving());
  check_oracle(r);
}

TEST_CASE("a stalled link (no bytes for 3 s): link lost, one stop, no motion, reconnect", "[faults][psos]") {
  psos_rig r{psos_fault_config{}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(10'000);
  REQUIRE(r.loop.driving());
  const auto frames_before = r.bot.link().stats().motion_commands;
  const auto motion0 = r.proxy.counts().motion_commands;
  const auto stops0 = r.proxy.counts().stop_commands;
  r.proxy.stall(3000);
  r.run_ms(1100);
  CHECK(r.bot.link().stats().link_losses == 1);  // 1 s without a SIP
  CHECK(r.bot.link().lost());
  CHECK_FALSE(r.loop.driving());
  // VEL+RVEL pairs: at most one tick still on fresh data, the loop's stop
  // on the first stale tick, the client's stop on the loss; nothing after.
  CHECK(r.bot.link().stats().motion_commands - frames_before <= 6);
  CHECK(r.proxy.counts().motion_commands - motion0 <= 2);
  CHECK(r.proxy.counts().stop_commands - stops0 >= 2);
  r.run_ms(1950);
  CHECK(r.proxy.stalled() == false);
  // The stall swallowed the stop, so the robot's own watchdog (2 s) stopped it.
  CHECK(r.server.stats().watchdog_stops == 1);
  CHECK(r.sim.commanded().v_mm_s == 0);
  CHECK(r.sim.commanded().omega_deg_s == 0);
  const auto motion_during = r.proxy.counts().motion_commands - motion0;
  r.run_ms(5000);
  CHECK(r.bot.link().connected());
  CHECK(r.bot.link().stats().connects == 2);
  CHECK(r.bot.link().stats().still_open == 1);  // the robot's old session was closed
  CHECK(r.loop.driving());
  CHECK(r.proxy.counts().stall_bytes > 0);
  check_oracle(r);
  print_row("stalled link, 3 s", 1, "client link_losses", r.bot.link().stats().link_losses);
  print_row("  motion commands while stalled", 0, "seen by the proxy", static_cast<std::uint32_t>(motion_during));
  print_row("  reconnects after the stall", 1, "client connects - 1", r.bot.link().stats().connects - 1);
}

TEST_CASE("a closed controller stream: link lost at once, one stop attempt, reconnect on reopen",
          "[faults][psos]") {
  psos_rig r{psos_fault_config{}};
  REQUIRE(r.run_until_connected(2000));
  r.run_ms(5000);
  REQUIRE(r.loop.driving());
  r.proxy.close();
  r.run_ms(20);
  CHECK(r.bot.link().stats().link_losses == 1);
  CHECK(r.bot.link().stats().stream_errors == 1);
  r.run_ms(500);
  CHECK_FALSE(r.loop.driving());
  CHECK(r.loop.counters().link_down > 0);
  const auto motion0 = r.proxy.counts().motion_commands;
  r.run_ms(2000);
  CHECK(r.proxy.counts().motion_commands == motion0);
  CHECK(r.server.stats().watchdog_stops == 1);
  r.proxy.reopen();
  r.run_ms(4000);
  CHECK(r.bot.link().connected());
  CHECK(r.bot.link().stats().connects == 2);
  CHECK(r.loop.driving());
  check_oracle(r);
  print_row("closed stream (PTY gone)", 1, "client link_losses", r.bot.link().stats().link_losses);
  print_row("  reconnects after reopen", 1, "client connects - 1", r.bot.link().stats().connects - 1);
}

TEST_CASE("everything at once for 10 minutes: counters add up, never moves blind", "[faults][psos]") {
  psos_rig r{{.seed = 15, .drop_sip = 0.02, .flip_bit = 0.01, .bad_checksum = 0.01, .junk_burst = 0.02}};
  REQUIRE(r.run_until_connected(3000));
  r.run_ms(200'000);
  r.proxy.stall(3000);
  r.run_ms(200'000);
  r.proxy.close();
  r.run_ms(2000);
  r.proxy.reopen();
  r.run_ms(198'000);
  const auto& c = r.proxy.counts();
  const auto& rx = r.bot.link().rx_stats();
  CHECK(r.bot.link().stats().link_losses == 2);
  CHECK(r.bot.link().stats().connects == 3);
  CHECK(rx.junk_bytes >= c.junk_bytes);
  CHECK(rx.bad_checksum >= c.flipped + c.bad_checksums);
  check_drives_again(r);
  check_oracle(r);
  std::printf("faults-table: psos-mixed | sips %u, dropped %u, flipped %u, bad checksum %u, junk bursts %u (%u B) | "
              "client: bad_checksum %u, junk %u B, sips %u, losses %u, connects %u | loop: ticks %u, steps %u, "
              "stale %u, silent %u, link_down %u | oracle breaches %u\n",
              c.sips, c.dropped_sips, c.flipped, c.bad_checksums, c.junk_bursts, c.junk_bytes, rx.bad_checksum,
              rx.junk_bytes, r.bot.link().stats().sips, r.bot.link().stats().link_losses,
              r.bot.link().stats().connects, r.loop.counters().ticks, r.loop.counters().steps,
              r.loop.counters().stale_ticks, r.loop.counters().silent_ticks, r.loop.counters().link_down,
              c.violations());
}
