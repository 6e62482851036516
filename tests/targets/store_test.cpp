#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "rprime/core/controller.hpp"
#include "rprime/store/nor_flash.hpp"
#include "rprime/store/policy_store.hpp"
#include "targets/random_learning.hpp"

using namespace rprime;
using store::nor_flash_fake;
using paper_store = store::policy_store<core::paper_controller::encoder_type>;

namespace {

constexpr std::size_t sector = 2048;
constexpr std::size_t sectors = 4;

// Some deterministic learning so that tables differ between runs.
void train(core::paper_controller& c, std::uint32_t seed, int steps) {
  test::learn_randomly(c, seed, steps, {.stream = 3, .min_mm = 200, .span_mm = 4000, .bump_one_in = 20});
}

struct before_erase_probe {
  const nor_flash_fake* flash = nullptr;
  int calls = 0;
  std::uint32_t erases_seen = 0;
  static void hook(void* ctx) {
    auto* self = static_cast<before_erase_probe*>(ctx);
    ++self->calls;
    self->erases_seen = self->flash->erases();
  }
};

core::paper_controller g_a, g_b, g_c;
std::array<std::uint8_t, paper_store::image_bytes> g_scratch;

}  // namespace

TEST_CASE("NOR fake: erase sets 0xFF, programming only clears bits", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0x00);
  nor_flash_fake f{mem.data(), sector, sectors};
  REQUIRE(f.erase(1) == core::status::ok);
  CHECK(mem[sector] == 0xFF);
  CHECK(mem[2 * sector - 1] == 0xFF);
  CHECK(mem[sector - 1] == 0x00);  // sector 0 untouched
  const std::uint8_t hi = 0xF0, lo = 0x0F;
  REQUIRE(f.program(sector, &hi, 1) == core::status::ok);
  CHECK(mem[sector] == 0xF0);
  REQUIRE(f.program(sector, &lo, 1) == core::status::ok);
  CHECK(mem[sector] == 0x00);  // 0xF0 & 0x0F: the bits cannot come back
  CHECK(f.bit_set_attempts() == 1);
  CHECK(f.erase(sectors) == core::status::out_of_range);
  CHECK(f.program(sector * sectors - 1, &hi, 2) == core::status::out_of_range);
  CHECK(f.map(sector * sectors) == nullptr);
}

TEST_CASE("NOR fake: a power cut stops after exactly k byte operations", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0x00);
  nor_flash_fake f{mem.data(), sector, sectors};
  f.cut_power_after(10);
  CHECK(f.erase(0) == core::status::io_error);
  CHECK(f.power_lost());
  CHECK(mem[9] == 0xFF);
  CHECK(mem[10] == 0x00);
  const std::uint8_t z = 0;
  CHECK(f.program(sector, &z, 1) == core::status::io_error);  // still dead
  f.restore_power();
  CHECK(f.erase(0) == core::status::ok);
  CHECK(mem[sector - 1] == 0xFF);
}

TEST_CASE("policy store: empty flash has no image and leaves the controller alone", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  nor_flash_fake f{mem.data(), sector, sectors};
  paper_store s{f, 1, 2};
  REQUIRE(s.valid() == core::status::ok);
  CHECK(s.best().error() == core::status::not_found);
  g_a.reset();
  train(g_a, 5, 50);
  const std::uint32_t crc = g_a.table_crc();
  CHECK(s.load(g_a).error() == core::status::not_found);
  CHECK(g_a.table_crc() == crc);
}

TEST_CASE("policy store: saves alternate slots and the highest generation wins", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0x00);  // never erased: garbage 0x00
  nor_flash_fake f{mem.data(), sector, sectors};
  paper_store s{f, 0, 3};
  before_erase_probe probe{&f};
  g_a.reset();
  // 300 more learning steps, then a save with the probe: the generation written.
  const auto train_and_save = [&](std::uint32_t seed) {
    train(g_a, seed, 300);
    const auto gen = s.save(g_a, g_scratch.data(), g_scratch.size(), before_erase_probe::hook, &probe);
    REQUIRE(gen.ok());
    return gen.value();
  };
  CHECK(train_and_save(1) == 1);
  CHECK(s.best().value() == 0);
  CHECK(probe.calls == 1);
  CHECK(probe.erases_seen == 0);  // the hook ran before the erase
  CHECK(train_and_save(2) == 2);
  CHECK(s.best().value() == 1);
  CHECK(probe.erases_seen == 1);
  CHECK(f.bit_set_attempts() == 0);  // every program followed an erase
  g_b.reset();
  auto loaded = s.load(g_b);
  REQUIRE(loaded.ok());
  CHECK(loaded.value() == 2);
  CHECK(g_b.table_crc() == g_a.table_crc());
  CHECK(g_b.rho_raw() == g_a.rho_raw());
  CHECK(s.stats().saves == 2);
}

TEST_CASE("policy store: a corrupt newest slot falls back to the older one", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  nor_flash_fake f{mem.data(), sector, sectors};
  paper_store s{f, 0, 1};
  g_a.reset();
  train(g_a, 3, 200);
  REQUIRE(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).ok());
  const std::uint32_t old_crc = g_a.table_crc();
  train(g_a, 4, 200);
  REQUIRE(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).value() == 2);
  mem[sector + 200] ^= 0x01;  // flip one table bit of generation 2 (slot 1)
  CHECK(s.inspect(1).check == core::status::corrupt);
  g_b.reset();
  REQUIRE(s.load(g_b).value() == 1);
  CHECK(g_b.table_crc() == old_crc);
}

TEST_CASE("policy store: rejects bad geometry and a short scratch buffer", "[targets][store]") {
  std::vector<std::uint8_t> mem(std::size_t{1024} * 4, 0xFF);
  nor_flash_fake small{mem.data(), 1024, 4};
  CHECK(paper_store{small, 0, 1}.valid() == core::status::invalid_argument);  // image is 1132 bytes
  std::vector<std::uint8_t> big(sector * sectors, 0xFF);
  nor_flash_fake f{big.data(), sector, sectors};
  CHECK(paper_store{f, 2, 2}.valid() == core::status::invalid_argument);
  CHECK(paper_store{f, 0, 4}.valid() == core::status::invalid_argument);
  paper_store s{f, 0, 1};
  g_a.reset();
  CHECK(s.save(g_a, g_scratch.data(), g_scratch.size() - 1, nullptr, nullptr).error() == core::status::invalid_argument);
  CHECK(f.erases() == 0);
}

TEST_CASE("policy store: a power cut at every byte of a save loses nothing", "[targets][store]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  nor_flash_fake f{mem.data(), sector, sectors};
  paper_store s{f, 0, 1};
  g_a.reset();
  train(g_a, 7, 200);
  REQUIRE(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).ok());  // gen 1, slot 0
  train(g_a, 8, 200);
  REQUIRE(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).ok());  // gen 2, slot 1
  const std::uint32_t old_crc = g_a.table_crc();
  train(g_a, 9, 200);
  const std::uint32_t new_crc = g_a.table_crc();
  REQUIRE(old_crc != new_crc);

  const std::vector<std::uint8_t> before = mem;
  const std::size_t ops_before = f.byte_ops();
  REQUIRE(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).value() == 3);  // into slot 0
  const std::size_t total = f.byte_ops() - ops_before;
  CHECK(total == sector + paper_store::image_bytes);

  // Both ways of saving: through the scratch buffer, and streamed.
  for (const bool streamed : {false, true}) {
  CAPTURE(streamed);
  std::size_t old_wins = 0, new_wins = 0, failures = 0;
  for (std::size_t k = 0; k <= total; ++k) {
    mem = before;
    nor_flash_fake g{mem.data(), sector, sectors};
    paper_store t{g, 0, 1};
    g.cut_power_after(k);
    const auto r = streamed ? t.save(g_a, nullptr, nullptr) : t.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr);
    CHECK(r.ok() == (k == total));
    g.restore_power();  // reboot
    paper_store after{g, 0, 1};
    g_c.reset();
    const auto gen = after.load(g_c);
    if (!gen.ok() || (gen.value() != 2 && gen.value() != 3)) {
      ++failures;
      continue;
    }
    if (gen.value() == 2) {
      ++old_wins;
      if (g_c.table_crc() != old_crc) ++failures;
    } else {
      ++new_wins;
      if (g_c.table_crc() != new_crc) ++failures;
    }
  }
  CHECK(failures == 0);
  CHECK(old_wins == total);  // every interrupted save keeps generation 2
  CHECK(new_wins == 1);      // only the completed one switches to generation 3
  }
}

TEST_CASE("policy store: a streamed save writes the bytes a buffered one does, with no scratch", "[targets][store]") {
  static std::array<std::uint8_t, paper_store::image_bytes_max> big;
  for (const bool variant : {false, true}) {
    CAPTURE(variant);
    core::agent_config cfg;
    if (variant) cfg.algo = core::algorithm::diffq;  // a version-2 image
    g_a.reset();
    REQUIRE(g_a.configure(cfg) == core::status::ok);
    train(g_a, 21, 300);
    std::vector<std::uint8_t> buffered_mem(sector * sectors, 0xFF);
    std::vector<std::uint8_t> streamed_mem(sector * sectors, 0xFF);
    nor_flash_fake fb{buffered_mem.data(), sector, sectors};
    nor_flash_fake fs{streamed_mem.data(), sector, sectors};
    paper_store sb{fb, 0, 1};
    paper_store ss{fs, 0, 1};
    before_erase_probe probe{&fs};
    for (std::uint32_t gen = 1; gen <= 3; ++gen) {
      REQUIRE(sb.save(g_a, big.data(), big.size(), nullptr, nullptr).value() == gen);
      REQUIRE(ss.save(g_a, before_erase_probe::hook, &probe).value() == gen);
      train(g_a, 21 + gen, 50);
    }
    CHECK(streamed_mem == buffered_mem);
    CHECK(probe.calls == 3);
    CHECK(probe.erases_seen == 2);  // the hook runs before each erase
    CHECK(fs.bit_set_attempts() == 0);
    g_b.reset();
    REQUIRE(ss.load(g_b).value() == 3);
  }
  // A sector too small for the image: out_of_range before anything is erased.
  std::vector<std::uint8_t> pair(2 * (paper_store::image_bytes + 8), 0xFF);
  nor_flash_fake small{pair.data(), paper_store::image_bytes - 4, 2};
  paper_store t{small, 0, 1};
  g_a.reset();
  CHECK(t.save(g_a, nullptr, nullptr).error() == core::status::out_of_range);
  CHECK(small.erases() == 0);
}

TEST_CASE("core: save_image_stream hands the image in chunks and stops at a sink error", "[targets][store]") {
  g_a.reset();
  train(g_a, 31, 200);
  struct collector {
    std::vector<std::uint8_t> bytes;
    std::size_t calls = 0;
    std::size_t fail_at_call = 0;  // 0: never
    static core::status sink(void* ctx, std::size_t offset, const std::uint8_t* data, std::size_t n) {
      auto& c = *static_cast<collector*>(ctx);
      ++c.calls;
      if (c.fail_at_call == c.calls) return core::status::io_error;
      if (offset != c.bytes.size() || n == 0 || n > core::image_chunk_bytes) return core::status::corrupt;
      c.bytes.insert(c.bytes.end(), data, data + n);
      return core::status::ok;
    }
  };
  collector all;
  const auto n = core::save_image_stream(g_a, 7, &collector::sink, &all);
  REQUIRE(n.ok());
  REQUIRE(n.value() == paper_store::image_bytes);
  std::array<std::uint8_t, paper_store::image_bytes> flat{};
  REQUIRE(core::save_image(g_a, 7, flat.data(), flat.size()).value() == flat.size());
  CHECK(all.bytes == std::vector<std::uint8_t>(flat.begin(), flat.end()));
  CHECK(all.calls == (flat.size() + core::image_chunk_bytes - 1) / core::image_chunk_bytes);
  collector failing;
  failing.fail_at_call = 3;
  CHECK(core::save_image_stream(g_a, 7, &collector::sink, &failing).error() == core::status::io_error);
  CHECK(failing.calls == 3);  // nothing after the error
  CHECK(core::save_image_stream(g_a, 7, nullptr, nullptr).error() == core::status::invalid_argument);
}

TEST_CASE("policy store: a version-2 image (a learning variant) saves and loads", "[targets][store]") {
  static std::array<std::uint8_t, paper_store::image_bytes_max> big;
  static_assert(paper_store::image_bytes_max > paper_store::image_bytes);
  core::agent_config cfg;
  cfg.algo = core::algorithm::diffq;  // needs the version-2 header
  cfg.rho_init = core::q16::from_int(5);
  REQUIRE(core::image_size_for(cfg, core::paper_controller::state_count) == paper_store::image_bytes_max);
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  nor_flash_fake f{mem.data(), sector, sectors};
  paper_store s{f, 0, 1};
  g_a.reset();
  REQUIRE(g_a.configure(cfg) == core::status::ok);
  train(g_a, 11, 300);
  // The version-1 scratch is too small for it; nothing is erased.
  CHECK(s.save(g_a, g_scratch.data(), g_scratch.size(), nullptr, nullptr).error() == core::status::invalid_argument);
  CHECK(f.erases() == 0);
  const std::size_t ops_before = f.byte_ops();
  REQUIRE(s.save(g_a, big.data(), big.size(), nullptr, nullptr).value() == 1);
  CHECK(f.byte_ops() - ops_before == sector + paper_store::image_bytes_max);
  g_b.reset();
  REQUIRE(s.load(g_b).value() == 1);
  CHECK(g_b.table_crc() == g_a.table_crc());
  CHECK(g_b.rho_raw() == g_a.rho_raw());
  const auto info = core::inspect_image<core::three_signal_encoder>(f.map(0), sector);  // slot 0 took generation 1
  REQUIRE(info.ok());
  CHECK(info.value().version == 2);
  CHECK(info.value().config.algo == core::algorithm::diffq);

  // A sector that holds a version-1 image but not this one: out_of_range, nothing erased.
  std::vector<std::uint8_t> small_mem(paper_store::image_bytes * 2, 0xFF);
  nor_flash_fake small{small_mem.data(), paper_store::image_bytes, 2};
  paper_store t{small, 0, 1};
  REQUIRE(t.valid() == core::status::ok);
  CHECK(t.save(g_a, big.data(), big.size(), nullptr, nullptr).error() == core::status::out_of_range);
  CHECK(small.erases() == 0);
}
