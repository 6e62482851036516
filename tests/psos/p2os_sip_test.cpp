// P2OS-family SIPs (P2OS, AROS, ARCOS, MobileSim/AMRISim) replayed through
// decode_sip, the bytes laid out field by field from psos-protocol.md §4
// (the same first 19 bytes and readings as PSOS; bytes 15-16 the Flags
// word; fields after Digout ignored), and each model's factors from its
// ARIA parameter file (docs/PSOS.md, "Robot profiles").
#include <catch2/catch.hpp>

#include <cstdint>
#include <utility>
#include <vector>

#include "rprime/psos/packet.hpp"
#include "rprime/psos/sip.hpp"

using namespace rprime;
using namespace rprime::psos;
using bytes = std::vector<std::uint8_t>;

namespace {

// One SIP's fields in wire order; data() lays them out little-endian.
struct p2os_fields {
  std::uint16_t x = 0, y = 0;
  std::int16_t th = 0, left = 0, right = 0;
  std::uint8_t battery = 130;
  std::uint16_t stall = 0;
  std::int16_t control = 0;
  std::uint16_t flags = 0;  // bit 0: motors enabled
  std::uint8_t compass = 0;
  std::vector<std::pair<std::uint8_t, std::uint16_t>> readings;
  std::uint16_t grip = 0;
  std::uint8_t anport = 0, analog = 0, digin = 0, digout = 0;
  bytes trailer;  // e.g. battery x10, charge state, rotational velocity, fault flags

  [[nodiscard]] bytes data() const {
    bytes d;
    auto u8 = [&](unsigned v) { d.push_back(static_cast<std::uint8_t>(v & 0xFF)); };
    auto u16 = [&](unsigned v) {
      u8(v);
      u8(v >> 8);
    };
    u16(x);
    u16(y);
    u16(static_cast<std::uint16_t>(th));
    u16(static_cast<std::uint16_t>(left));
    u16(static_cast<std::uint16_t>(right));
    u8(battery);
    u16(stall);
    u16(static_cast<std::uint16_t>(control));
    u16(flags);
    u8(compass);
    u8(static_cast<unsigned>(readings.size()));
    for (const auto& [disc, raw] : readings) {
      u8(disc);
      u16(raw);
    }
    u16(grip);
    u8(analog);
    u8(digin);
    u8(digout);
    d.insert(d.end(), trailer.begin(), trailer.end());
    return d;
  }
};

// The 11 bytes AMRISim sends after Digout (battery x10 = 13.0 V first).
const bytes amrisim_trailer{0x14, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};

core::status decode(const bytes& d, const robot_profile& prof, sip& s, sip_errors* e = nullptr,
              std::uint8_t type = sip_moving) {
  return decode_sip(packet_view{type, d.data(), d.size()}, prof, s, e);
}

}  // namespace

TEST_CASE("P2OS layout: AMRISim's pion1x (Pioneer 1 factors, 35 + 3n bytes)", "[psos][sip][p2os]") {
  p2os_fields f;
  f.x = 1000;
  f.th = 256;  // a quarter turn in 1024 units
  f.left = 40;
  f.right = -40;
  f.flags = 0x0001;
  f.readings = {{3, 5000}, {6, 2000}};
  f.trailer = amrisim_trailer;
  const bytes d = f.data();
  REQUIRE(d.size() == 35u + 3u * 2u);
  const robot_profile* prof = find_profile("pion1x");
  REQUIRE(prof == &pioneer1);
  sip s;
  sip_errors e;
  REQUIRE(decode(d, *prof, s, &e) == core::status::ok);
  CHECK(e.total() == 0);
  CHECK(s.layout == layout_p2os);
  CHECK(s.trailer == 11);
  CHECK(s.motors_enabled());
  CHECK(s.x_mm == 51);         // 1000 x 0.05066
  CHECK(s.th_mrad == 1571);    // 256 x 0.0061359 rad
  CHECK(s.left_mm_s == 101);   // 40 x 2.5332
  CHECK(s.right_mm_s == -101);
  REQUIRE(s.reading_count == 2);
  CHECK(s.readings[0].disc == 3);
  CHECK(s.readings[0].range_mm == 867);  // 5000 x 0.1734
  CHECK(s.readings[1].range_mm == 347);
  f.flags = 0;  // motors off (no ENABLE yet, or the motor button)
  REQUIRE(decode(f.data(), *prof, s) == core::status::ok);
  CHECK_FALSE(s.motors_enabled());
}

TEST_CASE("P2OS layout: a p3dx with 16 sonars in millimetres, 4096 heading units", "[psos][sip][p2os]") {
  p2os_fields f;
  f.x = 2000;
  f.y = 0x7FFF;
  f.th = 1024;  // a quarter turn in 4096 units
  f.left = 250;
  f.right = 250;
  f.flags = 0x0001;
  for (std::uint8_t i = 0; i < 16; ++i) f.readings.emplace_back(i, static_cast<std::uint16_t>(1000 + 100 * i));
  f.trailer = bytes(7, 0);
  const bytes d = f.data();
  sip s;
  REQUIRE(decode(d, p3dx, s) == core::status::ok);
  CHECK(s.layout == layout_p2os);
  CHECK(s.x_mm == 970);         // 2000 x 0.485
  CHECK(s.y_mm == 15892);       // 32767 x 0.485
  CHECK(s.th_mrad == 1571);     // 1024 x 2 pi / 4096
  CHECK(s.v_mm_s() == 250);     // VelConv 1
  REQUIRE(s.reading_count == 16);
  CHECK(s.readings[15].disc == 15);
  CHECK(s.readings[15].range_mm == 2500);  // RangeConv 1: mm as sent
  CHECK(s.readings[0].range_mm == 1000);
  // The same SIP decoded as the Pioneer 1 it is not: discs 7..15 are refused.
  sip_errors e;
  CHECK(decode(d, pioneer1, s, &e) == core::status::out_of_range);
  CHECK(e.bad_disc == 1);
  CHECK(e.last_disc == 7);
  // A P2OS SIP that ends at Digout is still a P2OS SIP for a P2OS-only model.
  f.trailer.clear();
  f.flags = 0;
  REQUIRE(decode(f.data(), p3dx, s) == core::status::ok);
  CHECK(s.layout == layout_p2os);
  CHECK_FALSE(s.motors_enabled());
}

TEST_CASE("P2OS layout: an AmigoBot (8 sonars, VelConv 0.6154)", "[psos][sip][p2os]") {
  const robot_profile* amigo = find_profile("amigo");
  REQUIRE(amigo != nullptr);
  CHECK(amigo->sonar_count == 8);
  p2os_fields f;
  f.x = 1000;
  f.left = 100;
  f.right = 300;
  f.flags = 0x0001;
  f.readings = {{0, 400}, {5, 4335}, {7, 900}};
  f.trailer = amrisim_trailer;
  sip s;
  REQUIRE(decode(f.data(), *amigo, s) == core::status::ok);
  CHECK(s.x_mm == 508);         // 1000 x 0.5083
  CHECK(s.left_mm_s == 62);     // 100 x 0.6154
  CHECK(s.right_mm_s == 185);
  CHECK(s.readings[1].range_mm == 4335);
  f.readings.emplace_back(8, 100);  // no disc 8 on an AmigoBot
  sip_errors e;
  CHECK(decode(f.data(), *amigo, s, &e) == core::status::out_of_range);
  CHECK(e.last_disc == 8);
}

TEST_CASE("a SIP is refused only for what is wrong, the reason kept", "[psos][sip][p2os]") {
  p2os_fields f;
  for (std::uint8_t i = 0; i < 16; ++i) f.readings.emplace_back(i, 1000);
  bytes d = f.data();
  d.resize(24 + 3 * 10);  // the count says 16 readings, 10 are there
  sip s;
  sip_errors e;
  CHECK(decode(d, p3dx, s, &e) == core::status::truncated);
  CHECK(e.bad_length == 1);
  CHECK(e.last_length == 54);
  CHECK(e.last_expected == 72);
  // PSOS layout: exactly 24 + 3n, no motors flag (bytes 15-16 are the PTU pulse).
  p2os_fields p1;
  p1.readings = {{0, 1000}};
  p1.flags = 0;
  REQUIRE(decode(p1.data(), pioneer1, s) == core::status::ok);
  CHECK(s.layout == layout_psos);
  CHECK(s.motors_enabled());
  // Types outside 0x31..0x33 are not SIPs.
  CHECK(decode(p1.data(), pioneer1, s, &e, 0x20) == core::status::invalid_argument);
  CHECK(e.bad_type == 1);
}

TEST_CASE("every profile's encoder channels name discs it has, none empty", "[psos][sip]") {
  for (const robot_profile& p : profiles) {
    INFO(p.subclass);
    for (const std::uint16_t discs : p.signal_discs) {
      CHECK(discs != 0);
      CHECK((discs >> p.sonar_count) == 0);
    }
    CHECK(find_profile(p.subclass) == &p);
  }
  // The P3-DX's left/front/right: side discs 0 and 7, the front arc 1..6.
  CHECK(p3dx.signal_discs[0] == 0x01);
  CHECK(p3dx.signal_discs[6] == 0x80);
  std::uint16_t front = 0;
  for (int k = 1; k <= 5; ++k) front = static_cast<std::uint16_t>(front | p3dx.signal_discs[k]);
  CHECK(front == 0x7E);
}
