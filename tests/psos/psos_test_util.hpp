// Helpers shared by the PSOS tests: decode what a client wrote, build robot
// replies.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fakes/fake_hal.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"

namespace rprime::psos::test {

struct sent_packet {
  std::uint8_t type = 0;
  std::vector<std::uint8_t> data;
  [[nodiscard]] bool has_int() const { return data.size() >= 3 && (data[0] == 0x3B || data[0] == 0x1B); }
  [[nodiscard]] int int_arg() const {
    const int mag = data[1] | (data[2] << 8);
    return data[0] == 0x1B ? -mag : mag;
  }
};

// Every well-formed packet in `bytes`, in order.
inline std::vector<sent_packet> packets_in(const std::vector<std::uint8_t>& bytes, parser_stats* stats = nullptr) {
  parser p;
  std::vector<sent_packet> out;
  for (const auto b : bytes) {
    for (bool got = p.feed(b); got; got = p.next()) {
      const auto v = p.packet();
      out.push_back({v.type, std::vector<std::uint8_t>(v.data, v.data + v.size)});
    }
  }
  if (stats != nullptr) *stats = p.stats();
  return out;
}

// The base of a PSOS test fixture: the side under test (client or server)
// talks over `wire` on `clock`; take() reads back what it wrote.
struct wire_rig {
  explicit wire_rig(hal::millis start_ms) : clock{start_ms} {}

  fakes::manual_clock clock;
  fakes::fake_byte_stream wire;

  // The packets written to the wire since the last call.
  std::vector<sent_packet> take() {
    auto p = packets_in(wire.sent);
    wire.sent.clear();
    return p;
  }
};

inline std::vector<std::uint8_t> bytes_of(const frame& f) { return {f.data(), f.data() + f.size()}; }

inline std::vector<std::uint8_t> packet_bytes(std::uint8_t type, const std::vector<std::uint8_t>& data) {
  // cppcheck-suppress returnDanglingLifetime ; bytes_of copies the temporary's bytes before it dies
  return bytes_of(frame::make(type, data.data(), data.size()).value());
}

// A SYNC2 reply: type 2 + name\0class\0subclass\0.
inline std::vector<std::uint8_t> sync2_reply(const std::string& name, const std::string& cls, const std::string& sub) {
  std::vector<std::uint8_t> d;
  for (const auto* s : {&name, &cls, &sub}) {
    d.insert(d.end(), s->begin(), s->end());
    d.push_back(0);
  }
  return packet_bytes(2, d);
}

// A SIP with the given readings (disc, raw range) and stall word.
inline std::vector<std::uint8_t> sip_bytes(std::vector<std::pair<std::uint8_t, std::uint16_t>> readings = {},
                                           std::uint16_t stall = 0, std::uint8_t type = sip_stopped) {
  sip_raw s;
  s.type = type;
  s.battery_dv = 120;
  s.stall = stall;
  s.reading_count = static_cast<std::uint8_t>(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) s.readings[i] = {readings[i].first, readings[i].second};
  // cppcheck-suppress returnDanglingLifetime ; bytes_of copies the temporary's bytes before it dies
  return bytes_of(encode_sip(s).value());
}

// A P2OS-layout SIP: the Flags word (bit 0 motors enabled) in bytes 15-16
// and `trailer` bytes after Digout, heading/position as given.
inline std::vector<std::uint8_t> p2os_sip_bytes(std::vector<std::pair<std::uint8_t, std::uint16_t>> readings = {},
                                                bool motors_on = true, std::uint16_t x = 0,
                                                std::uint8_t trailer = 7) {
  sip_raw s;
  s.type = sip_stopped;
  s.battery_dv = 130;
  s.x = x;
  s.ptu = motors_on ? 1 : 0;
  s.reading_count = static_cast<std::uint8_t>(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) s.readings[i] = {readings[i].first, readings[i].second};
  s.trailer_len = trailer;
  // cppcheck-suppress returnDanglingLifetime ; bytes_of copies the temporary's bytes before it dies
  return bytes_of(encode_sip(s).value());
}

}  // namespace rprime::psos::test
