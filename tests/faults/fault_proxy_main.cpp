// rprime-fault-proxy: the PSOS fault proxy between two PTYs. It opens the
// robot's PTY (e.g. rprime-sim --pty --link PATH) and makes a new PTY for
// the controller (with a symlink), then forwards bytes through
// faults::psos_fault_proxy with the faults asked for. A scheduled close
// destroys the controller's PTY (the controller sees a hang-up) and, after
// --reopen-after, makes a new one at the same symlink.
//
// Prints "rprime-fault-proxy: link PATH -> /dev/pts/N" when ready and, at
// exit (--duration, SIGINT or SIGTERM), one line "counts: key=value ...".
#include <CLI/CLI.hpp>

#include <csignal>
#include <exception>
#include <cstdio>
#include <memory>
#include <string>

#include "psos_fault_proxy.hpp"
#include "rprime/posix/fd_stream.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*sig*/) { g_stop = 1; }

void print_counts(const rprime::faults::fault_counts& c) {
  (void)std::printf(
      "counts: packets=%u sips=%u robot_rejects=%u sips_intact=%u dropped_sips=%u flipped=%u bad_checksums=%u "
      "junk_bursts=%u junk_bytes=%u stalls=%u stall_bytes=%u closes=%u closed_bytes=%u motion_commands=%u "
      "stop_commands=%u motion_without_sip=%u motion_with_stale_disc=%u\n",
      c.packets, c.sips, c.robot_rejects, c.sips_intact, c.dropped_sips, c.flipped, c.bad_checksums, c.junk_bursts,
      c.junk_bytes, c.stalls, c.stall_bytes, c.closes, c.closed_bytes, c.motion_commands, c.stop_commands,
      c.motion_without_sip, c.motion_with_stale_disc);
  (void)std::fflush(stdout);
}

}  // namespace

int run(int argc, char** argv) {
  using namespace rprime;
  CLI::App app{"PSOS fault-injecting proxy between a robot PTY and a controller PTY"};
  std::string robot_path;
  std::string link;
  faults::psos_fault_config cfg;
  double stall_at_s = -1.0;
  double stall_for_s = 3.0;
  double close_at_s = -1.0;
  double reopen_after_s = 1.0;
  double duration_s = 0.0;
  app.add_option("--robot", robot_path, "the robot's serial device or PTY (e.g. rprime-sim's --link)")->required();
  app.add_option("--link", link, "symlink to create for the controller's PTY")->required();
  app.add_option("--seed", cfg.seed, "seed of the fault draws");
  app.add_option("--flip", cfg.flip_bit, "probability per packet of one flipped bit")->check(CLI::Range(0.0, 1.0));
  app.add_option("--bad-checksum", cfg.bad_checksum, "probability per packet of a wrong checksum")->check(CLI::Range(0.0, 1.0));
  app.add_option("--drop-sip", cfg.drop_sip, "probability per SIP of dropping it")->check(CLI::Range(0.0, 1.0));
  app.add_option("--junk", cfg.junk_burst, "probability per packet of a junk burst before it")->check(CLI::Range(0.0, 1.0));
  app.add_flag("--junk-headers", cfg.junk_headers, "junk bursts start with a fake FA FB header");
  app.add_option("--stall-at", stall_at_s, "start a 3 s (--stall-for) stall this many seconds after start: no bytes either way");
  app.add_option("--stall-for", stall_for_s, "stall length, seconds")->check(CLI::Range(0.0, 600.0));
  app.add_option("--close-at", close_at_s, "close the controller's PTY this many seconds after start");
  app.add_option("--reopen-after", reopen_after_s, "then make a new one after this many seconds")->check(CLI::Range(0.0, 600.0));
  app.add_option("--oracle-silence-ms", cfg.motion_silence_ms, "motion with no intact SIP for longer is a breach");
  app.add_option("--oracle-age-ms", cfg.motion_disc_age_ms, "motion with a disc reading older than this is a breach");
  app.add_option("--duration", duration_s, "exit after this many seconds (0: until signalled)");
  CLI11_PARSE(app, argc, argv);

  (void)std::signal(SIGINT, on_signal);
  (void)std::signal(SIGTERM, on_signal);
  (void)std::signal(SIGPIPE, SIG_IGN);

  posix::steady_clock clock;
  posix::serial_port robot;
  if (const core::status s = robot.open(robot_path); s != core::status::ok) {
    (void)std::fprintf(stderr, "rprime-fault-proxy: %s: %s\n", robot_path.c_str(), to_string(s));
    return 1;
  }
  robot.set_auto_reopen(&clock, 100);
  auto pty = std::make_unique<posix::pty_pair>();
  if (const core::status s = pty->open(link); s != core::status::ok) {
    (void)std::fprintf(stderr, "rprime-fault-proxy: cannot create the PTY at %s: %s\n", link.c_str(), to_string(s));
    return 1;
  }
  (void)std::printf("rprime-fault-proxy: link %s -> %s\n", link.c_str(), pty->slave_path().c_str());
  (void)std::fflush(stdout);

  const auto ms = [](double s) { return static_cast<hal::millis>(s * 1000.0); };
  faults::psos_fault_proxy proxy(robot, *pty, clock, cfg);
  const hal::millis t0 = clock.now_ms();
  bool stalled = false;
  bool closed = false;
  bool reopened = false;
  while (g_stop == 0) {
    const hal::millis t = hal::elapsed_ms(t0, clock.now_ms());
    if (duration_s > 0 && t >= ms(duration_s)) break;
    if (!stalled && stall_at_s >= 0 && t >= ms(stall_at_s)) {
      stalled = true;
      proxy.stall(ms(stall_for_s));
    }
    if (!closed && close_at_s >= 0 && t >= ms(close_at_s)) {
      closed = true;
      proxy.close();
      pty.reset();  // the controller's end hangs up
    }
    if (closed && !reopened && t >= ms(close_at_s + reopen_after_s)) {
      reopened = true;
      pty = std::make_unique<posix::pty_pair>();
      if (pty->open(link) != core::status::ok) {
        (void)std::fprintf(stderr, "rprime-fault-proxy: cannot recreate the PTY at %s\n", link.c_str());
        return 1;
      }
      proxy.reopen(*pty);
    }
    if (pty) {
      const int fds[2] = {robot.fd(), pty->fd()};
      (void)posix::wait_readable(fds, 2, 5);
      (void)proxy.pump();
    } else {
      const int fd = robot.fd();
      (void)posix::wait_readable(&fd, 1, 5);
      (void)proxy.pump();  // discards: closed
    }
  }
  print_counts(proxy.counts());
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    (void)std::fprintf(stderr, "rprime-fault-proxy: %s\n", e.what());
    return 1;
  }
}
