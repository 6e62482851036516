#include "rprime/psos/packet.hpp"

#include "rprime/psos/commands.hpp"

namespace rprime::psos {

core::result<frame> frame::make(std::uint8_t type, const std::uint8_t* data, std::size_t n) {
  if (n > max_data || (data == nullptr && n > 0)) return core::status::invalid_argument;
  frame f;
  f.bytes_[0] = header0;
  f.bytes_[1] = header1;
  f.bytes_[2] = static_cast<std::uint8_t>(n + 3);
  f.bytes_[3] = type;
  for (std::size_t i = 0; i < n; ++i) f.bytes_[4 + i] = data[i];
  const std::uint16_t sum = checksum(f.bytes_.data() + 3, n + 1);
  f.bytes_[4 + n] = static_cast<std::uint8_t>(sum >> 8);
  f.bytes_[5 + n] = static_cast<std::uint8_t>(sum & 0xFF);
  f.size_ = static_cast<std::uint8_t>(n + 6);
  return f;
}

frame encode(command c) { return frame::make(static_cast<std::uint8_t>(c), nullptr, 0).value(); }

core::result<frame> encode_int(command c, std::int32_t value) {
  if (value > max_int_arg || value < -max_int_arg) return core::status::out_of_range;
  const std::uint32_t mag = static_cast<std::uint32_t>(value < 0 ? -value : value);
  const std::uint8_t arg[3] = {value < 0 ? arg_int_neg : arg_int_pos,
                               static_cast<std::uint8_t>(mag & 0xFF),
                               static_cast<std::uint8_t>(mag >> 8)};
  return frame::make(static_cast<std::uint8_t>(c), arg, sizeof arg);
}

core::result<frame> encode_string(command c, const std::uint8_t* s, std::size_t n) {
  if (n > max_string_arg || (s == nullptr && n > 0)) return core::status::invalid_argument;
  std::uint8_t arg[2 + max_string_arg];
  arg[0] = arg_string;
  arg[1] = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) arg[2 + i] = s[i];
  return frame::make(static_cast<std::uint8_t>(c), arg, n + 2);
}

core::result<frame> say(const std::uint8_t* pairs, std::size_t n) {
  if (n % 2 != 0 || n > 40) return core::status::invalid_argument;
  return encode_string(command::say, pairs, n);
}

core::result<std::int32_t> decode_int_arg(const packet_view& p) {
  if (p.size < 3) return core::status::truncated;
  const std::int32_t mag = get_u16(p.data + 1);
  if (p.data[0] == arg_int_pos) return mag;
  if (p.data[0] == arg_int_neg) return -mag;
  return core::status::invalid_argument;
}

core::status decode_string_arg(const packet_view& p, const std::uint8_t*& out, std::size_t& n) {
  if (p.size < 2) return core::status::truncated;
  if (p.data[0] != arg_string) return core::status::invalid_argument;
  n = p.data[1];
  if (n + 2 > p.size) return core::status::truncated;
  out = p.data + 2;
  return core::status::ok;
}

}  // namespace rprime::psos
