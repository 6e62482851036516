#include "rprime/cortex_m/semihosting.hpp"

namespace rprime::cortex_m::semihosting {
namespace {

enum : std::uint32_t {
  sys_open = 0x01,
  sys_close = 0x02,
  sys_write0 = 0x04,
  sys_write = 0x05,
  sys_get_cmdline = 0x15,
  sys_exit_extended = 0x20,
  adp_stopped_application_exit = 0x20026,
};

bool g_absent = false;

std::uint32_t call(std::uint32_t op, const void* arg) {
  if (g_absent) return 0xFFFFFFFFu;
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

bool present() { return !g_absent; }

void mark_absent() { g_absent = true; }

void write0(const char* s) { call(sys_write0, s); }

std::size_t write_stdout(const char* s, std::size_t n) {
  if (g_absent) return 0;
  const std::uint32_t block[3] = {1u, reinterpret_cast<std::uint32_t>(s), n};
  return n - call(sys_write, block);  // SYS_WRITE returns the bytes NOT written
}

core::result<std::size_t> command_line(char* buf, std::size_t size) {
  if (size == 0) return core::status::out_of_range;
  std::uint32_t block[2] = {reinterpret_cast<std::uint32_t>(buf), size};
  if (call(sys_get_cmdline, block) != 0) {
    buf[0] = '\0';
    return core::status::out_of_range;
  }
  return std::size_t{block[1]};
}

core::status write_file(const char* path, const std::uint8_t* data, std::size_t n) {
  std::size_t len = 0;
  while (path[len] != '\0') ++len;
  constexpr std::uint32_t mode_wb = 5;  // fopen "wb"
  const std::uint32_t open_block[3] = {reinterpret_cast<std::uint32_t>(path), mode_wb, len};
  const std::uint32_t fd = call(sys_open, open_block);
  if (fd == 0xFFFFFFFFu) return core::status::io_error;
  const std::uint32_t write_block[3] = {fd, reinterpret_cast<std::uint32_t>(data), n};
  const std::uint32_t left = call(sys_write, write_block);
  const std::uint32_t close_block[1] = {fd};
  const std::uint32_t closed = call(sys_close, close_block);
  return left == 0 && closed == 0 ? core::status::ok : core::status::io_error;
}

void exit(int status) {
  const std::uint32_t block[2] = {adp_stopped_application_exit, static_cast<std::uint32_t>(status)};
  for (;;) call(sys_exit_extended, block);
}

}  // namespace rprime::cortex_m::semihosting
