#include "rprime/store/nor_flash.hpp"

namespace rprime::store {

bool nor_flash_fake::take_op() {
  if (dead_) return false;
  if (cut_armed_) {
    if (budget_ == 0) {
      dead_ = true;
      return false;
    }
    --budget_;
  }
  ++ops_;
  return true;
}

core::status nor_flash_fake::do_erase(std::size_t sector) {
  ++erases_;
  std::uint8_t* p = mem_ + sector * sector_size_;
  for (std::size_t i = 0; i < sector_size_; ++i) {
    if (!take_op()) return core::status::io_error;
    p[i] = 0xFF;
  }
  return core::status::ok;
}

core::status nor_flash_fake::do_program(std::size_t offset, const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!take_op()) return core::status::io_error;
    const std::uint8_t old = mem_[offset + i];
    if ((data[i] & ~old & 0xFFu) != 0) ++bit_set_attempts_;
    mem_[offset + i] = static_cast<std::uint8_t>(old & data[i]);
  }
  return core::status::ok;
}

}  // namespace rprime::store
