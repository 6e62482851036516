#include "rprime/cortex_m/console.hpp"

#include "rprime/cortex_m/runtime.hpp"
#include "rprime/cortex_m/semihosting.hpp"

namespace rprime::cortex_m::console {

void put(const char* s) { semihosting::write0(s); }

void put_u32(std::uint32_t v) {
  char buf[11];
  char* p = buf + sizeof buf;
  *--p = '\0';
  do {
    *--p = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0);
  put(p);
}

void put_i32(std::int32_t v) {
  if (v < 0) {
    put("-");
    put_u32(0u - static_cast<std::uint32_t>(v));
  } else {
    put_u32(static_cast<std::uint32_t>(v));
  }
}

void put_hex(std::uint32_t v) {
  char buf[11] = "0x";
  for (int i = 9; i >= 2; --i) {
    buf[i] = "0123456789abcdef"[v & 0xFu];
    v >>= 4;
  }
  buf[10] = '\0';
  put(buf);
}

void line(const char* label, std::uint32_t v) {
  put(label);
  put_u32(v);
  put("\n");
}

void stack_line(const char* label) {
  put(label);
  put_u32(static_cast<std::uint32_t>(stack_high_water()));
  put(" of ");
  put_u32(static_cast<std::uint32_t>(stack_size()));
  put(" bytes\n");
}

}  // namespace rprime::cortex_m::console
