// Two-slot persistence of the learned table in NOR flash. Each slot is one
// sector holding a CRC'd policy image (core/policy_image.hpp) with a
// generation counter. On boot the valid image with the highest generation
// wins; a save always writes the OTHER slot (erase, program, verify) with
// generation + 1, so a power cut at any byte leaves the previous image
// intact and selectable: a save either happened completely or not at all.
//
// Generations compare in serial-number arithmetic (RFC 1982): b is newer
// than a when (int32)(b - a) > 0, so the save after generation 2^32 - 1
// (which `rprime export-table --generation` can stamp) is generation 0 and
// still wins. The two slots' generations differ by 1 after any save, far
// inside that window.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "rprime/core/controller.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/core/status.hpp"
#include "rprime/store/nor_flash.hpp"

namespace rprime::store {

// What one slot holds.
struct slot_state {
  core::status check = core::status::not_found;  // ok when the slot holds a valid image for this encoder
  std::uint32_t generation = 0;      // meaningful when check == ok
};

// Save totals since construction.
struct store_stats {
  std::uint32_t saves = 0;         // completed and verified
  std::uint32_t failed_saves = 0;  // erase/program/verify failed (the other slot is untouched)
};

// The unit flash slots are sized in (a NOR program page), bytes.
inline constexpr std::size_t slot_page_bytes = 256;
// Bytes of the flash slot for a controller of `state_count` table rows: its
// largest policy image (version 2: header + table + CRC) rounded up to
// slot_page_bytes. The firmware's slots and `rprime export-table`'s
// default follow it (1280 for the paper's 65 states, 3328 for 195).
constexpr std::size_t slot_bytes_for(std::uint16_t state_count) {
  const std::size_t image = core::image_header_size_v2 + std::size_t{state_count} * core::action_count * 4 + 4;
  return (image + slot_page_bytes - 1) / slot_page_bytes * slot_page_bytes;
}
template <class Encoder>
// The flash slot bytes for controllers over Encoder (slot_bytes_for).
inline constexpr std::size_t slot_bytes = slot_bytes_for(Encoder::state_count);

template <class C, class Encoder>
// A controller whose table a policy_store<Encoder> keeps: an agent (table,
// ρ, configuration) over an Encoder (core::controller<Encoder, T>,
// core::roaming_controller).
concept stored_controller = std::is_base_of_v<core::agent, C> && std::is_same_v<typename C::encoder_type, Encoder> &&
                            requires(const C& c) { c.encoder().fuzzy().config(); };

// Called before each erase: stop the motors and flush the command out,
// because the erase stalls the CPU.
using before_erase_fn = void (*)(void* ctx);

template <class Encoder>
// The two-slot store of controller<Encoder> tables on a nor_flash (see above).
class policy_store {
 public:
  static constexpr std::size_t image_bytes = core::image_size<Encoder>();  // bytes of a version-1 (paper) image
  static constexpr std::size_t image_bytes_max = core::image_size_max<Encoder>();  // the largest image (version 2)

  // Slots are sectors `sector_a` and `sector_b` of `flash`.
  // pre: distinct sectors, each at least image_bytes long (see valid()).
  policy_store(nor_flash& flash, std::size_t sector_a, std::size_t sector_b)
      : flash_(flash), sector_{sector_a, sector_b} {}

  // Returns: ok; invalid_argument if the slots are equal, out of range or
  // smaller than an image.
  [[nodiscard]] core::status valid() const {
    if (sector_[0] == sector_[1]) return core::status::invalid_argument;
    if (sector_[0] >= flash_.sector_count() || sector_[1] >= flash_.sector_count()) return core::status::invalid_argument;
    if (flash_.sector_size() < image_bytes) return core::status::invalid_argument;
    return core::status::ok;
  }

  // What slot 0 or 1 holds. pre: slot < 2.
  [[nodiscard]] slot_state inspect(std::uint8_t slot) const {
    const std::uint8_t* p = flash_.map(sector_[slot] * flash_.sector_size());
    if (p == nullptr) return {core::status::out_of_range, 0};
    const auto info = core::inspect_image<Encoder>(p, flash_.sector_size());
    if (!info.ok()) return {info.error(), 0};
    return {core::status::ok, info.value().generation};
  }

  // true when generation `b` is newer than `a` (serial-number order).
  [[nodiscard]] static constexpr bool newer(std::uint32_t b, std::uint32_t a) {
    return b != a && static_cast<std::uint32_t>(b - a) < 0x80000000u;
  }

  // Returns: the slot (0 or 1) with the valid image of the newest
  // generation (slot 0 on a tie); not_found if neither is valid.
  [[nodiscard]] core::result<std::uint8_t> best() const {
    const slot_state a = inspect(0);
    const slot_state b = inspect(1);
    if (a.check != core::status::ok && b.check != core::status::ok) return core::status::not_found;
    if (a.check != core::status::ok) return std::uint8_t{1};
    if (b.check != core::status::ok) return std::uint8_t{0};
    return newer(b.generation, a.generation) ? std::uint8_t{1} : std::uint8_t{0};
  }

  // Loads the best slot into c (table and ρ; see core::load_image).
  // Returns: its generation; not_found if no slot is valid (c untouched).
  template <stored_controller<Encoder> C>
  core::result<std::uint32_t> load(C& c) const {
    const auto slot = best();
    if (!slot.ok()) return slot.error();
    const std::uint8_t* p = flash_.map(sector_[slot.value()] * flash_.sector_size());
    const core::status s = core::detail::load_image(c, p, flash_.sector_size(), Encoder::id);
    if (s != core::status::ok) return s;
    return inspect(slot.value()).generation;
  }

  // Saves c into the slot not holding the best image, generation = best + 1
  // (modulo 2^32; 1 when none is valid): before_erase(ctx), erase, program, verify.
  // `scratch` holds the serialised image: core::image_size_for(c.config())
  // bytes at least (image_bytes for paper configurations, at most
  // image_bytes_max for the variants' version-2 images).
  // Returns: the new generation; invalid_argument if scratch is too small;
  // out_of_range if the image does not fit a sector; the flash's error, or
  // corrupt if the read-back does not verify (the previous image is
  // untouched in every failure case).
  template <stored_controller<Encoder> C>
  core::result<std::uint32_t> save(const C& c, std::uint8_t* scratch, std::size_t scratch_size,
                             before_erase_fn before_erase, void* ctx) {
    const std::size_t needed = core::image_size_for(c.config(), Encoder::state_count);
    if (scratch == nullptr || scratch_size < needed) return core::status::invalid_argument;
    if (needed > flash_.sector_size()) return core::status::out_of_range;
    const target_slot t = next_slot();
    const auto n = core::detail::save_image(c, c.encoder().fuzzy().config(), Encoder::id, t.generation, scratch,
                                            scratch_size);
    if (!n.ok()) return n.error();
    if (before_erase != nullptr) before_erase(ctx);
    core::status s = flash_.erase(sector_[t.slot]);
    if (s == core::status::ok) s = flash_.program(sector_[t.slot] * flash_.sector_size(), scratch, n.value());
    return finish(t, s);
  }

  // The same save without a scratch buffer: after before_erase(ctx) and the
  // erase, the image is programmed in chunks as core::save_image_stream
  // builds it (core::image_chunk_bytes of stack), so the caller needs no
  // image-sized RAM. A failure part way leaves that slot invalid and the
  // other (the previous image) untouched, as above.
  // Returns: the new generation; out_of_range if the image does not fit a
  // sector (nothing erased); the flash's error, or corrupt if the read-back
  // does not verify.
  template <stored_controller<Encoder> C>
  core::result<std::uint32_t> save(const C& c, before_erase_fn before_erase, void* ctx) {
    if (core::image_size_for(c.config(), Encoder::state_count) > flash_.sector_size()) return core::status::out_of_range;
    const target_slot t = next_slot();
    if (before_erase != nullptr) before_erase(ctx);
    core::status s = flash_.erase(sector_[t.slot]);
    if (s == core::status::ok) {
      program_ctx p{flash_, sector_[t.slot] * flash_.sector_size()};
      const auto n = core::detail::save_image_stream(c, c.encoder().fuzzy().config(), Encoder::id, t.generation,
                                                     &program_chunk, &p);
      if (!n.ok()) s = n.error();
    }
    return finish(t, s);
  }

  // Save totals.
  [[nodiscard]] const store_stats& stats() const { return stats_; }

 private:
  struct target_slot {
    std::uint8_t slot;
    std::uint32_t generation;
  };
  struct program_ctx {
    nor_flash& flash;
    std::size_t base;
  };
  // The slot a save writes (not the best one) and its generation (best + 1, or 1).
  target_slot next_slot() const {
    const auto current = best();
    if (!current.ok()) return {0, 1};
    return {static_cast<std::uint8_t>(current.value() == 0 ? 1 : 0), inspect(current.value()).generation + 1};
  }
  static core::status program_chunk(void* ctx, std::size_t offset, const std::uint8_t* data, std::size_t n) {
    auto& p = *static_cast<program_ctx*>(ctx);
    return p.flash.program(p.base + offset, data, n);
  }
  // Verifies the written slot and counts the save.
  core::result<std::uint32_t> finish(const target_slot& t, core::status s) {
    if (s == core::status::ok) {
      const slot_state check = inspect(t.slot);
      if (check.check != core::status::ok || check.generation != t.generation) s = core::status::corrupt;
    }
    if (s != core::status::ok) {
      ++stats_.failed_saves;
      return s;
    }
    ++stats_.saves;
    return t.generation;
  }

  nor_flash& flash_;
  std::size_t sector_[2];
  store_stats stats_{};
};

}  // namespace rprime::store
