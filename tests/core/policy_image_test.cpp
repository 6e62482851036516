// Policy image: round trip, little-endian layout, and rejection of every
// truncation length, every single-bit flip and every kind of mismatch,
// leaving the live controller untouched.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/scenario.hpp"
#include "rprime/core/crc32.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
constexpr std::size_t n = image_size<three_signal_encoder>();
static_assert(n == 88 + 65 * 4 * 4 + 4);

paper_controller g_src;
paper_controller g_dst;
std::uint8_t g_img[n];
std::uint8_t g_bad[n];

void trained(paper_controller& c) {
  test::run_golden_scenario(c, test::golden_config(), [](int, const observation&, action) {});
}

bool same_learned(const paper_controller& a, const paper_controller& b) {
  if (a.rho_raw() != b.rho_raw()) return false;
  return std::memcmp(a.table(), b.table(), a.table_entries() * sizeof(q16)) == 0;
}

void reseal(std::uint8_t* img, std::size_t len) {
  const std::uint32_t crc = crc32(img, len - 4);
  for (int i = 0; i < 4; ++i) img[len - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}
}  // namespace

TEST_CASE("a policy image round-trips table and rho", "[core][image]") {
  trained(g_src);
  g_dst.reset();
  const result<std::size_t> w = save_image(g_src, 7, g_img, sizeof g_img);
  REQUIRE(w.ok());
  CHECK(w.value() == n);
  REQUIRE(load_image(g_dst, g_img, n) == status::ok);
  CHECK(same_learned(g_src, g_dst));
  CHECK(g_dst.table_crc() == g_src.table_crc());

  const result<image_info> info = inspect_image<three_signal_encoder>(g_img, n);
  REQUIRE(info.ok());
  CHECK(info.value().generation == 7);
  CHECK(info.value().encoder_id == three_signal_encoder::id);
  CHECK(info.value().state_count == 65);
  CHECK(info.value().config == g_src.config());
  CHECK(info.value().bands == band_config{});
  CHECK(info.value().updates == g_src.counters().updates);
  CHECK(info.value().rho == g_src.rho_raw());
  CHECK(info.value().size == n);
}

TEST_CASE("the image is little-endian with magic, version and CRC in place", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 0x01020304u, g_img, sizeof g_img).ok());
  CHECK(std::memcmp(g_img, "RPPI", 4) == 0);
  CHECK(g_img[4] == 1);  // version
  CHECK(g_img[5] == 0);
  CHECK(g_img[6] == 88);  // header size
  CHECK(g_img[8] == static_cast<std::uint8_t>(n & 0xFF));
  CHECK(g_img[9] == static_cast<std::uint8_t>(n >> 8));
  CHECK(g_img[12] == 4);  // generation, LE
  CHECK(g_img[15] == 1);
  CHECK(g_img[16] == 1);   // encoder id
  CHECK(g_img[17] == 16);  // q16
  CHECK(g_img[18] == 65);
  CHECK(g_img[20] == 4);
  // First table value, LE at offset 88.
  const auto v0 = static_cast<std::uint32_t>(g_src.table()[0].raw);
  CHECK(g_img[88] == static_cast<std::uint8_t>(v0));
  CHECK(g_img[91] == static_cast<std::uint8_t>(v0 >> 24));
  const std::uint32_t crc = crc32(g_img, n - 4);
  CHECK(g_img[n - 4] == static_cast<std::uint8_t>(crc));
  CHECK(g_img[n - 1] == static_cast<std::uint8_t>(crc >> 24));
}

TEST_CASE("save refuses a buffer that is too small", "[core][image]") {
  g_src.reset();
  std::memset(g_bad, 0xAA, sizeof g_bad);
  CHECK(save_image(g_src, 1, g_bad, n - 1).error() == status::out_of_range);
  CHECK(g_bad[0] == 0xAA);
  CHECK(save_image(g_src, 1, nullptr, n).error() == status::out_of_range);
}

TEST_CASE("every truncation length is rejected as truncated", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 3, g_img, sizeof g_img).ok());
  g_dst.reset();
  const std::uint32_t before = g_dst.table_crc();
  int wrong = 0;
  for (std::size_t len = 0; len < n; ++len) {
    if (load_image(g_dst, g_img, len) != status::truncated) ++wrong;
  }
  CHECK(wrong == 0);
  CHECK(g_dst.table_crc() == before);
  CHECK(load_image(g_dst, nullptr, 0) == status::truncated);
}

TEST_CASE("every single-bit flip is rejected and leaves the controller untouched", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 3, g_img, sizeof g_img).ok());
  g_dst.reset();
  g_dst.teach_step(observation{}, action::backward);
  g_dst.teach_step(observation{}, action::backward);  // a non-zero table to protect
  const std::uint32_t before = g_dst.table_crc();
  const acc32 rho_before = g_dst.rho_raw();
  int accepted = 0;
  int not_corrupt = 0;
  for (std::size_t bit = 0; bit < n * 8; ++bit) {
    std::memcpy(g_bad, g_img, n);
    g_bad[bit / 8] = static_cast<std::uint8_t>(g_bad[bit / 8] ^ (1u << (bit % 8)));
    const status s = load_image(g_dst, g_bad, n);
    if (s == status::ok) ++accepted;
    // The size field may grow past the buffer (truncated); all else is corrupt.
    if (s != status::corrupt && !(s == status::truncated && bit / 8 >= 8 && bit / 8 < 12)) ++not_corrupt;
  }
  CHECK(accepted == 0);
  CHECK(not_corrupt == 0);
  CHECK(g_dst.table_crc() == before);
  CHECK(g_dst.rho_raw() == rho_before);
}

TEST_CASE("mismatched images are rejected as mismatch", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 3, g_img, sizeof g_img).ok());
  g_dst.reset();
  struct field {
    std::size_t offset;
    std::uint8_t value;
    const char* what;
  } fields[] = {
      {4, 2, "format version"}, {16, 2, "encoder id"}, {17, 15, "number format"},
      {18, 64, "state count"},  {20, 5, "action count"}, {23, 16, "rho format"},
  };
  for (const auto& f : fields) {
    INFO(f.what);
    std::memcpy(g_bad, g_img, n);
    g_bad[f.offset] = f.value;
    reseal(g_bad, n);
    CHECK(load_image(g_dst, g_bad, n) == status::mismatch);
    CHECK(inspect_image<three_signal_encoder>(g_bad, n).error() == status::mismatch);
  }
  CHECK(g_dst.table_crc() == paper_controller{}.table_crc());
  // A valid image for the seven-signal encoder does not load into the paper one.
  CHECK(inspect_image<seven_signal_encoder>(g_img, n).error() == status::mismatch);
}

TEST_CASE("a bad magic is corrupt, a longer buffer is fine", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 3, g_img, sizeof g_img).ok());
  std::memcpy(g_bad, g_img, n);
  g_bad[0] = 'X';
  CHECK(load_image(g_dst, g_bad, n) == status::corrupt);
  static std::uint8_t longer[n + 16];
  std::memcpy(longer, g_img, n);
  CHECK(load_image(g_dst, longer, sizeof longer) == status::ok);
}

TEST_CASE("resume: learned values from the image, hyperparameters given now", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 9, g_img, sizeof g_img).ok());
  g_dst.reset();
  agent_config now;
  now.alpha = q30::from_ratio(1, 10);
  now.seed = 31337;
  REQUIRE(g_dst.configure(now) == status::ok);
  REQUIRE(load_image(g_dst, g_img, n) == status::ok);
  CHECK(g_dst.config() == now);
  CHECK(same_learned(g_src, g_dst));
  CHECK(inspect_image<three_signal_encoder>(g_img, n).value().config.alpha == agent_config{}.alpha);
  // The previous state/action are forgotten: the next step updates nothing.
  g_dst.learn_step(observation{});
  CHECK_FALSE(g_dst.last().updated);
}

TEST_CASE("an image rho beyond the range the step keeps rho in is corrupt", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 1, g_img, sizeof g_img).ok());
  auto with_rho = [](std::int64_t raw) {  // g_img with rho (offset 80, int64) = raw, resealed
    std::memcpy(g_bad, g_img, n);
    const auto u = static_cast<std::uint64_t>(raw);
    for (std::size_t i = 0; i < 8; ++i) g_bad[80 + i] = static_cast<std::uint8_t>(u >> (8 * i));
    reseal(g_bad, n);
  };
  // The step clamps rho (acc32) to [-2^31, 2^31 - 1] x 2^16: the q16 range.
  const std::int64_t top = std::int64_t{std::numeric_limits<std::int32_t>::max()} * 65536;
  const std::int64_t bottom = std::int64_t{std::numeric_limits<std::int32_t>::min()} * 65536;
  with_rho(top);
  REQUIRE(load_image(g_dst, g_bad, n) == status::ok);
  CHECK(g_dst.rho() == q16::max());
  with_rho(bottom);
  REQUIRE(load_image(g_dst, g_bad, n) == status::ok);
  CHECK(g_dst.rho() == q16::min());
  for (const std::int64_t raw : {top + 1, (std::int64_t{1} << 47) - 1, bottom - 1}) {
    g_dst.reset();
    with_rho(raw);
    CHECK(load_image(g_dst, g_bad, n) == status::corrupt);
    CHECK(g_dst.rho_raw() == acc32{});
  }
}

TEST_CASE("resume: configuring after the load keeps the loaded table and rho", "[core][image]") {
  trained(g_src);
  REQUIRE(g_src.rho_raw() != acc32{});
  REQUIRE(save_image(g_src, 4, g_img, sizeof g_img).ok());
  g_dst.reset();
  REQUIRE(g_dst.configure(agent_config{}) == status::ok);
  REQUIRE(load_image(g_dst, g_img, n) == status::ok);
  agent_config now;
  now.seed = 5;
  now.rho_init = q16::from_int(3);
  REQUIRE(g_dst.configure(now) == status::ok);
  CHECK(same_learned(g_src, g_dst));
  // An agent that has neither learned nor loaded since reset() starts at rho_init.
  g_dst.reset();
  REQUIRE(g_dst.configure(agent_config{}) == status::ok);
  REQUIRE(g_dst.configure(now) == status::ok);
  CHECK(g_dst.rho() == q16::from_int(3));
  REQUIRE(g_dst.configure(agent_config{}) == status::ok);  // g_dst back to the defaults for later cases
}

TEST_CASE("an intact image whose configuration no controller accepts is corrupt for every reader", "[core][image]") {
  trained(g_src);
  REQUIRE(save_image(g_src, 1, g_img, sizeof g_img).ok());
  // Offsets: 21 algorithm, 24 alpha (q30), 32 epsilon (q30), 64 first band boundary.
  struct patch {
    std::size_t off;
    std::uint32_t value;
    unsigned width;
  };
  for (const patch p : {patch{21, 99, 1}, patch{24, 0, 4}, patch{32, 2u << 30, 4}}) {
    std::memcpy(g_bad, g_img, n);
    for (unsigned i = 0; i < p.width; ++i) g_bad[p.off + i] = static_cast<std::uint8_t>(p.value >> (8 * i));
    reseal(g_bad, n);
    CHECK(inspect_image<three_signal_encoder>(g_bad, n).error() == status::corrupt);
    g_dst.reset();
    CHECK(load_image(g_dst, g_bad, n) == status::corrupt);
    // The fields are still readable, for naming what is wrong.
    CHECK(detail::read_image_fields(g_bad, n, three_signal_encoder::id, 65).ok());
  }
  // Zero bands.
  std::memcpy(g_bad, g_img, n);
  for (std::size_t i = 64; i < 76; ++i) g_bad[i] = 0;
  reseal(g_bad, n);
  CHECK(inspect_image<three_signal_encoder>(g_bad, n).error() == status::corrupt);
}
