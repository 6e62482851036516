// The table encoder (the host's) against the computing three-signal
// encoder (the Cortex-M builds'): bit for bit on every 16-bit reading and
// band configuration, on observations with every valid mask and bumps, the
// same configure() rules, and the same learning (golden CRC).
#include <catch2/catch.hpp>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/table_encoder.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
// The band configurations of the fuzzy tests (default, narrow, widest,
// odd widths, touching bands, 1 mm bands at both ends of the range).
const band_config g_configs[] = {
    band_config{},
    {{450, 900, 1675}, {37, 75, 125}},
    {{450, 900, 1675}, {150, 300, 475}},
    {{333, 1001, 2500}, {7, 1, 999}},
    {{450, 700, 1675}, {125, 125, 250}},
    {{201, 203, 4999}, {1, 1, 1}},
};

// Large objects: static storage, not the stack of a small target.
three_signal_table_encoder g_table;
table_paper_controller g_table_ctrl;
paper_controller g_ctrl;

bool same(const encoded_state& a, const encoded_state& b) {
  bool eq = a.state == b.state && a.phi == b.phi && a.bump == b.bump && a.signal_count == b.signal_count;
  for (int v = 0; v < 3; ++v) eq = eq && a.set[v] == b.set[v] && a.degree[v] == b.degree[v];
  return eq;
}

bool same_lean(const state_phi& a, const state_phi& b) {
  return a.state == b.state && a.phi == b.phi && a.bump == b.bump;
}

// Both encoders on `o`, the table one on both paths and the native one;
// 1 when any output differs.
int differs(const three_signal_table_encoder& t, const three_signal_encoder& c, const observation& o) {
  const encoded_state want = c.encode(o);
  const state_phi want_lean = c.encode_state(o);
  const bool eq = same(t.encode<table_path::scalar>(o), want) && same(t.encode<table_path::vector>(o), want) &&
                  same(t.encode(o), want) && same_lean(t.encode_state<table_path::scalar>(o), want_lean) &&
                  same_lean(t.encode_state<table_path::vector>(o), want_lean) && same_lean(t.encode_state(o), want_lean);
  return eq ? 0 : 1;
}

observation obs_all(std::uint16_t mm, std::uint8_t valid_mask, bool bump) {
  observation o{};
  for (auto& r : o.range_mm) r = mm;
  o.valid_mask = valid_mask;
  o.bump = bump;
  return o;
}
}  // namespace

TEST_CASE("every table word is the computing classification of its reading", "[core][table]") {
  for (const band_config& c : g_configs) {
    REQUIRE(g_table.configure(c) == status::ok);
    const fuzzy_encoder f = fuzzy_encoder::make(c).value();
    int differ = 0;
    for (std::uint32_t mm = 0; mm <= 0xFFFF; ++mm) {
      const auto m = static_cast<std::uint16_t>(mm);
      const membership want = f.classify_reading(m);
      const std::uint32_t w = g_table.word(m);
      const auto set = static_cast<std::uint32_t>(want.set);
      const std::uint32_t expect = static_cast<std::uint32_t>(want.degree.raw) | (set << 24) | (set << 26) | (set << 28);
      differ += w != expect ? 1 : 0;
    }
    INFO("bands " << c.boundary_mm[0] << "/" << c.boundary_mm[1] << "/" << c.boundary_mm[2]);
    CHECK(differ == 0);
    CHECK(g_table.fuzzy().config() == c);
  }
}

TEST_CASE("table and computing encoders agree on readings in every signal", "[core][table]") {
  // Every mm up to past the last band (and 5001, the table's end), every
  // 15th reading up to 0xFFFF, and the vector path's sign edges (the words
  // of all 16-bit readings are checked above).
  static std::uint16_t readings[5100 + 4100 + 5];  // static: small targets' stacks
  std::size_t n = 0;
  for (std::uint32_t mm = 0; mm < 5100; ++mm) readings[n++] = static_cast<std::uint16_t>(mm);
  for (std::uint32_t mm = 5100; mm <= 0xFFFF; mm += 15) readings[n++] = static_cast<std::uint16_t>(mm);
  for (const std::uint16_t mm : {0x7FFF, 0x8000, 0x8001, 0xFFFE}) readings[n++] = mm;
  for (const band_config& c : g_configs) {
    REQUIRE(g_table.configure(c) == status::ok);
    const three_signal_encoder comp(fuzzy_encoder::make(c).value());
    int differ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint16_t m = readings[i];
      // Every disc at m (each signal at m), then m on one disc at a time
      // with the others at a fixed far reading, valid and not.
      differ += differs(g_table, comp, obs_all(m, 0x7F, false));
      observation o = obs_all(3000, 0x7F, (i & 1u) != 0);
      o.range_mm[i % sonar_count] = m;
      differ += differs(g_table, comp, o);
      o.valid_mask = static_cast<std::uint8_t>(i & 0x7Fu);
      differ += differs(g_table, comp, o);
    }
    INFO("bands " << c.boundary_mm[0] << "/" << c.boundary_mm[1] << "/" << c.boundary_mm[2]);
    CHECK(differ == 0);
  }
}

TEST_CASE("table and computing encoders agree on random observations, every valid mask and bumps", "[core][table]") {
  std::uint32_t x = 2026;
  for (const band_config& c : g_configs) {
    REQUIRE(g_table.configure(c) == status::ok);
    const three_signal_encoder comp(fuzzy_encoder::make(c).value());
    int differ = 0;
    for (int i = 0; i < 20000; ++i) {
      observation o;
      for (auto& mm : o.range_mm) {
        x = x * 1664525u + 1013904223u;
        // Mostly the sonar's range, sometimes anything up to 0xFFFF.
        mm = static_cast<std::uint16_t>((x >> 28) == 0 ? (x >> 8) & 0xFFFFu : (x >> 8) % 6500u);
      }
      o.valid_mask = static_cast<std::uint8_t>(i & 0x7F);  // all 128 masks
      o.bump = (x >> 4) % 5u == 0;
      differ += differs(g_table, comp, o);
    }
    CHECK(differ == 0);
  }
}

TEST_CASE("the table encoder's phi is mean_of<3> of its three degrees", "[core][table]") {
  // Left and right over a grid through bands 0..2 (front in band 1).
  REQUIRE(g_table.configure(band_config{}) == status::ok);
  const three_signal_encoder comp;
  int differ = 0;
  for (std::uint16_t l = 300; l <= 2000; l = static_cast<std::uint16_t>(l + 7)) {
    for (std::uint16_t r = 300; r <= 2000; r = static_cast<std::uint16_t>(r + 11)) {
      observation o = obs_all(1000, 0x7F, false);
      o.range_mm[0] = l;
      o.range_mm[6] = r;
      differ += differs(g_table, comp, o);
      const encoded_state e = g_table.encode(o);
      const std::uint32_t sum = static_cast<std::uint32_t>(e.degree[0].raw + e.degree[1].raw + e.degree[2].raw);
      differ += e.phi != mean_of<3>(sum) ? 1 : 0;
    }
  }
  CHECK(differ == 0);
}

TEST_CASE("the table encoder rejects bad bands like fuzzy_encoder and keeps its table", "[core][table]") {
  three_signal_table_encoder& t = g_table;
  REQUIRE(t.configure(band_config{{300, 600, 1000}, {50, 50, 50}}) == status::ok);
  const std::uint32_t before = t.word(620);
  const band_config bad[] = {
      {{450, 900, 1675}, {0, 150, 250}},    // zero half-width
      {{450, 450, 1675}, {75, 150, 250}},   // not increasing
      {{250, 900, 1675}, {75, 150, 250}},   // starts below 200
      {{450, 900, 4900}, {75, 150, 250}},   // ends above 5000
      {{450, 900, 1675}, {150, 300, 500}},  // overlapping bands
  };
  for (const band_config& c : bad) {
    REQUIRE(validate(c) == status::invalid_argument);
    fuzzy_encoder f;
    CHECK(f.configure(c) == status::invalid_argument);
    CHECK(t.configure(c) == status::invalid_argument);
    CHECK(t.fuzzy().config() == band_config{{300, 600, 1000}, {50, 50, 50}});
    CHECK(t.word(620) == before);
  }
  const three_signal_encoder comp(fuzzy_encoder::make(band_config{{300, 600, 1000}, {50, 50, 50}}).value());
  int differ = 0;
  for (std::uint32_t mm = 0; mm <= 6000; ++mm) differ += differs(t, comp, obs_all(static_cast<std::uint16_t>(mm), 0x7F, false));
  CHECK(differ == 0);
  CHECK(three_signal_table_encoder::id == three_signal_encoder::id);
  CHECK(three_signal_table_encoder::state_count == 65);
  CHECK(three_signal_table_encoder::bump_state == 64);
  // Constructed from a computing encoder: the same bands.
  const three_signal_table_encoder from(comp);
  CHECK(from.fuzzy().config() == comp.fuzzy().config());
  CHECK(from.word(620) == before);
}

TEST_CASE("a controller on the table encoder reproduces the golden table CRC", "[core][table][golden]") {
  test::run_golden_scenario(g_table_ctrl, test::golden_config(), [](int, const observation&, action) {});
  test::run_golden_scenario(g_ctrl, test::golden_config(), [](int, const observation&, action) {});
  INFO("table CRC 0x" << std::hex << g_table_ctrl.table_crc());
  CHECK(g_table_ctrl.table_crc() == test::golden_table_crc);
  CHECK(g_table_ctrl.rho_raw().raw == test::golden_rho_raw);
  CHECK(g_table_ctrl.table_crc() == g_ctrl.table_crc());
}
