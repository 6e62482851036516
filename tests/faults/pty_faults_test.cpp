// End to end over real pseudo-terminals, in real time: rprime-sim --pty
// (a SIP every 100 ms) -> rprime-fault-proxy (3% flipped bits, 3% bad
// checksums, 5% dropped SIPs, 5% junk bursts, a 3 s stall at 4 s, its
// controller PTY closed at 10 s and recreated 0.5 s later) -> the
// controller (serial_port with auto-reopen, psos::robot, control::loop
// stepping on each SIP like rprime does). Checks: link lost in the stall
// and at the close, reconnected after both, no motion command while lost,
// the client's error counters cover what the proxy injected, and the
// proxy's oracle saw no motion without fresh data.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <map>
#include <sstream>

#include "psos/sim_process.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"
#include "rprime/psos/backend.hpp"

using namespace rprime;

namespace {

std::map<std::string, std::uint32_t> parse_counts(const std::string& line) {
  std::map<std::string, std::uint32_t> out;
  std::istringstream in(line.substr(line.find(':') + 1));
  std::string kv;
  while (in >> kv) {
    const auto eq = kv.find('=');
    if (eq != std::string::npos) out[kv.substr(0, eq)] = static_cast<std::uint32_t>(std::stoul(kv.substr(eq + 1)));
  }
  return out;
}

}  // namespace

TEST_CASE("controller vs rprime-sim through rprime-fault-proxy over PTYs", "[faults][pty][integration]") {
  const std::string base = "/tmp/rprime-faults-it-" + std::to_string(::getpid());
  const std::string robot_link = base + "-robot";
  const std::string ctrl_link = base + "-ctrl";
  psos::test::sim_process sim;
  REQUIRE(sim.start(RPRIME_SIM_EXE, {"--world", "corridor", "--seed", "3", "--pty", "--link", robot_link}));
  REQUIRE_FALSE(sim.wait_line("link ").empty());
  psos::test::sim_process proxy;
  REQUIRE(proxy.start(RPRIME_FAULT_PROXY_EXE,
                      {"--robot", robot_link, "--link", ctrl_link, "--seed", "7", "--flip", "0.03", "--bad-checksum",
                       "0.03", "--drop-sip", "0.05", "--junk", "0.05", "--stall-at", "4", "--stall-for", "3",
                       "--close-at", "10", "--reopen-after", "0.5",
                       // PTY latency and scheduling jitter: 50 ms of slack over the loop's 200/300 ms rules
                       "--oracle-silence-ms", "250", "--oracle-age-ms", "350"}));
  REQUIRE_FALSE(proxy.wait_line("rprime-fault-proxy: link").empty());
  const auto t0 = std::chrono::steady_clock::now();

  posix::steady_clock clock;
  posix::serial_port port;
  REQUIRE(port.open(ctrl_link) == core::status::ok);
  port.set_auto_reopen(&clock, 100);
  psos::robot bot(port, clock);
  psos::client& link = bot.link();
  auto ctrl = std::make_unique<core::paper_controller>();
  core::agent_config cfg;
  cfg.seed = 5;
  REQUIRE(ctrl->configure(cfg) == core::status::ok);
  control::loop<core::paper_controller> loop(*ctrl, bot.sonar(), bot.bump(), bot.motor(), clock);

  std::uint32_t motion_while_lost = 0;
  std::uint32_t motion_at_loss = 0;
  bool lost = false;
  std::uint32_t steps_at_12s = 0;
  hal::millis last_idle_tick = clock.now_ms();
  link.start();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(13000)) {
    if (steps_at_12s == 0 && std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(12000)) {
      steps_at_12s = loop.counters().steps;
    }
    const int fd = port.fd();
    (void)posix::wait_readable(&fd, 1, 2);
    const psos::poll_events ev = link.poll();
    if (ev.link_lost) {
      lost = true;
      motion_at_loss = link.stats().motion_commands;  // includes the loss's one stop
    }
    if (ev.connected) {
      if (lost) motion_while_lost += link.stats().motion_commands - motion_at_loss;
      lost = false;
    }
    if (ev.sip) (void)loop.tick_learn();
    if (!link.connected() && hal::elapsed_ms(last_idle_tick, clock.now_ms()) >= 100) {
      last_idle_tick = clock.now_ms();
      (void)loop.tick_learn();  // a host keeps ticking on a timer while the robot is gone
    }
  }
  const std::uint32_t steps_end = loop.counters().steps;
  (void)link.close();
  for (int i = 0; i < 50 && link.tx_pending() > 0; ++i) (void)link.flush();
  proxy.stop();
  const std::string counts_line = proxy.wait_line("counts:");
  sim.stop();
  REQUIRE_FALSE(counts_line.empty());
  auto c = parse_counts(counts_line);
  const auto& rx = link.rx_stats();
  const auto& st = link.stats();
  WARN("proxy " << counts_line);
  WARN("client: sips " << st.sips << ", bad_checksum " << rx.bad_checksum << ", junk " << rx.junk_bytes
                       << ", losses " << st.link_losses << ", connects " << st.connects << "; loop: ticks "
                       << loop.counters().ticks << ", steps " << steps_end << ", stale " << loop.counters().stale_ticks
                       << ", silent " << loop.counters().silent_ticks << ", link_down " << loop.counters().link_down);
  CHECK(c["stalls"] == 1);
  CHECK(c["closes"] == 1);
  CHECK(st.link_losses >= 2);
  CHECK(st.connects >= 3);
  CHECK(motion_while_lost == 0);
  CHECK(c["motion_commands"] > 20);
  CHECK(c["motion_without_sip"] == 0);
  CHECK(c["motion_with_stale_disc"] == 0);
  CHECK(c["flipped"] + c["bad_checksums"] > 0);
  // Every corrupted packet is one bad checksum; bytes cut at the hang-up may add a few.
  CHECK(rx.bad_checksum >= c["flipped"] + c["bad_checksums"]);
  CHECK(rx.bad_checksum <= c["flipped"] + c["bad_checksums"] + 3);
  CHECK(rx.junk_bytes >= c["junk_bytes"]);
  CHECK(st.sips <= c["sips_intact"]);
  CHECK(st.sips + 30 >= c["sips_intact"]);  // SIPs that arrived while resyncing are not counted as SIPs
  CHECK(steps_end > 50);
  // Driving again in the last second (real time: a loaded machine may run
  // only a few 100 ms cycles in it, so one step is the bar).
  CHECK(steps_end > steps_at_12s);
}
