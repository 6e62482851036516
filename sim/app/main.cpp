// rprime-sim: the simulated Pioneer 1 (or a P2OS-family model, --model)
// served as a robot on a link.
//   rprime-sim --world corridor --pty --link /tmp/pioneer   # a serial robot
//   rprime-sim --world corridor --tcp 8101                  # like MobileSim, on 127.0.0.1
//   rprime-sim --bind 0.0.0.0 --tcp 8101                    # reachable from the network
//   rprime-sim --world corridor --pty --lockstep            # training speed
// Transports: --pty and --tcp (PSOS, sim/psos). The CAN backend adds
// --can IFACE in the "transports" block below.
#include <CLI/CLI.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <memory>
#include <optional>
#include <string>

#include "rprime/posix/fd_stream.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/steady_clock.hpp"
#include "rprime/posix/tcp.hpp"
#include "rprime/sim/can_serve.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/paced_stream.hpp"
#include "rprime/sim/psos_server.hpp"
#include "rprime/sim/simulator.hpp"
#include "view_hook.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct options {
  std::string world = "corridor";
  std::string robot;
  bool allow_outside_includes = false;
  std::uint64_t seed = 0;
  bool pty = false;
  std::string link;
  std::optional<std::string> tcp;
  std::string bind;
  std::string can;
  std::string can_trace;
  double speed = 1.0;
  bool lockstep = false;
  std::string name = "rprime-sim";
  std::string model = "psos1m";
  double idle_drop_s = 5.0;
  bool motors_off = false;
  double duration_s = 0.0;
  double stats_every_s = 0.0;
  std::uint32_t pace_baud = 0;
  std::optional<std::string> view;
};

// TCP sessions the main loop ended or refused.
struct tcp_counts {
  std::uint32_t refused = 0;  // second clients accepted and closed at once
  std::uint32_t idle_drops = 0;  // sessions dropped for sending no valid packet
};

void print_stats(const rprime::sim::psos_server& srv, const rprime::posix::tcp_server* tcp, const tcp_counts& t) {
  const auto& s = srv.stats();
  const auto& rx = srv.rx_stats();
  std::fprintf(stderr,
               "rprime-sim: %s, sips %u, packets %u, motion %u, watchdog stops %u, opens %u, closes %u, "
               "rx junk %u, rx rejected %u, bad args %u, tx dropped %u, command latency mean %.1f max %u ms, "
               "idle steps %u",
               srv.state() == rprime::sim::psos_server_state::open ? "open" : "waiting", s.sips, s.packets,
               s.motion_commands, s.watchdog_stops, s.opens, s.closes, rx.junk_bytes, rx.rejected(), s.bad_args,
               s.tx_dropped,
               s.answered_sips == 0 ? 0.0 : static_cast<double>(s.latency_ms_sum) / s.answered_sips,
               s.latency_ms_max, s.idle_steps);
  if (tcp != nullptr) {
    std::fprintf(stderr, ", sessions %u, client gone stops %u, hangups %u, refused %u, idle drops %u",
                 tcp->session(), s.client_gone_stops, s.hangups, t.refused, t.idle_drops);
  }
  std::fprintf(stderr, "\n");
}

}  // namespace

namespace {

// --duration: finite, 0 .. 2e6 s (a hal::millis deadline is wrap-safe to
// 2^31 ms, 24.8 days). "" when fine, else CLI11's error text.
std::string duration_range(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 2.0e6) {
    return "must be a number of seconds from 0 to 2000000, not '" + text + "'";
  }
  return {};
}

int run(int argc, char** argv) {
  using namespace rprime;
  options o;
  CLI::App app{"rprime-sim: a simulated Pioneer 1 served as a PSOS robot on a pty or TCP"};
  app.add_option("--world", o.world, "shipped world name or .toml/.map path")->capture_default_str();
  app.add_option("--robot", o.robot, "robot file name or path (default: Pioneer 1)");
  app.add_flag("--allow-outside-includes", o.allow_outside_includes,
               "let the world file's `map = ...` include a file outside its directory");
  app.add_option("--seed", o.seed, "simulator seed (start pose, noise, people)")->capture_default_str();
  // transports
  app.add_flag("--pty", o.pty, "serve on a new pseudo-terminal; prints its slave path");
  app.add_option("--link", o.link, "with --pty: also make this symlink to the slave (like socat)");
  app.add_option("--tcp", o.tcp, "serve on TCP [HOST:]PORT (default 127.0.0.1:8101; a non-loopback HOST needs --bind)")
      ->expected(0, 1)
      ->default_str("8101");
  app.add_option("--bind", o.bind,
                 "with --tcp: listen on this address even if it is not loopback (e.g. 0.0.0.0: every interface); "
                 "without it only 127.0.0.1/::1/localhost are accepted");
  app.add_option("--can", o.can, "serve as a CAN robot on this SocketCAN interface (e.g. vcan0; hal/can/rprime.dbc)");
  app.add_option("--can-trace", o.can_trace, "with --can: write every published cycle (pose, ranges) to this CSV");
  app.add_option("--speed", o.speed, "simulated time runs this many times faster (SIP period and watchdog scale)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  app.add_flag("--lockstep", o.lockstep,
               "accelerated training mode: advance one 100 ms SIP period per client motion command");
  app.add_option("--pace", o.pace_baud,
                 "PSOS: pace the robot's output to this serial rate, e.g. 9600 (real time; 0 = as fast as the link)")
      ->capture_default_str();
  app.add_option("--name", o.name,
                 "robot name answered to SYNC2 (ARIA treats a robot named MobileSim as a simulator: "
                 "--name MobileSim keeps it from probing for battery and sonar boards)")
      ->capture_default_str();
  app.add_option("--model", o.model,
                 "robot model served: psos1m (Pioneer 1, PSOS layout; default) or a P2OS-family model "
                 "(p3dx, p3at, p2dx, p2at, amigo, pionat): its SYNC2 subclass, factors, P2OS SIP layout, "
                 "motors off until ENABLE, CLOSE ends the connection")
      ->capture_default_str();
  app.add_flag("--motors-off", o.motors_off,
               "the motor power is off: a P2OS --model keeps its motors disabled after ENABLE (the SIP Flags "
               "say so); a Pioneer 1 accepts motion commands and does not move (PSOS has no such flag)");
  app.add_option("--idle-drop", o.idle_drop_s,
                 "TCP: drop a client that sends no valid packet for this many seconds (0 = never)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s,
                 "exit after this many real seconds, 0 to 2000000 (0 = run until signalled)")
      ->check(duration_range);
  app.add_option("--stats-every", o.stats_every_s, "print counters to stderr every N real seconds (0 = at exit only)");
  app.add_option("--view", o.view, "serve a live web view on [HOST:]PORT (default 127.0.0.1:8090; docs/VIEW.md)")
      ->expected(0, 1)
      ->default_str("8090");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help/--version exit 0; every usage error exits 2, like the checks below.
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (!o.link.empty() && !o.pty) {
    std::fprintf(stderr, "rprime-sim: --link needs --pty\n");
    return 2;
  }
  if ((o.pty ? 1 : 0) + (o.tcp ? 1 : 0) + (o.can.empty() ? 0 : 1) > 1) {
    std::fprintf(stderr, "rprime-sim: choose one transport: --pty, --tcp or --can\n");
    return 2;
  }
  if (!o.bind.empty() && (o.pty || !o.can.empty()) && !o.view) {
    std::fprintf(stderr, "rprime-sim: --bind is for --tcp and --view\n");
    return 2;
  }
  if (!o.can_trace.empty() && o.can.empty()) {
    std::fprintf(stderr, "rprime-sim: --can-trace needs --can\n");
    return 2;
  }
  if (o.view && !o.can.empty()) {
    std::fprintf(stderr, "rprime-sim: --view serves --pty and --tcp robots\n");
    return 2;
  }
  if (!o.pty && !o.tcp && o.can.empty()) o.tcp = std::string("8101");

  sim::load_options lo;
  lo.allow_outside_includes = o.allow_outside_includes;
  auto w = sim::open_world(o.world, lo);
  if (!w) {
    std::fprintf(stderr, "rprime-sim: %s\n", w.error().to_string().c_str());
    return 1;
  }
  const psos::robot_profile* model = psos::find_profile(o.model.c_str());
  if (model == nullptr) {
    std::fprintf(stderr, "rprime-sim: --model '%s': not a known model; known: %s\n", o.model.c_str(),
                 psos::known_subclasses);
    return 2;
  }
  // A P2OS model's ring comes from its shipped robot file (e.g. p3dx: 16 discs) unless --robot says otherwise.
  if (o.robot.empty() && model != &psos::pioneer1) o.robot = model->subclass;
  sim::robot_config robot;
  if (!o.robot.empty()) {
    auto r = sim::open_robot(o.robot);
    if (!r) {
      std::fprintf(stderr, "rprime-sim: %s\n", r.error().to_string().c_str());
      return 1;
    }
    robot = r.value();
  }
  if (robot.sonars.size() > model->sonar_count) {
    std::fprintf(stderr, "rprime-sim: robot '%s' has %zu sonar discs; model %s reports at most %u\n",
                 robot.name.c_str(), robot.sonars.size(), model->subclass, model->sonar_count);
    return 2;
  }
  auto made = sim::make_simulator(w.value(), robot, o.seed);  // std::bad_alloc: main reports it
  if (!made) {
    std::fprintf(stderr, "rprime-sim: world '%s': %s\n", o.world.c_str(), made.error().message.c_str());
    return 1;
  }
  const std::unique_ptr<sim::simulator> simulator = std::move(made).value();
  if (const std::string why = sim::describe_unplaceable(*simulator); !why.empty()) {
    std::fprintf(stderr, "rprime-sim: %s\n", why.c_str());
    return 1;
  }

  if (!o.can.empty()) {
    sim::can_serve_options co;
    co.iface = o.can;
    co.trace_csv = o.can_trace;
    co.robot.pacing = o.lockstep ? sim::can_pacing::lockstep : sim::can_pacing::realtime;
    // --speed: the cycle period and the watchdog shrink; each cycle is still one robot period of world time.
    const double period = static_cast<double>(robot.control_period_ms) / o.speed;
    co.robot.period_ms = period < 1.0 ? 1 : static_cast<hal::millis>(std::lround(period));
    co.robot.watchdog_ms = static_cast<hal::millis>(std::lround(500.0 / o.speed)) < co.robot.period_ms
                               ? co.robot.period_ms
                               : static_cast<hal::millis>(std::lround(500.0 / o.speed));
    co.duration_ms = static_cast<std::uint32_t>(o.duration_s * 1000.0);
    std::printf("rprime-sim: world '%s', robot '%s', CAN on %s, speed %gx%s\n", w.value().name.c_str(),
                robot.name.c_str(), o.can.c_str(), o.speed, o.lockstep ? ", lock-step" : "");
    std::fflush(stdout);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto served = sim::serve_can(*simulator, co, &g_stop);
    if (served) return 0;
    std::fprintf(stderr, "rprime-sim: %s\n", served.error().message.c_str());
    return 1;
  }

  posix::steady_clock real;
  posix::scaled_clock clock(real, o.speed);

  std::unique_ptr<posix::fd_stream> stream;
  posix::tcp_server* tcp = nullptr;
  std::string pty_path;
  if (o.pty) {
    auto p = std::make_unique<posix::pty_pair>();
    const core::status s = p->open(o.link);
    if (s != core::status::ok) {
      std::fprintf(stderr, "rprime-sim: cannot create the pty%s%s: %s\n", o.link.empty() ? "" : " link ",
                   o.link.c_str(), s == core::status::invalid_argument ? "the link path exists and is not a symlink"
                                                                 : "system error");
      return 1;
    }
    std::printf("rprime-sim: PTY %s\n", p->slave_path().c_str());
    pty_path = p->slave_path();
    if (!o.link.empty()) std::printf("rprime-sim: link %s -> %s\n", o.link.c_str(), p->slave_path().c_str());
    stream = std::move(p);
  } else {
    posix::endpoint ep;
    if (posix::parse_endpoint(*o.tcp, ep, o.bind.empty() ? "127.0.0.1" : o.bind, true) != core::status::ok) {
      std::fprintf(stderr, "rprime-sim: bad --tcp '%s': want [HOST:]PORT, port 0..65535 (0 = any free port)\n", o.tcp->c_str());
      return 2;
    }
    if (!o.bind.empty() && ep.host != o.bind) {
      std::fprintf(stderr, "rprime-sim: --tcp %s names host '%s' but --bind is '%s': give the host once\n",
                   o.tcp->c_str(), ep.host.c_str(), o.bind.c_str());
      return 2;
    }
    const bool remote = !o.bind.empty();
    if (!remote && !posix::is_loopback(ep)) {
      std::fprintf(stderr,
                   "rprime-sim: --tcp %s would listen beyond this machine (not a loopback address); "
                   "to expose the robot, say so: --bind %s --tcp %u\n",
                   o.tcp->c_str(), ep.host.c_str(), ep.port);
      return 2;
    }
    auto t = std::make_unique<posix::tcp_server>();
    const core::status s = t->listen(ep, remote);
    if (s != core::status::ok) {
      std::fprintf(stderr, "rprime-sim: cannot listen on %s:%u: %s\n", ep.host.c_str(), ep.port,
                   s == core::status::not_found ? "unknown host"
                   : s == core::status::invalid_argument ? "not a loopback address (use --bind)"
                                                    : "address in use or not permitted");
      return 1;
    }
    std::printf("rprime-sim: listening on %s:%u\n", ep.host.c_str(), t->port());
    tcp = t.get();
    stream = std::move(t);
  }
  std::printf("rprime-sim: world '%s', robot '%s', speed %gx%s\n", w.value().name.c_str(), robot.name.c_str(),
              o.speed, o.lockstep ? ", lock-step" : "");
  std::fflush(stdout);

  sim::psos_server_config cfg;
  cfg.name = o.name;
  cfg.lockstep = o.lockstep;
  cfg.profile = model;
  cfg.motors_locked_off = o.motors_off;

  if (model != &psos::pioneer1) cfg.subclass = o.model;
  std::unique_ptr<sim::paced_stream> paced;
  if (o.pace_baud > 0) paced = std::make_unique<sim::paced_stream>(*stream, real, o.pace_baud);
  sim::psos_server server(paced ? static_cast<hal::byte_stream&>(*paced) : *stream, *simulator, clock, cfg);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  sim_app::sim_view view;
  std::string link_name;
  if (o.view) {
    if (const auto started_view = view.start(*o.view, o.bind, *simulator); !started_view) {
      std::fprintf(stderr, "rprime-sim: %s\n", started_view.error().message.c_str());
      return started_view.error().exit_code;
    }
    std::fflush(stdout);
    link_name = tcp != nullptr ? "tcp port " + std::to_string(tcp->port()) : "pty " + pty_path;
  }
  std::string view_client = link_name;  // the view's "client": "tcp HOST:PORT" of the session's peer

  const hal::millis started = real.now_ms();
  hal::millis last_stats = started;
  std::uint32_t session = 0;
  std::uint32_t ended = 0;
  tcp_counts counts;
  hal::millis last_activity = started;  // real time of the session's accept or its last valid packet
  std::uint32_t seen_packets = 0;
  const auto idle_drop_ms = static_cast<hal::millis>(o.idle_drop_s * 1000.0);
  // TCP: a client that closed stops the robot at once (no 2 s watchdog run).
  const auto check_ended = [&] {
    if (tcp == nullptr || tcp->ended() == ended) return;
    ended = tcp->ended();
    const bool was_open = server.state() == sim::psos_server_state::open;
    server.client_gone();
    std::fprintf(stderr, "rprime-sim: TCP client of session %u closed the connection%s\n", session,
                 was_open ? ": robot stopped" : "");
  };
  while (g_stop == 0) {
    const int fds[2] = {stream->fd(), tcp != nullptr ? tcp->listen_fd() : -1};
    // Sleep until input arrives or ~1 ms before the next SIP is due.
    const double period_real = 100.0 / o.speed;
    const int wait_ms = o.lockstep ? 5 : static_cast<int>(period_real < 10.0 ? 1.0 : period_real / 10.0);
    (void)posix::wait_readable(fds, 2, wait_ms);
    check_ended();
    if (tcp != nullptr && tcp->session() != session) {
      session = tcp->session();
      server.reset_session();
      last_activity = real.now_ms();
      std::fprintf(stderr, "rprime-sim: TCP session %u: client %s\n", session, tcp->peer().c_str());
      if (o.view) view_client = "tcp " + tcp->peer();
    }
    if (tcp != nullptr && tcp->has_client()) {
      std::string who;
      if (const std::uint32_t n = tcp->refuse_waiting(&who); n > 0) {
        counts.refused += n;
        std::fprintf(stderr, "rprime-sim: refused %u more TCP client%s (last %s): one client at a time, session %u "
                     "with %s is open\n", n, n == 1 ? "" : "s", who.c_str(), session, tcp->peer().c_str());
      }
    }
    server.poll();
    check_ended();
    const hal::millis now = real.now_ms();
    if (o.view) {
      const bool up = tcp == nullptr || tcp->has_client();
      view.publish(*simulator, server, up ? view_client : link_name, up, now);
    }
    if (tcp != nullptr) {
      if (server.stats().packets != seen_packets) {
        seen_packets = server.stats().packets;
        last_activity = now;
      }
      if (server.take_hangup() && tcp->has_client()) {
        tcp->drop_client();
        server.reset_session();
        std::fprintf(stderr, "rprime-sim: CLOSE ends TCP session %u (as MobileSim does)\n", session);
      } else if (idle_drop_ms > 0 && tcp->has_client() && hal::elapsed_ms(last_activity, now) >= idle_drop_ms) {
        ++counts.idle_drops;
        std::fprintf(stderr, "rprime-sim: dropped TCP client %s of session %u: no valid packet for %.1f s\n",
                     tcp->peer().c_str(), session, o.idle_drop_s);
        tcp->drop_client();
        server.client_gone();
      }
    }
    if (o.stats_every_s > 0 && hal::elapsed_ms(last_stats, now) >= static_cast<hal::millis>(o.stats_every_s * 1000)) {
      last_stats = now;
      print_stats(server, tcp, counts);
    }
    if (o.duration_s > 0 && hal::elapsed_ms(started, now) >= static_cast<hal::millis>(o.duration_s * 1000)) break;
  }
  view.stop();
  print_stats(server, tcp, counts);
  return 0;
}

}  // namespace

// Running out of memory (a huge .map) or any exception nothing else
// handled ends the program with a message and exit status 1, not
// std::terminate.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("rprime-sim: out of memory: the world needs more memory than this machine gives it; try a smaller "
               ".map (docs/WORLDS.md: memory per wall)\n",
               stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rprime-sim: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "rprime-sim: unknown exception\n");
  }
  return 1;
}
