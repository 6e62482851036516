// Parser robustness: junk, splits, bad checksums, bad counts, truncated and
// mis-sized SIPs. Nothing crashes and every rejection is counted.
#include <catch2/catch.hpp>

#include <random>

#include "psos_test_util.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"

using namespace rprime;
using namespace rprime::psos;
using bytes = std::vector<std::uint8_t>;

namespace {

const bytes sample_sip = test::sip_bytes({{0, 1000}, {3, 5000}, {6, 20}}, 0x0100, sip_moving);

int feed_all(parser& p, const bytes& b) {
  int n = 0;
  for (auto x : b) {
    for (bool got = p.feed(x); got; got = p.next()) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("junk before the header is skipped and counted", "[psos][parser]") {
  parser p;
  bytes in{'W', 'M', 'S', '2', '\r', 0xFB, 0x00, 0xFA};  // a lone FA, then a real packet
  const bytes pk = test::bytes_of(pulse());
  in.insert(in.end(), pk.begin(), pk.end());
  CHECK(feed_all(p, in) == 1);
  CHECK(p.packet().type == 0);
  CHECK(p.stats().junk_bytes == 8);
  CHECK(p.stats().packets == 1);
  CHECK(p.stats().rejected() == 0);
  CHECK(p.stats().bytes == in.size());
}

TEST_CASE("FA FA FB still finds the header", "[psos][parser]") {
  parser p;
  bytes in{0xFA};
  const bytes pk = test::bytes_of(open());
  in.insert(in.end(), pk.begin(), pk.end());
  CHECK(feed_all(p, in) == 1);
  CHECK(p.packet().type == 1);
  CHECK(p.stats().junk_bytes == 1);
}

TEST_CASE("a packet split at every byte arrives once, intact", "[psos][parser]") {
  for (std::size_t cut = 0; cut <= sample_sip.size(); ++cut) {
    parser p;
    const bytes a(sample_sip.begin(), sample_sip.begin() + static_cast<std::ptrdiff_t>(cut));
    const bytes b(sample_sip.begin() + static_cast<std::ptrdiff_t>(cut), sample_sip.end());
    const int n = feed_all(p, a) + feed_all(p, b);
    REQUIRE(n == 1);
    sip s;
    REQUIRE(decode_sip(p.packet(), pioneer1, s) == core::status::ok);
    CHECK(s.reading_count == 3);
    CHECK(s.stall_right);
  }
}

TEST_CASE("every single-bit flip of a packet is rejected or counted, never accepted silently wrong", "[psos][parser]") {
  // A flip in the header or count changes framing; a flip anywhere else
  // must fail the checksum.
  for (std::size_t i = 3; i < sample_sip.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      bytes b = sample_sip;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1 << bit));
      parser p;
      CHECK(feed_all(p, b) == 0);
      CHECK(p.stats().bad_checksum == 1);
    }
  }
}

TEST_CASE("a bad checksum is counted and the next packet still parses", "[psos][parser]") {
  parser p;
  bytes b = test::bytes_of(vel(300));
  b.back() ^= 0x01;
  const bytes good = test::bytes_of(rvel(-20));
  b.insert(b.end(), good.begin(), good.end());
  CHECK(feed_all(p, b) == 1);
  CHECK(p.packet().type == 21);
  CHECK(p.stats().bad_checksum == 1);
  CHECK(p.stats().packets == 1);
}

TEST_CASE("a dropped or inserted byte costs one packet, not the next one too", "[psos][parser]") {
  const bytes next = test::bytes_of(vel(300));
  for (std::size_t drop = 4; drop < sample_sip.size(); ++drop) {  // a byte lost after the count
    bytes b = sample_sip;
    b.erase(b.begin() + static_cast<std::ptrdiff_t>(drop));
    b.insert(b.end(), next.begin(), next.end());
    parser p;
    std::vector<std::uint8_t> types;
    for (auto x : b) {
      for (bool got = p.feed(x); got; got = p.next()) types.push_back(p.packet().type);
    }
    CHECK(types == std::vector<std::uint8_t>{11});
    CHECK(p.stats().bad_checksum == 1);
  }
  // An inserted byte: that packet is rejected, its last byte is skipped as
  // junk, and the next packet parses.
  for (std::size_t at = 4; at < sample_sip.size(); ++at) {
    bytes b = sample_sip;
    b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), 0x42);
    b.insert(b.end(), next.begin(), next.end());
    parser p;
    int n = 0;
    for (auto x : b) {
      for (bool got = p.feed(x); got; got = p.next()) n += p.packet().type == 11 ? 1 : 0;
    }
    CHECK(n == 1);
    CHECK(p.stats().bad_checksum == 1);
  }
}

TEST_CASE("counts over 200 and under 3 are rejected and counted", "[psos][parser]") {
  parser p;
  bytes b{0xFA, 0xFB, 201, 0xFA, 0xFB, 255, 0xFA, 0xFB, 2, 0xFA, 0xFB, 0};
  const bytes good = test::bytes_of(pulse());
  b.insert(b.end(), good.begin(), good.end());
  CHECK(feed_all(p, b) == 1);
  CHECK(p.stats().count_too_large == 2);
  CHECK(p.stats().count_too_small == 2);
  CHECK(p.stats().rejected() == 4);

  parser q;  // exactly 200 is legal
  bytes data(197, 0x11);
  CHECK(feed_all(q, test::packet_bytes(0x20, data)) == 1);
  CHECK(q.packet().size == 197);
}

TEST_CASE("random junk never crashes and all bytes are accounted for", "[psos][parser]") {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  parser p;
  int packets = 0;
  for (int i = 0; i < 200000; ++i) {
    for (bool got = p.feed(static_cast<std::uint8_t>(byte(rng))); got; got = p.next()) ++packets;
  }
  const auto& s = p.stats();
  CHECK(s.bytes == 200000u);
  CHECK(static_cast<int>(s.packets) == packets);
  CHECK(s.junk_bytes > 190000u);  // almost everything is junk
  // Valid packets inserted into the junk are all found (junk here has no FA).
  parser q;
  int found = 0;
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < 37; ++i) {
      int b = byte(rng);
      if (b == 0xFA) b = 0;
      for (bool got = q.feed(static_cast<std::uint8_t>(b)); got; got = q.next()) ++found;
    }
    found += feed_all(q, sample_sip);
  }
  CHECK(found == 100);
  CHECK(q.stats().junk_bytes == 3700u);
}

TEST_CASE("truncated SIPs and wrong sonar counts are rejected and counted", "[psos][sip]") {
  sip s;
  sip_errors err;
  parser p;
  REQUIRE(feed_all(p, sample_sip) == 1);
  const packet_view good = p.packet();
  REQUIRE(decode_sip(good, pioneer1, s, &err) == core::status::ok);
  CHECK(err.total() == 0);

  // Every shorter length (a well-framed but short SIP) is rejected.
  for (std::size_t len = 0; len < good.size; ++len) {
    CHECK(decode_sip(packet_view{good.type, good.data, len}, pioneer1, s, &err) != core::status::ok);
  }
  CHECK(err.bad_length == good.size);

  // The count says 4 readings but 3 are there: truncated. Says 2: for a
  // model whose SIPs always end at Digout (PSOS only), mismatch; a Pioneer 1
  // may be served in the P2OS layout (MobileSim, AMRISim), whose fields
  // after Digout are ignored.
  bytes d(good.data, good.data + good.size);
  d[18] = 4;
  CHECK(decode_sip(packet_view{good.type, d.data(), d.size()}, pioneer1, s, &err) == core::status::truncated);
  d[18] = 2;
  robot_profile psos_only = pioneer1;
  psos_only.layouts = layout_psos;
  CHECK(decode_sip(packet_view{good.type, d.data(), d.size()}, psos_only, s, &err) == core::status::mismatch);
  CHECK(err.bad_length == good.size + 2);
  CHECK(err.last_length == good.size);
  CHECK(err.last_expected == good.size - 3);
  CHECK(decode_sip(packet_view{good.type, d.data(), d.size()}, pioneer1, s, &err) == core::status::ok);
  CHECK(s.layout == layout_p2os);
  CHECK(s.trailer == 3);

  // A disc number past the profile's count.
  d[18] = 3;
  d[19] = 7;
  CHECK(decode_sip(packet_view{good.type, d.data(), d.size()}, pioneer1, s, &err) == core::status::out_of_range);
  CHECK(err.bad_disc == 1);

  // Not a SIP type at all.
  CHECK(decode_sip(packet_view{0x20, good.data, good.size}, pioneer1, s, &err) == core::status::invalid_argument);
  CHECK(err.bad_type == 1);
}
