// PSOS packet framing (Pioneer 1 / Pioneer AT): FA FB, count, type, data,
// 16-bit checksum sent high byte first. Facts: docs psos-protocol.md §1.
// Freestanding: no heap, no OS headers, no floating point.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"

namespace rprime::psos {

// The two header bytes that start every packet.
inline constexpr std::uint8_t header0 = 0xFA;
inline constexpr std::uint8_t header1 = 0xFB;  // second header byte
// Largest count byte PSOS/P2OS accepts (M1 "<201", M2). AROS allows 249.
inline constexpr std::uint8_t max_count = 200;
// Smallest legal count: type byte + 2 checksum bytes.
inline constexpr std::uint8_t min_count = 3;
// Data bytes after the type byte in the largest packet.
inline constexpr std::size_t max_data = max_count - 3;
// Bytes on the wire of the largest packet: header + count + count bytes.
inline constexpr std::size_t max_wire = 3 + max_count;

// Argument type bytes that prefix a command's argument (§1).
inline constexpr std::uint8_t arg_int_pos = 0x3B;
inline constexpr std::uint8_t arg_int_neg = 0x1B;  // negative int (absolute value follows)
inline constexpr std::uint8_t arg_string = 0x2B;  // string (length byte, then the chars)

// The checksum over `n` bytes starting at the type byte: big-endian pairs
// summed into 16 bits (overflow dropped), an odd last byte XORed in.
constexpr std::uint16_t checksum(const std::uint8_t* p, std::size_t n) {
  std::uint16_t sum = 0;
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    sum = static_cast<std::uint16_t>(sum + ((p[i] << 8) | p[i + 1]));
  }
  if (i < n) sum = static_cast<std::uint16_t>(sum ^ p[i]);
  return sum;
}

// A received packet: its type byte and the data after it (checksum
// stripped). `data` points into the owner's buffer and stays valid only
// until the owner is fed again.
struct packet_view {
  std::uint8_t type = 0;  // the type byte
  const std::uint8_t* data = nullptr;  // the data after the type byte
  std::size_t size = 0;  // 0 .. max_data
};

// One encoded packet, ready to write: header, count, type, data, checksum.
class frame {
 public:
  // Returns: the frame for `type` + `data[0..n)`; invalid_argument if
  // n > max_data (or data is null with n > 0).
  static core::result<frame> make(std::uint8_t type, const std::uint8_t* data, std::size_t n);

  // The bytes to write, size() of them.
  [[nodiscard]] const std::uint8_t* data() const { return bytes_.data(); }
  // Bytes on the wire.
  [[nodiscard]] std::size_t size() const { return size_; }
  // The type byte (0 for an empty frame).
  [[nodiscard]] std::uint8_t type() const { return size_ > 3 ? bytes_[3] : 0; }
  // The packet as a receiver would see it (points into this frame).
  [[nodiscard]] packet_view view() const {
    return {type(), bytes_.data() + 4, size_ >= 6 ? std::size_t{size_} - 6u : std::size_t{0}};
  }

 private:
  std::array<std::uint8_t, max_wire> bytes_{};
  std::uint8_t size_ = 0;
};

// Little-endian field helpers for packet data.
constexpr std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
// Signed 16-bit little-endian field at p.
constexpr std::int16_t get_s16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(get_u16(p));
}

}  // namespace rprime::psos
