// State encoders: all 64 class triples, the bump state, φ, and the
// reading rules (front = min of valid discs 1..5, invalid -> farthest).
#include <catch2/catch.hpp>

#include "rprime/core/state_encoder.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
// A range whose class is `s` with degree 1 under the default bands.
constexpr std::uint16_t certain_mm[4] = {300, 600, 1200, 3000};

observation obs_of(std::uint16_t left, std::uint16_t front, std::uint16_t right, bool bump = false) {
  observation o{};
  o.range_mm[0] = left;
  for (int d = 1; d <= 5; ++d) o.range_mm[d] = front;
  o.range_mm[6] = right;
  o.valid_mask = 0x7F;
  o.bump = bump;
  return o;
}
}  // namespace

TEST_CASE("mean_of rounds to nearest exactly over its whole domain", "[core][state]") {
  for (std::uint32_t sum = 0; sum <= 8u * 65536u; ++sum) {
    if (mean_of<3>(sum).raw != static_cast<std::int32_t>((sum + 1) / 3) ||
        mean_of<7>(sum).raw != static_cast<std::int32_t>((sum + 3) / 7)) {
      FAIL("mean_of wrong at sum " << sum);
    }
  }
  STATIC_REQUIRE(mean_of<3>(3 * 65536).raw == 65536);
  STATIC_REQUIRE(mean_of<7>(7 * 65536).raw == 65536);
}

TEST_CASE("all 64 class triples encode to (L<<4)|(F<<2)|R with phi exactly 1", "[core][state]") {
  const three_signal_encoder enc;
  int seen[64]{};
  for (unsigned l = 0; l < 4; ++l) {
    for (unsigned f = 0; f < 4; ++f) {
      for (unsigned r = 0; r < 4; ++r) {
        const encoded_state s = enc.encode(obs_of(certain_mm[l], certain_mm[f], certain_mm[r]));
        INFO("L " << l << " F " << f << " R " << r);
        CHECK(s.state == ((l << 4) | (f << 2) | r));
        CHECK(s.state == three_signal_encoder::state_of(static_cast<fuzzy_set>(l), static_cast<fuzzy_set>(f),
                                                        static_cast<fuzzy_set>(r)));
        CHECK(s.phi == q16::one());
        CHECK_FALSE(s.bump);
        CHECK(s.signal_count == 3);
        CHECK(static_cast<unsigned>(s.set[0]) == l);
        CHECK(static_cast<unsigned>(s.set[1]) == f);
        CHECK(static_cast<unsigned>(s.set[2]) == r);
        ++seen[s.state];
      }
    }
  }
  for (int i = 0; i < 64; ++i) CHECK(seen[i] == 1);
}

TEST_CASE("a bump is the single collision state 64 whatever the ranges", "[core][state]") {
  const three_signal_encoder enc;
  STATIC_REQUIRE(three_signal_encoder::state_count == 65);
  STATIC_REQUIRE(three_signal_encoder::bump_state == 64);
  for (unsigned l = 0; l < 4; ++l) {
    for (unsigned f = 0; f < 4; ++f) {
      const encoded_state s = enc.encode(obs_of(certain_mm[l], certain_mm[f], 3000, true));
      CHECK(s.state == 64);
      CHECK(s.bump);
      CHECK(s.phi == q16::one());
    }
  }
  // φ is still computed from the ranges in the collision state.
  const encoded_state s = enc.encode(obs_of(450, 200, 3000, true));
  CHECK(s.state == 64);
  CHECK(s.phi.raw == 54613);  // (0.5 + 1 + 1) / 3
}

TEST_CASE("phi is the rounded mean of the three winning degrees", "[core][state]") {
  const three_signal_encoder enc;
  CHECK(enc.encode(obs_of(450, 900, 1675)).phi.raw == 32768);  // all three at a tie
  CHECK(enc.encode(obs_of(450, 300, 3000)).phi.raw == 54613);  // 163840 / 3 = 54613.3
  CHECK(enc.encode(obs_of(450, 900, 3000)).phi.raw == 43691);  // 131072 / 3 = 43690.7
  CHECK(enc.encode(obs_of(825, 1550, 400)).phi.raw == (49152 + 49152 + 54613 + 1) / 3);
  const encoded_state s = enc.encode(obs_of(825, 1550, 400));
  CHECK(s.state == three_signal_encoder::state_of(fuzzy_set::near, fuzzy_set::far, fuzzy_set::nearest));
  CHECK(s.degree[0].raw == 49152);
  CHECK(s.degree[2].raw == 54613);
}

TEST_CASE("front is the minimum of the valid discs 1..5, invalid discs count as farthest", "[core][state]") {
  const three_signal_encoder enc;
  observation o = obs_of(3000, 3000, 3000);
  o.range_mm[3] = 600;
  o.range_mm[1] = 100;
  o.valid_mask = static_cast<std::uint8_t>(0x7F & ~(1u << 1));  // disc 1's 100 mm is invalid
  encoded_state s = enc.encode(o);
  CHECK(s.set[1] == fuzzy_set::near);
  CHECK(s.state == three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::near, fuzzy_set::farthest));

  o.valid_mask = 0x7F;  // now disc 1 counts: below 200 is nearest
  CHECK(enc.encode(o).set[1] == fuzzy_set::nearest);

  // All front discs invalid: farthest, degree 1; invalid left/right likewise.
  observation none{};  // all zero ranges, nothing valid
  s = enc.encode(none);
  CHECK(s.state == three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::farthest, fuzzy_set::farthest));
  CHECK(s.phi == q16::one());

  // A valid 0 mm reading is below the 200 mm floor: nearest.
  none.valid_mask = 0x7F;
  CHECK(enc.encode(none).state == 0);
}

TEST_CASE("the encoder uses its configured bands", "[core][state]") {
  three_signal_encoder enc;
  CHECK(enc.configure(band_config{{450, 900, 1675}, {150, 300, 500}}) == status::invalid_argument);
  REQUIRE(enc.configure(band_config{{300, 600, 1000}, {50, 50, 50}}) == status::ok);
  CHECK(enc.encode(obs_of(400, 700, 1100)).state ==
        three_signal_encoder::state_of(fuzzy_set::near, fuzzy_set::far, fuzzy_set::farthest));
}

TEST_CASE("the seven-signal encoder packs disc 0 into the top bits", "[core][state]") {
  const seven_signal_encoder enc;
  STATIC_REQUIRE(seven_signal_encoder::state_count == 16385);
  STATIC_REQUIRE(seven_signal_encoder::bump_state == 16384);
  observation o{};
  o.valid_mask = 0x7F;
  const fuzzy_set pattern[7] = {fuzzy_set::far,      fuzzy_set::nearest, fuzzy_set::farthest, fuzzy_set::near,
                                fuzzy_set::nearest, fuzzy_set::far,     fuzzy_set::farthest};
  unsigned expected = 0;
  for (int d = 0; d < 7; ++d) {
    o.range_mm[d] = certain_mm[static_cast<int>(pattern[d])];
    expected = expected * 4 + static_cast<unsigned>(pattern[d]);
  }
  encoded_state s = enc.encode(o);
  CHECK(s.state == expected);
  CHECK(s.phi == q16::one());
  CHECK(s.signal_count == 7);
  o.range_mm[2] = 450;  // one tie: φ = (6 + 0.5) / 7
  s = enc.encode(o);
  CHECK(s.phi.raw == static_cast<std::int32_t>((6 * 65536 + 32768 + 3) / 7));
  o.bump = true;
  CHECK(enc.encode(o).state == 16384);
  for (int d = 0; d < 7; ++d) o.range_mm[d] = 3000;
  o.bump = false;
  CHECK(enc.encode(o).state == 16383);
}

TEST_CASE("encode_state is encode's state, phi and bump, for both encoders", "[core][state]") {
  // Readings over every zone and past 5000 mm, every valid mask, bumps.
  const three_signal_encoder three(fuzzy_encoder::make(band_config{{333, 1001, 2500}, {7, 1, 999}}).value());
  const three_signal_encoder paper;
  const seven_signal_encoder seven;
  std::uint32_t x = 12345;
  int differ = 0;
  for (int i = 0; i < 20000; ++i) {
    observation o;
    for (auto& mm : o.range_mm) {
      x = x * 1664525u + 1013904223u;
      mm = static_cast<std::uint16_t>((x >> 8) % 6500u);
    }
    o.valid_mask = static_cast<std::uint8_t>(i % 3 == 0 ? 0x7F : (x >> 3) & 0x7Fu);
    o.bump = (x >> 20) % 7u == 0;
    for (const three_signal_encoder* e : {&three, &paper}) {
      const encoded_state full = e->encode(o);
      const state_phi lean = e->encode_state(o);
      differ += (lean.state != full.state || lean.phi != full.phi || lean.bump != full.bump) ? 1 : 0;
    }
    const encoded_state full = seven.encode(o);
    const state_phi lean = seven.encode_state(o);
    differ += (lean.state != full.state || lean.phi != full.phi || lean.bump != full.bump) ? 1 : 0;
  }
  CHECK(differ == 0);
}
