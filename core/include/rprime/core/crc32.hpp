// CRC-32 (IEEE 802.3 / zlib / PNG): reflected polynomial 0xEDB88320,
// initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF. crc32("123456789") is
// 0xCBF43926. Nibble-table implementation: 64 bytes of tables, constexpr,
// no heap. Used by the policy image, the CAN protocol and the flash slots.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rprime::core {

namespace detail {
inline constexpr std::uint32_t crc32_nibble[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
    0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
    0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
}  // namespace detail

// Incremental form: start with crc32_init, feed crc32_update() any number
// of times, finish with crc32_final(). Pre: data points to n bytes (or n==0).
inline constexpr std::uint32_t crc32_init = 0xFFFFFFFFu;

// Feeds n bytes into a running CRC state. Returns: the new state.
constexpr std::uint32_t crc32_update(std::uint32_t state, const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    state ^= data[i];
    state = (state >> 4) ^ detail::crc32_nibble[state & 0xFu];
    state = (state >> 4) ^ detail::crc32_nibble[state & 0xFu];
  }
  return state;
}

// The CRC-32 of everything fed into `state`.
constexpr std::uint32_t crc32_final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }

// One-shot CRC-32 of n bytes.
constexpr std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  return crc32_final(crc32_update(crc32_init, data, n));
}

}  // namespace rprime::core
