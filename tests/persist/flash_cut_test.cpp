// The firmware's two-slot flash store under power cuts, beyond
// tests/targets/store_test.cpp: the byte in flight at the cut is left
// half-done (an interrupted NOR erase or program leaves some of its bits
// changed, not all), a cut in the very first save, cuts in several saves
// in a row, the save after every cut, and the generation wrap.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "rprime/core/controller.hpp"
#include "rprime/store/nor_flash.hpp"
#include "rprime/store/policy_store.hpp"
#include "targets/random_learning.hpp"

using namespace rprime;
using paper_store = store::policy_store<core::paper_controller::encoder_type>;

namespace {

constexpr std::size_t sector = 2048;
constexpr std::size_t sectors = 2;

// NOR flash whose power fails after `budget` byte operations; the byte
// being erased or programmed at that moment gets an arbitrary mix of its
// old and new bits (erase: some bits set; program: some of the bits to
// clear cleared). Everything after it is untouched. Erase 0xFF; program
// clears bits only.
class torn_nor final : public store::nor_flash {
 public:
  explicit torn_nor(std::vector<std::uint8_t>& mem) : mem_(mem) {}

  void cut_after(std::size_t k, std::uint8_t torn_mask) {
    budget_ = k;
    armed_ = true;
    mask_ = torn_mask;
  }
  void restore() {
    armed_ = false;
    dead_ = false;
  }
  [[nodiscard]] std::size_t ops() const { return ops_; }
  [[nodiscard]] std::uint32_t bit_sets() const { return bit_sets_; }

 private:
  std::size_t do_sector_size() const override { return sector; }
  std::size_t do_sector_count() const override { return sectors; }
  const std::uint8_t* do_map(std::size_t off) const override { return mem_.data() + off; }

  // true: do the operation; false: the power is gone (the current byte is
  // torn when this is the cut).
  bool take(std::uint8_t& b, std::uint8_t target) {
    if (dead_) return false;
    if (armed_ && budget_ == 0) {
      dead_ = true;
      // Only bits that were moving take the torn mask's value.
      const std::uint8_t moving = static_cast<std::uint8_t>(b ^ target);
      b = static_cast<std::uint8_t>((b & ~moving) | (target & moving & mask_) | (b & moving & ~mask_));
      return false;
    }
    if (armed_) --budget_;
    ++ops_;
    return true;
  }
  core::status do_erase(std::size_t s) override {
    for (std::size_t i = 0; i < sector; ++i) {
      std::uint8_t& b = mem_[s * sector + i];
      if (!take(b, 0xFF)) return core::status::io_error;
      b = 0xFF;
    }
    return core::status::ok;
  }
  core::status do_program(std::size_t off, const std::uint8_t* data, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t& b = mem_[off + i];
      const std::uint8_t target = static_cast<std::uint8_t>(b & data[i]);
      if ((data[i] & ~b & 0xFF) != 0) ++bit_sets_;
      if (!take(b, target)) return core::status::io_error;
      b = target;
    }
    return core::status::ok;
  }

  std::vector<std::uint8_t>& mem_;
  std::size_t budget_ = 0;
  bool armed_ = false;
  bool dead_ = false;
  std::uint8_t mask_ = 0;
  std::size_t ops_ = 0;
  std::uint32_t bit_sets_ = 0;
};

// Deterministic learning over every region of the state space, so that
// the table is full (almost every entry non-zero) and differs per seed.
void train(core::paper_controller& c, std::uint32_t seed, int steps) {
  test::learn_randomly(c, seed, steps, {.stream = 5, .min_mm = 100, .span_mm = 5000, .bump_one_in = 16});
}

int nonzero_entries(const core::paper_controller& c) {
  int n = 0;
  for (std::uint16_t s = 0; s < core::paper_controller::state_count; ++s)
    for (std::uint8_t a = 0; a < core::action_count; ++a) n += c.value(s, static_cast<core::action>(a)).raw != 0 ? 1 : 0;
  return n;
}

core::paper_controller g_old, g_new, g_boot;
std::array<std::uint8_t, paper_store::image_bytes> g_scratch;

core::result<std::uint32_t> save(paper_store& s, const core::paper_controller& c) {
  return s.save(c, g_scratch.data(), g_scratch.size(), nullptr, nullptr);
}

}  // namespace

TEST_CASE("a power cut at every byte of a full-table save, with the byte in flight torn, keeps the old table and "
          "the next save works", "[persist][flash]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  torn_nor f{mem};
  g_old.reset();
  train(g_old, 11, 20000);
  const int full = nonzero_entries(g_old);
  CHECK(full >= 240);  // of 65 x 4: a full table, not a few rows
  {
    paper_store s{f, 0, 1};
    REQUIRE(save(s, g_old).value() == 1);  // slot 0
    REQUIRE(save(s, g_old).value() == 2);  // slot 1: the next save erases and programs slot 0
  }
  g_new.reset();
  train(g_new, 11, 20000);  // the same learning as g_old, then more
  train(g_new, 12, 3000);
  const std::uint32_t old_crc = g_old.table_crc(), new_crc = g_new.table_crc();
  REQUIRE(old_crc != new_crc);
  const std::vector<std::uint8_t> before = mem;

  const std::size_t ops0 = f.ops();
  {
    paper_store s{f, 0, 1};
    REQUIRE(save(s, g_new).value() == 3);
  }
  const std::size_t total = f.ops() - ops0;
  REQUIRE(total == sector + paper_store::image_bytes);  // every erased byte, then every image byte

  const std::uint8_t masks[] = {0x00, 0xFF, 0x5A, 0xA5};
  std::size_t cuts = 0, bad_boot = 0, bad_next = 0, torn_but_new = 0;
  for (std::uint8_t mask : masks) {
    for (std::size_t k = 0; k < total; ++k) {
      mem = before;
      torn_nor g{mem};
      {
        paper_store s{g, 0, 1};
        g.cut_after(k, mask);
        const auto r = save(s, g_new);
        if (r.ok()) ++bad_boot;  // a cut save must report the failure
      }
      ++cuts;
      g.restore();  // reboot
      paper_store boot{g, 0, 1};
      g_boot.reset();
      const auto gen = boot.load(g_boot);
      // The old table, or (when the torn byte happened to get its final
      // value: the last byte of the image) the complete new one.
      const bool old_ok = gen.ok() && gen.value() == 2 && g_boot.table_crc() == old_crc &&
                          g_boot.rho_raw() == g_old.rho_raw();
      const bool new_ok = gen.ok() && gen.value() == 3 && g_boot.table_crc() == new_crc;
      if (!old_ok && !new_ok) {
        ++bad_boot;
        continue;
      }
      if (new_ok) ++torn_but_new;
      // The next save, on the half-erased or half-programmed slot, works
      // and a second reboot takes it.
      const auto next = save(boot, g_new);
      paper_store again{g, 0, 1};
      g_boot.reset();
      const auto gen2 = again.load(g_boot);
      const std::uint32_t want = gen.value() + 1;
      if (!next.ok() || next.value() != want || !gen2.ok() || gen2.value() != want || g_boot.table_crc() != new_crc) {
        ++bad_next;
      }
    }
  }
  std::printf("flash power cuts: %zu cuts (%zu byte operations per save x %zu torn-byte patterns, %d of 260 table "
              "entries non-zero): %zu booted the old table, %zu the new one (last byte torn into its final value), "
              "%zu bad boots, %zu failed next saves\n",
              cuts, total, sizeof masks, full, cuts - bad_boot - torn_but_new, torn_but_new, bad_boot, bad_next);
  CHECK(torn_but_new <= sizeof masks);  // only a cut at the very last byte can complete the image
  CHECK(bad_boot == 0);
  CHECK(bad_next == 0);
  CHECK(f.bit_sets() == 0);
}

TEST_CASE("a power cut in the very first save leaves no image, and the retry is generation 1", "[persist][flash]") {
  g_new.reset();
  train(g_new, 21, 2000);
  for (const std::uint8_t fill : {std::uint8_t{0xFF}, std::uint8_t{0x00}}) {  // erased, or factory garbage
    std::size_t bad = 0, n = 0;
    for (std::size_t k = 0; k < sector + paper_store::image_bytes; k += 7) {
      std::vector<std::uint8_t> mem(sector * sectors, fill);
      torn_nor g{mem};
      {
        paper_store s{g, 0, 1};
        g.cut_after(k, 0x3C);
        if (save(s, g_new).ok()) ++bad;
      }
      g.restore();
      paper_store boot{g, 0, 1};
      g_boot.reset();
      train(g_boot, 99, 10);
      const std::uint32_t untouched = g_boot.table_crc();
      if (boot.load(g_boot).error() != core::status::not_found || g_boot.table_crc() != untouched) ++bad;
      const auto r = save(boot, g_new);
      if (!r.ok() || r.value() != 1) ++bad;
      g_boot.reset();
      if (!boot.load(g_boot).ok() || g_boot.table_crc() != g_new.table_crc()) ++bad;
      ++n;
    }
    INFO("fill " << int{fill} << ", " << n << " cuts");
    CHECK(bad == 0);
  }
}

TEST_CASE("cuts in several saves in a row never lose the last completed save", "[persist][flash]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  torn_nor f{mem};
  core::rng_stream rng{77, 1};
  g_old.reset();
  train(g_old, 31, 3000);
  std::uint32_t good_gen = 0, good_crc = 0;
  {
    paper_store s{f, 0, 1};
    good_gen = save(s, g_old).value();
    good_crc = g_old.table_crc();
  }
  std::size_t bad = 0, cut_saves = 0, done_saves = 0;
  for (int round = 0; round < 300; ++round) {
    train(g_old, static_cast<std::uint32_t>(100 + round), 20);
    const bool cut = rng.next() % 3u != 0;  // two saves in three are cut
    {
      paper_store s{f, 0, 1};
      if (cut) f.cut_after(rng.next() % (sector + paper_store::image_bytes), static_cast<std::uint8_t>(rng.next()));
      const auto r = save(s, g_old);
      if (cut && r.ok()) ++bad;
      if (!cut) {
        if (!r.ok() || r.value() != good_gen + 1) ++bad;
        good_gen = r.value_or(good_gen);
        good_crc = g_old.table_crc();
      }
    }
    (cut ? cut_saves : done_saves) += 1;
    f.restore();
    paper_store boot{f, 0, 1};
    g_boot.reset();
    const auto gen = boot.load(g_boot);
    if (!gen.ok() || gen.value() != good_gen || g_boot.table_crc() != good_crc) ++bad;
  }
  INFO(cut_saves << " cut saves, " << done_saves << " completed");
  CHECK(cut_saves > 150);
  CHECK(bad == 0);
  CHECK(f.bit_sets() == 0);
}

TEST_CASE("the save after generation 2^32-1 is newer at boot (serial-number order)", "[persist][flash]") {
  std::vector<std::uint8_t> mem(sector * sectors, 0xFF);
  torn_nor f{mem};
  g_old.reset();
  train(g_old, 41, 1000);
  // A slot image stamped with the last generation (rprime export-table
  // --generation 4294967295), flashed into slot 0.
  const auto n = core::save_image(g_old, 0xFFFFFFFFu, g_scratch.data(), g_scratch.size());
  REQUIRE(n.ok());
  REQUIRE(f.program(0, g_scratch.data(), n.value()) == core::status::ok);
  paper_store s{f, 0, 1};
  REQUIRE(s.best().value() == 0);
  g_new.reset();
  train(g_new, 42, 1000);
  const auto r = save(s, g_new);
  REQUIRE(r.ok());
  CHECK(r.value() == 0);  // wrapped
  CHECK(s.best().value() == 1);
  g_boot.reset();
  REQUIRE(s.load(g_boot).ok());
  CHECK(g_boot.table_crc() == g_new.table_crc());
  // ... and the one after that goes back to slot 0 as generation 1.
  train(g_new, 43, 100);
  CHECK(save(s, g_new).value() == 1);
  CHECK(s.best().value() == 0);
  CHECK(paper_store::newer(0, 0xFFFFFFFFu));
  CHECK_FALSE(paper_store::newer(0xFFFFFFFFu, 0));
  CHECK_FALSE(paper_store::newer(5, 5));
  CHECK(paper_store::newer(3, 2));
}
