// The controller (core + control loop + PSOS backend) against the
// rprime-sim program over a real pseudo-terminal, in lock-step mode:
// >= 200 SIP cycles moving with sonar flowing; kill the simulator: link
// lost within 1 s and no further motion commands; restart it: reconnect.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <thread>

#include "psos_test_util.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"
#include "rprime/psos/backend.hpp"
#include "sim_process.hpp"

using namespace rprime;

namespace {

// Records every byte the client writes, to check what went on the wire.
class tap final : public hal::byte_stream {
 public:
  explicit tap(hal::byte_stream& inner) : inner_(inner) {}
  std::vector<std::uint8_t> written;

 private:
  core::result<std::size_t> do_write(const std::uint8_t* d, std::size_t n) override {
    const auto r = inner_.write(d, n);
    if (r.ok()) written.insert(written.end(), d, d + r.value());
    return r;
  }
  core::result<std::size_t> do_read(std::uint8_t* b, std::size_t n) override { return inner_.read(b, n); }
  hal::byte_stream& inner_;
};

std::size_t motion_frames(const std::vector<std::uint8_t>& bytes) {
  std::size_t n = 0;
  for (const auto& p : psos::test::packets_in(bytes)) n += (p.type == 11 || p.type == 21) ? 1 : 0;
  return n;
}

std::string link_path() { return "/tmp/rprime-psos-it-" + std::to_string(::getpid()); }

}  // namespace

TEST_CASE("controller vs rprime-sim over a PTY: run, kill, reconnect", "[psos][pty][integration]") {
  const std::string link = link_path();
  const std::vector<std::string> args{"--world", "corridor", "--seed", "3", "--pty", "--link", link, "--lockstep"};
  auto sim = std::make_unique<psos::test::sim_process>();
  REQUIRE(sim->start(RPRIME_SIM_EXE, args));
  REQUIRE_FALSE(sim->wait_line("link ").empty());

  posix::steady_clock clock;
  posix::serial_port port;
  REQUIRE(port.open(link) == core::status::ok);
  port.set_auto_reopen(&clock, 100);
  tap wire(port);
  psos::robot bot(wire, clock);
  psos::client& link_client = bot.link();

  core::paper_controller ctrl;
  core::agent_config cfg;
  cfg.seed = 11;
  REQUIRE(ctrl.configure(cfg) == core::status::ok);
  control::loop<core::paper_controller> loop(ctrl, bot.sonar(), bot.bump(), bot.motor(), clock);

  const auto pump = [&](auto&& until, int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!until() && std::chrono::steady_clock::now() < end) {
      const int fd = port.fd();
      (void)posix::wait_readable(&fd, 1, 2);
      const psos::poll_events ev = link_client.poll();
      if (ev.sip) (void)loop.tick_learn();
    }
    return until();
  };

  link_client.start();
  REQUIRE(pump([&] { return link_client.connected(); }, 5000));
  CHECK(std::string(link_client.robot_subclass()) == "psos1m");

  // >= 200 SIP cycles, one control step each.
  std::int32_t min_x = 1 << 30, max_x = -(1 << 30);
  std::uint32_t readings = 0;
  const std::uint32_t sips0 = link_client.sip_seq();
  REQUIRE(pump(
      [&] {
        const auto& s = link_client.latest_sip();
        min_x = std::min(min_x, s.x_mm);
        max_x = std::max(max_x, s.x_mm);
        return loop.counters().steps >= 220;
      },
      20000));
  for (std::uint8_t d = 0; d < 7; ++d) {
    const auto r = bot.sonar().read(d);
    REQUIRE(r.ok());
    readings += r.value().valid ? 1 : 0;
  }
  CHECK(link_client.sip_seq() - sips0 >= 200);
  CHECK(readings == 7);  // every disc reported
  CHECK(max_x > min_x);  // the robot moved
  CHECK(link_client.stats().sip_rejects.total() == 0);
  CHECK(link_client.rx_stats().rejected() == 0);
  CHECK(link_client.stats().link_losses == 0);

  // Kill the simulator: link lost within 1 s, then no motion commands.
  sim->kill_hard();
  // A killed simulator leaves its --link symlink behind, naming a /dev/pts
  // number the kernel hands to the next PTY anyone opens (under ctest -j,
  // another test's simulator). The auto-reopening port refuses that stale
  // link (the pty is newer than the link) instead of attaching to the other
  // robot (seen in CI before it did: 6 motion commands after the loss, and a
  // "connected" client the restarted simulator never saw); the restart
  // below replaces the link.
  const auto killed = std::chrono::steady_clock::now();
  REQUIRE(pump([&] { return link_client.lost(); }, 3000));
  const auto lost_after = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - killed);
  CHECK(lost_after.count() <= 1000);
  WARN("link lost reported " << lost_after.count() << " ms after the simulator was killed");
  const std::size_t motion_at_loss = motion_frames(wire.written);
  const std::uint32_t motion_stat = link_client.stats().motion_commands;
  // The host keeps ticking its loop on a timer while the robot is gone.
  for (int i = 0; i < 15; ++i) {
    (void)pump([] { return false; }, 100);
    (void)loop.tick_learn();
  }
  CHECK(motion_frames(wire.written) == motion_at_loss);
  CHECK(link_client.stats().motion_commands == motion_stat);
  CHECK(loop.counters().link_down > 0);
  CHECK_FALSE(loop.driving());

  // Restart it on the same link path: the port reopens, the client resyncs.
  sim = std::make_unique<psos::test::sim_process>();
  REQUIRE(sim->start(RPRIME_SIM_EXE, args));
  REQUIRE_FALSE(sim->wait_line("link ").empty());
  REQUIRE(pump([&] { return link_client.connected(); }, 8000));
  CHECK(link_client.stats().connects == 2);
  CHECK(port.reopens() >= 1);
  const std::uint32_t steps = loop.counters().steps;
  REQUIRE(pump([&] { return loop.counters().steps >= steps + 20; }, 5000));
  CHECK(loop.driving());

  (void)link_client.close();
  for (int i = 0; i < 50 && link_client.tx_pending() > 0; ++i) (void)link_client.flush();
  sim->stop();
}
