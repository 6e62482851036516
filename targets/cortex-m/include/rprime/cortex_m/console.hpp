// Minimal text output for heap-free programs (newlib's printf pulls in
// _malloc_r). Writes go to the semihosting console: for QEMU runs and a
// board with a debugger attached only.
#pragma once

#include <cstdint>

namespace rprime::cortex_m::console {

// Writes the NUL-terminated string s.
void put(const char* s);
// Decimal, no padding.
void put_u32(std::uint32_t v);
void put_i32(std::int32_t v);  // signed
// "0x" and 8 hex digits.
void put_hex(std::uint32_t v);
// put(label), put_u32(v), newline.
void line(const char* label, std::uint32_t v);
// put(label), then "H of S bytes" and a newline: the stack's high-water
// mark and its reserved size (cortex_m::stack_high_water, stack_size).
void stack_line(const char* label);

}  // namespace rprime::cortex_m::console
