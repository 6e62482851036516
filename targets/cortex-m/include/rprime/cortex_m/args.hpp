// Command-line words of a heap-free program (argv from semihosting's
// SYS_GET_CMDLINE): unsigned decimals, bare or as "key=digits".
#pragma once

#include <cstdint>
#include <cstring>

namespace rprime::cortex_m::args {

// The decimal digits s (not empty, nothing else) as a number into `out`.
// Returns: false (out unchanged) for a null or empty s or any other byte.
// No overflow check: more than 10 digits wrap modulo 2^32.
inline bool parse_u32(const char* s, std::uint32_t& out) {
  if (s == nullptr || *s == '\0') return false;
  std::uint32_t v = 0;
  for (; *s != '\0'; ++s) {
    if (*s < '0' || *s > '9') return false;
    v = v * 10u + static_cast<std::uint32_t>(*s - '0');
  }
  out = v;
  return true;
}

// "key=digits" with this key: the digits into `out` (parse_u32).
// Returns: false (out unchanged) for another key or no number after '='.
inline bool parse_key_u32(const char* arg, const char* key, std::uint32_t& out) {
  const std::size_t k = std::strlen(key);
  return std::strncmp(arg, key, k) == 0 && arg[k] == '=' && parse_u32(arg + k + 1, out);
}

}  // namespace rprime::cortex_m::args
