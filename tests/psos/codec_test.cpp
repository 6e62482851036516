// Codec vectors: every worked byte example in psos-protocol.md §1 and §4.
#include <catch2/catch.hpp>

#include <array>

#include "psos_test_util.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/sip.hpp"

using namespace rprime;
using namespace rprime::psos;
using bytes = std::vector<std::uint8_t>;

TEST_CASE("the doc's command examples encode byte for byte", "[psos][codec]") {
  CHECK(test::bytes_of(encode(sync0)) == bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00});
  CHECK(test::bytes_of(pulse()) == bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00});
  CHECK(test::bytes_of(open()) == bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01});
  CHECK(test::bytes_of(close()) == bytes{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02});
  CHECK(test::bytes_of(encode_int(command::open, 1).value()) == bytes{0xFA, 0xFB, 0x06, 0x01, 0x3B, 0x01, 0x00, 0x02, 0x3B});
  CHECK(test::bytes_of(vel(300)) == bytes{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x2C, 0x01, 0x37, 0x3C});
  CHECK(test::bytes_of(vel(-300)) == bytes{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0x2C, 0x01, 0x37, 0x1C});
  CHECK(test::bytes_of(polling(nullptr, 0).value()) == bytes{0xFA, 0xFB, 0x05, 0x03, 0x2B, 0x00, 0x03, 0x2B});
}

TEST_CASE("checksum sums big-endian pairs and XORs an odd last byte", "[psos][codec]") {
  const std::uint8_t even[] = {0x0B, 0x3B, 0x2C, 0x01};
  CHECK(checksum(even, 4) == 0x373C);
  const std::uint8_t odd[] = {0x03, 0x2B, 0x00};
  CHECK(checksum(odd, 3) == 0x032B);
  const std::uint8_t wrap[] = {0xFF, 0xFF, 0x00, 0x02};  // overflow dropped
  CHECK(checksum(wrap, 4) == 0x0001);
  const std::uint8_t one[] = {0x5A};
  CHECK(checksum(one, 1) == 0x005A);
}

TEST_CASE("int arguments are sign byte plus absolute value, range checked", "[psos][codec]") {
  CHECK(test::bytes_of(rvel(-100)) == test::packet_bytes(21, {0x1B, 100, 0}));
  CHECK(test::bytes_of(head(-45)) == test::packet_bytes(12, {0x1B, 45, 0}));
  CHECK(test::bytes_of(setv(400)) == test::packet_bytes(6, {0x3B, 0x90, 0x01}));
  CHECK(test::bytes_of(setrv(100)) == test::packet_bytes(10, {0x3B, 100, 0}));
  CHECK(test::bytes_of(dhead(90)) == test::packet_bytes(13, {0x3B, 90, 0}));
  CHECK(test::bytes_of(seto()) == test::packet_bytes(7, {}));
  CHECK(encode_int(command::vel, 65535).ok());
  CHECK(encode_int(command::vel, -65535).ok());
  CHECK(encode_int(command::vel, 65536).error() == core::status::out_of_range);
  CHECK(encode_int(command::vel, -65536).error() == core::status::out_of_range);
  CHECK(test::bytes_of(vel(-32768)) == test::packet_bytes(11, {0x1B, 0x00, 0x80}));
}

TEST_CASE("int_frame_bytes is encode_int at compile time", "[psos][codec]") {
  // The panic frames of the doc's example: VEL 0 is FA FB 06 0B 3B 00 00 0B 3B.
  static_assert(int_frame_bytes(command::vel, 0) ==
                std::array<std::uint8_t, int_frame_size>{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0x00, 0x00, 0x0B, 0x3B});
  for (const command c : {command::vel, command::rvel, command::head, command::setv, command::vel2}) {
    for (const std::int32_t v : std::array<std::int32_t, 10>{0, 1, -1, 255, 256, -300, 1000, -1000, max_int_arg, -max_int_arg}) {
      const core::result<frame> f = encode_int(c, v);
      REQUIRE(f.ok());
      const auto w = int_frame_bytes(c, v);
      CHECK(bytes(f.value().data(), f.value().data() + f.value().size()) == bytes(w.begin(), w.end()));
    }
  }
}

TEST_CASE("VEL2 packs the word (left << 8) | right through the int rule", "[psos][codec]") {
  // left 1, right -1: 0x01FF = 511.
  CHECK(test::bytes_of(vel2(1, -1)) == test::packet_bytes(32, {0x3B, 0xFF, 0x01}));
  // left 10, right 5: 0x0A05 positive.
  CHECK(test::bytes_of(vel2(10, 5)) == test::packet_bytes(32, {0x3B, 0x05, 0x0A}));
  // left -1, right 0: -256 -> 1B 00 01.
  CHECK(test::bytes_of(vel2(-1, 0)) == test::packet_bytes(32, {0x1B, 0x00, 0x01}));
}

TEST_CASE("string arguments: 0x2B, length, chars, SAY checks pairs", "[psos][codec]") {
  const std::uint8_t order[] = {1, 2, 3};
  CHECK(test::bytes_of(polling(order, 3).value()) == test::packet_bytes(3, {0x2B, 3, 1, 2, 3}));
  const std::uint8_t tune[] = {10, 50, 20, 40};
  CHECK(test::bytes_of(say(tune, 4).value()) == test::packet_bytes(15, {0x2B, 4, 10, 50, 20, 40}));
  CHECK(say(tune, 3).error() == core::status::invalid_argument);
  std::uint8_t big[200]{};
  CHECK(encode_string(command::tty2, big, max_string_arg).ok());
  CHECK(encode_string(command::tty2, big, max_string_arg + 1).error() == core::status::invalid_argument);
  CHECK(encode_string(command::tty2, nullptr, 1).error() == core::status::invalid_argument);
  CHECK(frame::make(0x20, big, max_data + 1).error() == core::status::invalid_argument);
  CHECK(frame::make(0x20, big, max_data).value().size() == max_wire);
}

TEST_CASE("server-side argument decoding round-trips the encoders", "[psos][codec]") {
  for (const int v : {0, 1, -1, 300, -300, 65535, -65535}) {
    const frame f = encode_int(command::vel, v).value();
    CHECK(decode_int_arg(f.view()).value() == v);
  }
  const frame p = polling(nullptr, 0).value();
  const std::uint8_t* s = nullptr;
  std::size_t n = 99;
  CHECK(decode_string_arg(p.view(), s, n) == core::status::ok);
  CHECK(n == 0);
  CHECK(decode_int_arg(pulse().view()).error() == core::status::truncated);
  const std::uint8_t one[] = {'x'};
  CHECK(decode_int_arg(polling(one, 1).value().view()).error() == core::status::invalid_argument);
  const std::uint8_t lying[] = {0x2B, 5, 'a'};
  CHECK(decode_string_arg(packet_view{3, lying, 3}, s, n) == core::status::truncated);
}

TEST_CASE("the doc's SIP example decodes with Pioneer 1 factors", "[psos][sip]") {
  const bytes wire{0xFA, 0xFB, 0x21, 0x32, 0xE8, 0x03, 0xC8, 0x00, 0x00, 0x01, 0x28, 0x00, 0xD8, 0xFF, 0x78,
                   0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x03, 0x88, 0x13, 0x04, 0xD0, 0x07, 0x00,
                   0x00, 0x00, 0xFF, 0x00, 0x1F, 0xBD};
  parser p;
  int packets = 0;
  for (auto b : wire) packets += p.feed(b) ? 1 : 0;
  REQUIRE(packets == 1);
  sip s;
  REQUIRE(decode_sip(p.packet(), pioneer1, s) == core::status::ok);
  CHECK(s.type == 0x32);
  CHECK_FALSE(s.moving());
  CHECK(s.x_raw == 1000);
  CHECK(s.y_raw == 200);
  CHECK(s.x_mm == 51);     // 1000 x 0.05066 = 50.66
  CHECK(s.y_mm == 10);     // 10.13
  CHECK(s.th_raw == 256);
  CHECK(s.th_mrad == 1571);  // a quarter turn
  CHECK(s.left_mm_s == 101);  // 40 x 2.5332
  CHECK(s.right_mm_s == -101);
  CHECK(s.battery_dv == 120);
  CHECK_FALSE(s.stall_left);
  CHECK_FALSE(s.stall_right);
  CHECK(s.control == 256);
  CHECK(s.reading_count == 2);
  CHECK(s.readings[0].disc == 3);
  CHECK(s.readings[0].raw == 5000);
  CHECK(s.readings[0].range_mm == 867);  // 5000 x 0.1734
  CHECK(s.readings[1].disc == 4);
  CHECK(s.readings[1].range_mm == 347);
  CHECK(s.digin == 0xFF);
  CHECK(s.digout == 0);

  // And the encoder produces exactly those bytes back.
  sip_raw r;
  r.x = 1000;
  r.y = 200;
  r.th = 256;
  r.left = 40;
  r.right = -40;
  r.battery_dv = 120;
  r.control = 256;
  r.reading_count = 2;
  r.readings[0] = {3, 5000};
  r.readings[1] = {4, 2000};
  r.digin = 0xFF;
  CHECK(test::bytes_of(encode_sip(r).value()) == wire);
}

TEST_CASE("SIP stall bits, 15-bit positions, negative heading, AT profile", "[psos][sip]") {
  sip_raw r;
  r.type = sip_moving;
  r.x = 0xFFFF;  // the encoder masks to 15 bits
  r.th = -256;
  r.stall = 0x0101;
  const frame f = encode_sip(r).value();
  sip s;
  REQUIRE(decode_sip(f.view(), pioneer1, s) == core::status::ok);
  CHECK(s.moving());
  CHECK(s.x_raw == 0x7FFF);
  CHECK(s.x_mm == 1660);  // 32767 x 0.05066 = 1659.97
  CHECK(s.th_mrad == -1571);
  CHECK(s.stall_left);
  CHECK(s.stall_right);
  CHECK(s.bumpers == 0);
  REQUIRE(decode_sip(f.view(), pioneer_at, s) == core::status::ok);
  CHECK(s.x_mm == 2294);  // 32767 x 0.07
  r.stall = 0x0602;  // bumper bits, no stall
  REQUIRE(decode_sip(encode_sip(r).value().view(), pioneer1, s) == core::status::ok);
  CHECK_FALSE(s.stall_left);
  CHECK_FALSE(s.stall_right);
  CHECK(s.bumpers == 0x0602);
}

TEST_CASE("a rejected SIP leaves the decoded SIP as it was", "[psos][sip]") {
  // The client decodes straight into its latest SIP: a bad one must not touch it.
  sip_raw good;
  good.x = 1000;
  good.th = 90;
  good.reading_count = 2;
  good.readings[0] = {1, 40};
  good.readings[1] = {3, 50};
  sip s;
  REQUIRE(decode_sip(encode_sip(good).value().view(), pioneer1, s) == core::status::ok);
  const sip before = s;
  sip_raw bad = good;
  bad.x = 2000;
  bad.th = -90;
  bad.readings[0] = {2, 60};
  bad.readings[1] = {7, 70};  // a Pioneer 1 has discs 0..6
  sip_errors e;
  REQUIRE(decode_sip(encode_sip(bad).value().view(), pioneer1, s, &e) == core::status::out_of_range);
  CHECK(e.bad_disc == 1);
  CHECK(e.last_disc == 7);
  CHECK(s.x_raw == before.x_raw);
  CHECK(s.th_raw == before.th_raw);
  CHECK(s.reading_count == before.reading_count);
  CHECK(s.readings[0].disc == 1);
  CHECK(s.readings[0].raw == 40);
  CHECK(s.readings[1].disc == 3);
}

TEST_CASE("profiles are selected by SYNC2 subclass, case-insensitively", "[psos][sip]") {
  for (const char* name : {"psos1m", "PSOS1M", "pion1m", "pion1x", "psos1x", "psos43m"}) {
    CHECK(find_profile(name) == &profiles[0]);
  }
  CHECK(find_profile("pionat") == &profiles[1]);
  CHECK(find_profile("P3DX") == &p3dx);
  CHECK(find_profile("p3dx-sh") == nullptr);
  CHECK(find_profile("psos1") == nullptr);
  CHECK(find_profile(nullptr) == nullptr);
  CHECK(profiles[0].sonar_count == 7);
  CHECK(profiles[1].max_vel_mm_s == 500);
}
