// Command line of rprime-linux.
//   rprime-linux (--serial DEV [--baud N] | --can IFACE) [--mode learn|eval]
//                [--steps N] [--load FILE] [--save FILE] [--save-every N]
//                [--report-every N]
#pragma once

#include <cstdint>
#include <string>

#include "rprime/linux/session.hpp"

namespace rprime::linux_target {

// rprime-linux's command line, parsed.
struct options {
  std::string serial;              // PSOS robot on this serial device / pty
  std::uint32_t baud = 9600;  // serial rate
  std::string can;                 // or a CAN robot on this SocketCAN interface
  run_mode mode = run_mode::learn;  // learn or eval
  std::uint32_t steps = 0;         // stop after this many steps (0: until SIGINT/SIGTERM)
  std::string load;                // policy image to start from
  std::string save;                // policy image written at exit (and every save_every steps)
  std::uint32_t save_every = 0;    // 0: only at exit
  std::uint32_t report_every = 100;  // a status line every N steps on stderr (0: none)
  bool help = false;  // --help given
};

// The --help text.
inline constexpr const char* usage =
    "usage: rprime-linux (--serial DEV [--baud N] | --can IFACE) [--mode learn|eval]\n"
    "                    [--steps N] [--load FILE] [--save FILE] [--save-every N] [--report-every N]\n"
    "Runs the 65-state R' controller against a Pioneer 1 over PSOS (serial) or CAN\n"
    "(SocketCAN): one step per sensor cycle, until --steps or SIGINT/SIGTERM; then\n"
    "stops the motors and saves --save.\n";

// The options argv gives, or why they are wrong.
posix::result<options> parse_options(int argc, const char* const* argv);

}  // namespace rprime::linux_target
