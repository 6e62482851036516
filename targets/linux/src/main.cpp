// rprime-linux: the R' controller on an embedded Linux board (see
// options.hpp for the command line, session.hpp for the loop).
#include <cstdio>
#include <ctime>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "rprime/can/socketcan_port.hpp"
#include "rprime/linux/options.hpp"
#include "rprime/linux/session.hpp"
#include "rprime/posix/serial_port.hpp"
#include "rprime/posix/signals.hpp"
#include "rprime/posix/steady_clock.hpp"

namespace {

using namespace rprime;
using namespace rprime::linux_target;

void idle_1ms() {
  const timespec ts{0, 1000000};
  nanosleep(&ts, nullptr);
}

int run(session& s, const options& o) {
  std::uint32_t generation = 0;
  if (!o.load.empty()) {
    if (const auto loaded = load_policy(o.load, s.controller()); !loaded) {
      std::fprintf(stderr, "rprime-linux: %s\n", loaded.error().message.c_str());
      return 1;
    }
    std::fprintf(stderr, "rprime-linux: table from %s\n", o.load.c_str());
  }
  int rc = 0;
  while (posix::stop_signal() == 0 && (o.steps == 0 || s.stats().steps < o.steps)) {
    if (const char* sub = s.refused_subclass(); sub != nullptr) {
      std::fprintf(stderr, "rprime-linux: unknown robot subclass '%s'; known: %s\n", sub, psos::known_subclasses);
      rc = 1;
      break;
    }
    if (!s.run_once()) {
      idle_1ms();
      continue;
    }
    const std::uint32_t n = s.stats().steps;
    if (o.report_every != 0 && n % o.report_every == 0) {
      const auto& c = s.controller();
      std::fprintf(stderr, "rprime-linux: step %u rho %.3f bumps %u failures %u | %s\n", static_cast<unsigned>(n),
                   c.rho_double(), static_cast<unsigned>(c.counters().bumps),
                   static_cast<unsigned>(s.stats().step_failures), s.link_summary().c_str());
    }
    if (o.save_every != 0 && n % o.save_every == 0) {
      if (const auto saved = save_policy(o.save, s.controller(), ++generation); !saved) {
        std::fprintf(stderr, "rprime-linux: %s\n", saved.error().message.c_str());
      }
    }
  }
  if (posix::stop_signal() != 0)
    std::fprintf(stderr, "rprime-linux: %s: stopping the robot\n", posix::signal_name(posix::stop_signal()));
  (void)s.shutdown();
  if (!o.save.empty()) {
    if (const auto saved = save_policy(o.save, s.controller(), ++generation); !saved) {
      std::fprintf(stderr, "rprime-linux: %s\n", saved.error().message.c_str());
      rc = 1;
    } else {
      std::fprintf(stderr, "rprime-linux: saved %s\n", o.save.c_str());
    }
  }
  std::fprintf(stderr, "rprime-linux: %u steps, %u failed cycles | %s\n", static_cast<unsigned>(s.stats().steps),
               static_cast<unsigned>(s.stats().step_failures), s.link_summary().c_str());
  return rc;
}

int run_program(int argc, char** argv) {
  const auto parsed = parse_options(argc, argv);
  if (!parsed) {
    std::fprintf(stderr, "rprime-linux: %s\n%s", parsed.error().message.c_str(), usage);
    return 2;
  }
  const options& o = parsed.value();
  if (o.help) {
    std::fputs(usage, stdout);
    return 0;
  }
  posix::install_stop_handlers();
  if (!o.load.empty()) {  // a bad --load is refused before the robot's port is opened
    auto probe = std::make_unique<controller_type>();
    if (const auto loaded = load_policy(o.load, *probe); !loaded) {
      std::fprintf(stderr, "rprime-linux: %s\n", loaded.error().message.c_str());
      return 1;
    }
  }
  posix::steady_clock clock;
  if (!o.serial.empty()) {
    posix::serial_port port;
    const core::status st = port.open(o.serial, o.baud);
    if (st != core::status::ok) {
      std::fprintf(stderr, "rprime-linux: %s: %s\n", o.serial.c_str(), port.open_failure(st).c_str());
      return 1;
    }
    port.set_auto_reopen(&clock);
    session s{port, clock, o.mode};
    return run(s, o);
  }
  can::socketcan_port port;
  const core::status st = port.open_as(can::node::controller, o.can.c_str());
  if (st != core::status::ok) {
    std::fprintf(stderr, "rprime-linux: %s\n", port.error_message());
    return 1;
  }
  session s{port, clock, o.mode};
  return run(s, o);
}

}  // namespace

// Running out of memory (or any exception nothing else handled) ends the
// program with a message and exit status 1, not std::terminate.
int main(int argc, char** argv) {
  try {
    return run_program(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("rprime-linux: out of memory\n", stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rprime-linux: %s\n", e.what());
  }
  return 1;
}
