// NOR flash as the policy store sees it: equal sectors, erase sets a
// sector to 0xFF, programming can only clear bits (a programmed byte
// becomes old & new), and the array is memory-mapped for reading (as the
// internal flash of every Cortex-M part is).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"

namespace rprime::store {

// A NOR flash device a target implements (see above). Not ISR-safe.
class nor_flash {
 public:
  virtual ~nor_flash() = default;

  // Bytes per sector (erase unit). Constant.
  [[nodiscard]] std::size_t sector_size() const { return do_sector_size(); }
  // Sectors on the device. Constant.
  [[nodiscard]] std::size_t sector_count() const { return do_sector_count(); }

  // Sets every byte of `sector` to 0xFF. Blocks the CPU for the whole
  // erase on real parts (tens of ms): command the motors to stop first.
  // Returns: ok; out_of_range if sector >= sector_count(); io_error if the
  // device failed (or lost power) part-way.
  core::status erase(std::size_t sector) {
    if (sector >= sector_count()) return core::status::out_of_range;
    return do_erase(sector);
  }

  // Programs data[0, n) at byte `offset`: each byte becomes old & data[i].
  // Returns: ok; out_of_range if [offset, offset + n) leaves the device;
  // io_error if the device failed (or lost power) part-way.
  core::status program(std::size_t offset, const std::uint8_t* data, std::size_t n) {
    if (offset > size() || n > size() - offset) return core::status::out_of_range;
    if (n == 0) return core::status::ok;
    return do_program(offset, data, n);
  }

  // The bytes at `offset` (memory-mapped), valid until the next erase or
  // program. Returns nullptr if offset >= size().
  [[nodiscard]] const std::uint8_t* map(std::size_t offset) const {
    return offset < size() ? do_map(offset) : nullptr;
  }

  // Bytes on the device.
  [[nodiscard]] std::size_t size() const { return sector_size() * sector_count(); }

 private:
  virtual std::size_t do_sector_size() const = 0;
  virtual std::size_t do_sector_count() const = 0;
  virtual core::status do_erase(std::size_t sector) = 0;
  virtual core::status do_program(std::size_t offset, const std::uint8_t* data, std::size_t n) = 0;
  virtual const std::uint8_t* do_map(std::size_t offset) const = 0;
};

// A RAM-backed NOR flash with NOR semantics and a power-cut hook, for the
// host tests and the QEMU firmware (where it stands in for the part's
// flash). Every erased or programmed byte is one "byte operation";
// cut_power_after(k) lets exactly k more happen, then the device is dead:
// every later erase/program does nothing and returns io_error until
// restore_power(). Memory is the caller's (sector_size * sector_count
// bytes), e.g. a linker-placed region on the target.
class nor_flash_fake final : public nor_flash {
 public:
  // Over memory[0, sector_size * sector_count), which must outlive it.
  nor_flash_fake(std::uint8_t* memory, std::size_t sector_size, std::size_t sector_count)
      : mem_(memory), sector_size_(sector_size), sector_count_(sector_count) {}

  // The next k byte operations succeed, the (k+1)-th and later fail.
  void cut_power_after(std::size_t k) {
    budget_ = k;
    cut_armed_ = true;
  }
  // Disarms the cut; the device works again.
  void restore_power() {
    cut_armed_ = false;
    dead_ = false;
  }
  // true once a cut has happened (until restore_power()).
  [[nodiscard]] bool power_lost() const { return dead_; }

  // Byte operations done since construction (erase: sector_size each).
  [[nodiscard]] std::size_t byte_ops() const { return ops_; }
  // Sector erases since construction.
  [[nodiscard]] std::uint32_t erases() const { return erases_; }
  // Programmed bytes that asked to set a bit that was 0 (NOR cannot: the
  // byte keeps old & new). Non-zero means the caller skipped an erase.
  [[nodiscard]] std::uint32_t bit_set_attempts() const { return bit_set_attempts_; }

 private:
  std::size_t do_sector_size() const override { return sector_size_; }
  std::size_t do_sector_count() const override { return sector_count_; }
  core::status do_erase(std::size_t sector) override;
  core::status do_program(std::size_t offset, const std::uint8_t* data, std::size_t n) override;
  const std::uint8_t* do_map(std::size_t offset) const override { return mem_ + offset; }
  bool take_op();

  std::uint8_t* mem_;
  std::size_t sector_size_;
  std::size_t sector_count_;
  std::size_t budget_ = 0;
  bool cut_armed_ = false;
  bool dead_ = false;
  std::size_t ops_ = 0;
  std::uint32_t erases_ = 0;
  std::uint32_t bit_set_attempts_ = 0;
};

}  // namespace rprime::store
