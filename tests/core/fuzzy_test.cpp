// Fuzzy membership: hand-computed points, tie rule, validation, and an
// independent double-precision evaluation over every mm in 0..6000.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "rprime/core/fuzzy.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
constexpr double tol = 1.0 / 1024;

membership at(std::uint16_t mm, const fuzzy_encoder& e = fuzzy_encoder{}) { return e.classify(mm, true); }

// Independent double evaluation of the documented trapezoids.
struct reference_bands {
  double lo[3]{}, hi[3]{}, b[3]{};
  explicit reference_bands(const band_config& c) {
    for (int i = 0; i < 3; ++i) {
      b[i] = c.boundary_mm[i];
      lo[i] = c.boundary_mm[i] - static_cast<double>(c.half_width_mm[i]);
      hi[i] = c.boundary_mm[i] + static_cast<double>(c.half_width_mm[i]);
    }
  }
  // Degree of the upper set of band i at x.
  double rise(int i, double x) const {
    if (x <= lo[i]) return 0.0;
    if (x >= hi[i]) return 1.0;
    return (x - lo[i]) / (hi[i] - lo[i]);
  }
  void degrees(double mm, double out[4]) const {
    const double x = mm < 200 ? 200 : (mm > 5000 ? 5000 : mm);
    out[0] = 1.0 - rise(0, x);
    out[1] = std::fmin(rise(0, x), 1.0 - rise(1, x));
    out[2] = std::fmin(rise(1, x), 1.0 - rise(2, x));
    out[3] = rise(2, x);
  }
};

void check_against_reference(const band_config& c) {
  const fuzzy_encoder e = fuzzy_encoder::make(c).value();
  const reference_bands ref(c);
  int failures = 0;
  for (int mm = 0; mm <= 6000; ++mm) {
    double d[4];
    ref.degrees(mm, d);
    int winner = 0;
    for (int s = 1; s < 4; ++s) {
      if (d[s] > d[winner]) winner = s;  // strict: ties keep the nearer set
    }
    const membership m = e.classify(static_cast<std::uint16_t>(mm), true);
    const set_degrees all = e.degrees(static_cast<std::uint16_t>(mm), true);
    bool ok = static_cast<int>(m.set) == winner && std::fabs(m.degree.to_double() - d[winner]) <= tol;
    std::int32_t sum = 0;
    for (int s = 0; s < 4; ++s) {
      ok = ok && std::fabs(all.degree[s].to_double() - d[s]) <= tol;
      sum += all.degree[s].raw;
    }
    ok = ok && sum == q16::one_raw && all.degree[static_cast<int>(m.set)] == m.degree;
    if (!ok) {
      ++failures;
      UNSCOPED_INFO("mm " << mm << ": got set " << static_cast<int>(m.set) << " degree " << m.degree.to_double()
                          << ", reference set " << winner << " degree " << d[winner]);
    }
  }
  CHECK(failures == 0);
}
}  // namespace

TEST_CASE("membership at the hand-computed points of the default bands", "[core][fuzzy]") {
  // Default bands: [375, 525] around 450, [750, 1050] around 900, [1425, 1925] around 1675.
  const struct {
    std::uint16_t mm;
    fuzzy_set set;
    std::int32_t raw;  // expected degree, q16 raw
  } points[] = {
      {0, fuzzy_set::nearest, 65536},      {199, fuzzy_set::nearest, 65536},
      {200, fuzzy_set::nearest, 65536},    {374, fuzzy_set::nearest, 65536},
      {375, fuzzy_set::nearest, 65536},    {400, fuzzy_set::nearest, 54613},   // 5/6
      {450, fuzzy_set::nearest, 32768},    // tie: nearer wins
      {451, fuzzy_set::near, 33205},       // 0.5 + 1/150
      {525, fuzzy_set::near, 65536},       {526, fuzzy_set::near, 65536},
      {749, fuzzy_set::near, 65536},       {750, fuzzy_set::near, 65536},
      {825, fuzzy_set::near, 49152},       // 3/4
      {900, fuzzy_set::near, 32768},       // tie
      {901, fuzzy_set::far, 32986},        // 0.5 + 1/300
      {1050, fuzzy_set::far, 65536},       {1424, fuzzy_set::far, 65536},
      {1425, fuzzy_set::far, 65536},       {1550, fuzzy_set::far, 49152},      // 3/4
      {1675, fuzzy_set::far, 32768},       // tie
      {1676, fuzzy_set::farthest, 32899},  // 0.5 + 1/500
      {1925, fuzzy_set::farthest, 65536},  {1926, fuzzy_set::farthest, 65536},
      {5000, fuzzy_set::farthest, 65536},  {5001, fuzzy_set::farthest, 65536},
      {6000, fuzzy_set::farthest, 65536},  {65535, fuzzy_set::farthest, 65536},
  };
  for (const auto& p : points) {
    INFO("mm = " << p.mm);
    const membership m = at(p.mm);
    CHECK(m.set == p.set);
    CHECK(m.degree.raw == p.raw);
  }
}

TEST_CASE("an invalid reading is farthest with degree 1 whatever its range", "[core][fuzzy]") {
  const fuzzy_encoder e;
  for (std::uint16_t mm : {0, 100, 450, 900, 3000, 65535}) {
    const membership m = e.classify(mm, false);
    CHECK(m.set == fuzzy_set::farthest);
    CHECK(m.degree == q16::one());
    const set_degrees d = e.degrees(mm, false);
    CHECK(d.degree[3] == q16::one());
    CHECK(d.degree[0].raw + d.degree[1].raw + d.degree[2].raw == 0);
  }
}

TEST_CASE("neighbours cross at exactly 0.5 at every boundary", "[core][fuzzy]") {
  const fuzzy_encoder e;
  const std::uint16_t boundaries[] = {450, 900, 1675};
  for (int i = 0; i < 3; ++i) {
    const set_degrees d = e.degrees(boundaries[i], true);
    CHECK(d.degree[i].raw == 32768);
    CHECK(d.degree[i + 1].raw == 32768);
    CHECK(static_cast<int>(e.classify(boundaries[i], true).set) == i);
  }
}

TEST_CASE("the encoder agrees with a double evaluation over 0..6000 mm", "[core][fuzzy]") {
  SECTION("default bands") { check_against_reference(band_config{}); }
  SECTION("half-width bands") { check_against_reference(band_config{{450, 900, 1675}, {37, 75, 125}}); }
  SECTION("widest valid bands") { check_against_reference(band_config{{450, 900, 1675}, {150, 300, 475}}); }
  SECTION("odd widths") { check_against_reference(band_config{{333, 1001, 2500}, {7, 1, 999}}); }
}

// The band search before the bisection (a linear scan of the bands, kept
// here as the exact reference): classify must give the same set and the
// same raw degree for every 16-bit reading.
namespace {
membership linear_scan(const band_config& c, std::uint16_t m) {
  for (int i = 0; i < 3; ++i) {
    const std::uint32_t b = c.boundary_mm[i];
    const std::uint32_t w = c.half_width_mm[i];
    if (m < b - w) return {static_cast<fuzzy_set>(i), q16::one()};
    if (m <= b + w) {
      const bool lower = m <= b;
      const std::uint32_t mag = lower ? b - m : m - b;
      const std::uint32_t r = (mag * detail::band_slope(c.half_width_mm[i]) + (1u << 15)) >> 16;
      return {static_cast<fuzzy_set>(lower ? i : i + 1), q16::from_raw(static_cast<std::int32_t>((1u << 15) + r))};
    }
  }
  return {fuzzy_set::farthest, q16::one()};
}
}  // namespace

TEST_CASE("classify equals the linear band scan bit for bit on every 16-bit reading", "[core][fuzzy]") {
  const band_config configs[] = {
      band_config{},
      {{450, 900, 1675}, {37, 75, 125}},
      {{450, 900, 1675}, {150, 300, 475}},
      {{333, 1001, 2500}, {7, 1, 999}},
      {{450, 700, 1675}, {125, 125, 250}},  // touching bands: near is 1 at 575 only
      {{201, 203, 4999}, {1, 1, 1}},        // narrowest bands at both ends of the range
  };
  for (const band_config& c : configs) {
    const fuzzy_encoder e = fuzzy_encoder::make(c).value();
    int differ = 0;
    for (std::uint32_t mm = 0; mm <= 0xFFFF; ++mm) {
      const auto m = static_cast<std::uint16_t>(mm);
      const membership got = e.classify_reading(m);
      const membership want = linear_scan(c, m);
      differ += (got.set != want.set || got.degree.raw != want.degree.raw) ? 1 : 0;
    }
    CHECK(differ == 0);
  }
}

TEST_CASE("band configurations are validated with a reason", "[core][fuzzy]") {
  CHECK(validate(band_config{}) == status::ok);
  CHECK(describe_invalid(band_config{}) == nullptr);
  CHECK(validate(band_config{{450, 900, 1675}, {37, 75, 125}}) == status::ok);  // half widths

  // 2x widths: far's ramps overlap (900 + 300 = 1200 > 1675 - 500 = 1175).
  const band_config doubled{{450, 900, 1675}, {150, 300, 500}};
  CHECK(validate(doubled) == status::invalid_argument);
  REQUIRE(describe_invalid(doubled) != nullptr);
  CHECK(std::strstr(describe_invalid(doubled), "far never reaches degree 1") != nullptr);
  CHECK(fuzzy_encoder::make(doubled).error() == status::invalid_argument);

  const band_config cases[] = {
      {{450, 900, 1675}, {0, 150, 250}},    // zero width
      {{900, 450, 1675}, {75, 150, 250}},   // unordered
      {{450, 450, 1675}, {75, 150, 250}},   // equal boundaries
      {{250, 900, 1675}, {75, 150, 250}},   // band 0 starts at 175 < 200
      {{450, 900, 4900}, {75, 150, 250}},   // band 2 ends at 5150 > 5000
      {{450, 600, 1675}, {100, 100, 250}},  // near never reaches 1 (550 > 500)
  };
  for (const auto& c : cases) {
    CHECK(validate(c) == status::invalid_argument);
    CHECK(describe_invalid(c) != nullptr);
  }
  // Touching bands are allowed: near reaches 1 at a single point.
  CHECK(validate(band_config{{450, 700, 1675}, {125, 125, 250}}) == status::ok);
}

TEST_CASE("configure keeps the old bands on error", "[core][fuzzy]") {
  fuzzy_encoder e;
  CHECK(e.configure(band_config{{450, 900, 1675}, {150, 300, 500}}) == status::invalid_argument);
  CHECK(e.config() == band_config{});
  CHECK(e.configure(band_config{{500, 1000, 2000}, {50, 50, 50}}) == status::ok);
  CHECK(e.classify(480, true).set == fuzzy_set::nearest);
  CHECK(e.classify(500, true).degree.raw == 32768);
  CHECK(e.classify(1999, true).set == fuzzy_set::far);
}

TEST_CASE("the default encoder equals one made from the default bands", "[core][fuzzy]") {
  const fuzzy_encoder a;
  const fuzzy_encoder b = fuzzy_encoder::make(band_config{}).value();
  int differ = 0;
  for (int mm = 0; mm <= 6000; ++mm) {
    const membership x = a.classify(static_cast<std::uint16_t>(mm), true);
    const membership y = b.classify(static_cast<std::uint16_t>(mm), true);
    differ += (x.set != y.set || x.degree != y.degree) ? 1 : 0;
  }
  CHECK(differ == 0);
}
