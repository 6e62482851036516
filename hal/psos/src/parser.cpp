#include "rprime/psos/parser.hpp"

namespace rprime::psos {

bool parser::feed(std::uint8_t b) {
  ++stats_.bytes;
  switch (state_) {
    case state::hunt0:
      if (b == header0) {
        state_ = state::hunt1;
      } else {
        ++stats_.junk_bytes;
      }
      return false;
    case state::hunt1:
      if (b == header1) {
        state_ = state::count;
      } else if (b != header0) {  // FA FA FB: the second FA may start the header
        stats_.junk_bytes += 2;
        state_ = state::hunt0;
      } else {
        ++stats_.junk_bytes;
      }
      return false;
    case state::count:
      if (b < min_count) {
        ++stats_.count_too_small;
        state_ = state::hunt0;
      } else if (b > max_count) {
        ++stats_.count_too_large;
        state_ = b == header0 ? state::hunt1 : state::hunt0;
      } else {
        size_ = b;
        got_ = 0;
        state_ = state::body;
      }
      return false;
    case state::body:
      buf_[got_++] = b;
      if (got_ < size_) return false;
      state_ = state::hunt0;
      {
        const std::uint16_t want = checksum(buf_.data(), size_ - 2);
        const std::uint16_t have = static_cast<std::uint16_t>((buf_[size_ - 2] << 8) | buf_[size_ - 1]);
        if (want != have) {
          ++stats_.bad_checksum;
          return false;
        }
      }
      ++stats_.packets;
      return true;
  }
  return false;
}

}  // namespace rprime::psos
