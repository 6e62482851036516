// PSOS client command numbers and their encoders (psos-protocol.md §1, §3).
// Integer arguments go out as 0x3B (positive) or 0x1B (negative) followed by
// the absolute value, little-endian; strings as 0x2B, a length byte and the
// characters. Freestanding, allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/psos/packet.hpp"

namespace rprime::psos {

// Command numbers (§3). Values are the wire bytes.
enum class command : std::uint8_t {
  pulse = 0,  // = SYNC0
  open = 1,   // = SYNC1
  close = 2,  // = SYNC2
  polling = 3,
  enable = 4,  // P2OS only; a PSOS robot ignores it
  seta = 5,
  setv = 6,
  seto = 7,
  move = 8,
  rotate = 9,
  setrv = 10,
  vel = 11,
  head = 12,
  dhead = 13,
  say = 15,
  config = 18,
  encoder = 19,
  rvel = 21,
  setra = 23,
  sonar = 28,
  stop = 29,
  digout = 30,
  vel2 = 32,
  gripper = 33,
  ptupos = 41,
  tty2 = 42,
  e_stop = 55,
  battery_info = 62,  // also ENDSIM/OLDSIM_EXIT in ARIA: servers must not exit
  step = 64,
};
// The handshake's SYNC0, SYNC1, SYNC2 share the numbers of PULSE, OPEN, CLOSE.
inline constexpr command sync0 = command::pulse;
inline constexpr command sync1 = command::open;  // SYNC1 (the number of OPEN)
inline constexpr command sync2 = command::close;  // SYNC2 (the number of CLOSE)

// Largest magnitude an int argument carries (16-bit absolute value).
inline constexpr std::int32_t max_int_arg = 0xFFFF;
// Longest string argument: the count byte limits it (type, arg type,
// length byte, chars, 2 checksum bytes <= max_count).
inline constexpr std::size_t max_string_arg = max_count - 5;

// A command with no argument, e.g. `FA FB 03 00 00 00` for PULSE.
frame encode(command c);
// A command with an int argument. Returns: the frame; out_of_range if
// |value| > max_int_arg.
core::result<frame> encode_int(command c, std::int32_t value);
// A command with a string argument of `n` bytes (no NUL is appended).
// Returns: the frame; invalid_argument if n > max_string_arg or s is null
// with n > 0.
core::result<frame> encode_string(command c, const std::uint8_t* s, std::size_t n);

// Bytes on the wire of a command with an int argument: header (2), count,
// type, argument type, value (2, little-endian), checksum (2).
inline constexpr std::size_t int_frame_size = 9;

// The wire bytes of encode_int(c, value), computed at compile time: for
// frames prebuilt where nothing may be computed, such as a panic handler's
// VEL 0 / RVEL 0. pre: |value| <= max_int_arg.
constexpr std::array<std::uint8_t, int_frame_size> int_frame_bytes(command c, std::int32_t value) {
  const auto mag = static_cast<std::uint32_t>(value < 0 ? -value : value);
  std::array<std::uint8_t, int_frame_size> f{header0,
                                             header1,
                                             static_cast<std::uint8_t>(int_frame_size - 3),
                                             static_cast<std::uint8_t>(c),
                                             value < 0 ? arg_int_neg : arg_int_pos,
                                             static_cast<std::uint8_t>(mag & 0xFFu),
                                             static_cast<std::uint8_t>(mag >> 8),
                                             0,
                                             0};
  const std::uint16_t sum = checksum(f.data() + 3, int_frame_size - 5);
  f[7] = static_cast<std::uint8_t>(sum >> 8);
  f[8] = static_cast<std::uint8_t>(sum & 0xFFu);
  return f;
}

// Named encoders. Units are the robot's command units (Pioneer 1:
// mm, mm/s, degrees, deg/s); nothing is clamped here.
inline frame pulse() { return encode(command::pulse); }
// OPEN: start the robot's servers.
inline frame open() { return encode(command::open); }
// CLOSE: stop the robot's servers.
inline frame close() { return encode(command::close); }
// SETO: reset the robot's odometry origin.
inline frame seto() { return encode(command::seto); }
// VEL: translational velocity, mm/s.
inline frame vel(std::int16_t mm_s) { return encode_int(command::vel, mm_s).value(); }
// RVEL: rotational velocity, deg/s (positive counter-clockwise).
inline frame rvel(std::int16_t deg_s) { return encode_int(command::rvel, deg_s).value(); }
// HEAD: turn to an absolute heading, degrees.
inline frame head(std::int16_t deg) { return encode_int(command::head, deg).value(); }
// DHEAD: turn by a relative heading, degrees.
inline frame dhead(std::int16_t deg) { return encode_int(command::dhead, deg).value(); }
// SETV: maximum translational velocity, mm/s.
inline frame setv(std::int16_t mm_s) { return encode_int(command::setv, mm_s).value(); }
// SETRV: maximum rotational velocity, deg/s.
inline frame setrv(std::int16_t deg_s) { return encode_int(command::setrv, deg_s).value(); }
// VEL2: left and right wheel speeds in Vel2Divisor units (Pioneer 1:
// 4 mm/s), each a signed byte, packed as the 16-bit two's-complement word
// (left << 8) | right and sent through the int rule (so 0x1B when left < 0).
// A server rebuilds the word and splits it into two signed bytes.
// UNCONFIRMED: that PSOS on a Pioneer 1 executes VEL2 (only CARMEN uses it
// there, §3).
inline frame vel2(std::int8_t left, std::int8_t right) {
  const auto word = static_cast<std::int16_t>((static_cast<std::uint8_t>(left) << 8) | static_cast<std::uint8_t>(right));
  return encode_int(command::vel2, word).value();
}
// POLLING: the sonar firing order as disc numbers; n == 0 turns sonar off.
// UNCONFIRMED: whether PSOS numbers the discs from 0 or from 1 (§3).
inline core::result<frame> polling(const std::uint8_t* order, std::size_t n) {
  return encode_string(command::polling, order, n);
}
// SAY: up to 20 (duration x 20 ms, tone half-cycle) byte pairs.
// Returns: invalid_argument if n is odd or more than 40 bytes.
core::result<frame> say(const std::uint8_t* pairs, std::size_t n);

// Decodes a command's int argument from the data of a received packet (the
// server side). Returns: the signed value; truncated if fewer than 3 bytes;
// invalid_argument if the first byte is not 0x3B or 0x1B.
core::result<std::int32_t> decode_int_arg(const packet_view& p);
// Decodes a string argument: `out` is set to the chars, `n` to the length
// byte. Returns: ok; truncated if the length byte claims more than is there;
// invalid_argument if the type byte is not 0x2B.
core::status decode_string_arg(const packet_view& p, const std::uint8_t*& out, std::size_t& n);

}  // namespace rprime::psos
