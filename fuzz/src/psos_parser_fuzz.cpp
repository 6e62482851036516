// Fuzz target: the PSOS stream parser, the SIP decoder and the command
// argument decoders (hal/psos), fed raw bytes as a serial line delivers
// them. Checks beyond "no crash": every packet the parser completes has a
// good checksum and re-encodes to itself; the parser's totals add up; a
// decoded SIP has the length its reading count implies (exactly in the
// PSOS layout, at least in the P2OS layout, which only profiles with it
// accept), discs below the profile's count, 15-bit positions, and
// encode_sip() of its raw fields gives back the same data.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_util.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;

void check_sip(const psos::packet_view& p, const psos::robot_profile& prof) {
  psos::sip s;
  psos::sip_errors errors;
  const core::status st = psos::decode_sip(p, prof, s, &errors);
  check((st == core::status::ok) == (errors.total() == 0), "decode_sip: status and error counts disagree");
  check(errors.total() <= 1, "decode_sip: one SIP counted as more than one error");
  if (st != core::status::ok) return;
  check(psos::is_sip_type(p.type), "decode_sip accepted a non-SIP type");
  const std::size_t fixed_part = 24u + 3u * s.reading_count;  // the same in both layouts
  if (s.layout == psos::layout_psos) {
    check(p.size == fixed_part, "decode_sip: a PSOS-layout SIP whose length does not match the reading count");
  } else {
    check(s.layout == psos::layout_p2os, "decode_sip: neither layout");
    check((prof.layouts & psos::layout_p2os) != 0, "decode_sip: P2OS layout for a profile without it");
    check(p.size >= fixed_part, "decode_sip: a P2OS-layout SIP shorter than its reading count implies");
  }
  if (p.size > fixed_part) check((prof.layouts & psos::layout_p2os) != 0, "decode_sip: extra bytes on a PSOS-only profile");
  check(s.reading_count <= psos::max_sip_readings, "decode_sip: too many readings");
  check(s.x_raw <= 0x7FFF && s.y_raw <= 0x7FFF, "decode_sip: positions not masked to 15 bits");
  for (std::uint8_t i = 0; i < s.reading_count; ++i) {
    check(s.readings[i].disc < prof.sonar_count, "decode_sip: disc beyond the profile's count");
  }
  // The server-side encoder is the inverse on the raw fields.
  const std::uint8_t* d = p.data;
  psos::sip_raw raw;
  raw.type = s.type;
  raw.x = s.x_raw;
  raw.y = s.y_raw;
  raw.th = s.th_raw;
  raw.left = psos::get_s16(d + 6);
  raw.right = psos::get_s16(d + 8);
  raw.battery_dv = s.battery_dv;
  raw.stall = psos::get_u16(d + 11);
  raw.control = s.control;
  raw.ptu = s.ptu;
  raw.say = s.say;
  raw.reading_count = s.reading_count;
  for (std::uint8_t i = 0; i < s.reading_count; ++i) raw.readings[i] = {s.readings[i].disc, s.readings[i].raw};
  raw.timer = s.timer;
  raw.analog = s.analog;
  raw.digin = s.digin;
  raw.digout = s.digout;
  // The P2OS fields after Digout go back as the trailer when they fit it;
  // a longer tail (ignored by the decoder) is left out, and only the part
  // up to Digout is compared.
  const std::size_t tail = p.size - fixed_part;
  const bool whole = tail <= sizeof raw.trailer;
  if (whole) {
    raw.trailer_len = static_cast<std::uint8_t>(tail);
    std::memcpy(raw.trailer, d + fixed_part, tail);
  }
  const std::size_t compared = whole ? p.size : fixed_part;
  const core::result<psos::frame> f = psos::encode_sip(raw);
  check(f.ok(), "encode_sip refused a decoded SIP");
  const psos::packet_view back = f.value().view();
  check(back.type == p.type && back.size == compared, "encode_sip: type or size differs");
  std::uint8_t want[psos::max_data]{};  // zeros past p.size (never compared)
  std::memcpy(want, d, p.size);
  want[1] &= 0x7F;  // positions go out masked to 15 bits
  want[3] &= 0x7F;
  check(std::memcmp(back.data, want, compared) == 0, "encode_sip(decode_sip(p)) differs from p");
}

void check_packet(const psos::packet_view& p) {
  check(p.size <= psos::max_data, "packet larger than max_data");
  check(p.data != nullptr, "packet without data pointer");
  // A packet with a good checksum is exactly what frame::make builds.
  const core::result<psos::frame> f = psos::frame::make(p.type, p.data, p.size);
  check(f.ok(), "frame::make refused a parsed packet");
  psos::parser again;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.value().size(); ++i) {
    if (again.feed(f.value().data()[i])) ++n;
    while (again.next()) ++n;
  }
  check(n == 1 && again.stats().rejected() == 0 && again.stats().junk_bytes == 0,
        "a re-encoded packet does not parse as exactly one packet");
  check(again.packet().type == p.type && again.packet().size == p.size &&
            std::memcmp(again.packet().data, p.data, p.size) == 0,
        "a re-encoded packet parses differently");

  for (const psos::robot_profile& prof : psos::profiles) check_sip(p, prof);

  const core::result<std::int32_t> i = psos::decode_int_arg(p);
  if (i.ok()) check(i.value() >= -psos::max_int_arg && i.value() <= psos::max_int_arg, "int argument out of range");
  const std::uint8_t* s = nullptr;
  std::size_t n_s = 0;
  if (psos::decode_string_arg(p, s, n_s) == core::status::ok) {
    check(s != nullptr && s >= p.data && s + n_s <= p.data + p.size, "string argument outside the packet");
  }
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  psos::parser p;
  std::uint32_t packets = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (p.feed(data[i])) {
      ++packets;
      check_packet(p.packet());
    }
    while (p.next()) {
      ++packets;
      check_packet(p.packet());
    }
  }
  const psos::parser_stats& st = p.stats();
  check(st.bytes == size, "parser: byte count differs from the bytes fed");
  check(st.packets == packets, "parser: packet count differs from the packets returned");
  check(st.junk_bytes <= st.bytes, "parser: more junk than bytes");
  // Every good packet consumed at least 6 bytes of the input.
  check(std::size_t{packets} * 6 <= size, "parser: more packets than the bytes allow");
  return 0;
}
