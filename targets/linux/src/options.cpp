#include "rprime/linux/options.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace rprime::linux_target {
namespace {

bool parse_u32(const char* s, std::uint32_t& out) {
  if (s == nullptr || *s == '\0' || *s == '-') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (errno != 0 || *end != '\0' || v > 0xFFFFFFFFull) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

}  // namespace

posix::result<options> parse_options(int argc, const char* const* argv) {
  options opts;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      opts.help = true;
      return opts;
    }
    const bool takes_value = a == "--serial" || a == "--baud" || a == "--can" || a == "--mode" || a == "--steps" ||
                             a == "--load" || a == "--save" || a == "--save-every" || a == "--report-every";
    if (!takes_value) {
      return posix::error{"unknown option '" + a + "'"};
    }
    if (i + 1 >= argc) {
      return posix::error{a + " needs a value"};
    }
    const char* v = argv[++i];
    std::uint32_t n = 0;
    if (a == "--serial") {
      opts.serial = v;
    } else if (a == "--can") {
      opts.can = v;
    } else if (a == "--load") {
      opts.load = v;
    } else if (a == "--save") {
      opts.save = v;
    } else if (a == "--mode") {
      if (std::strcmp(v, "learn") == 0) {
        opts.mode = run_mode::learn;
      } else if (std::strcmp(v, "eval") == 0) {
        opts.mode = run_mode::eval;
      } else {
        return posix::error{"--mode must be learn or eval, not '" + std::string(v) + "'"};
      }
    } else if (!parse_u32(v, n)) {
      return posix::error{a + " needs a non-negative integer, not '" + std::string(v) + "'"};
    } else if (a == "--baud") {
      if (n == 0) {
        return posix::error{"--baud must be positive"};
      }
      opts.baud = n;
    } else if (a == "--steps") {
      opts.steps = n;
    } else if (a == "--save-every") {
      opts.save_every = n;
    } else {
      opts.report_every = n;
    }
  }
  if (opts.serial.empty() == opts.can.empty()) {
    return posix::error{"give exactly one robot link: --serial DEV or --can IFACE"};
  }
  if (opts.save_every != 0 && opts.save.empty()) {
    return posix::error{"--save-every needs --save FILE"};
  }
  return opts;
}

}  // namespace rprime::linux_target
