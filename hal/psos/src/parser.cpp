#include "rprime/psos/parser.hpp"

namespace rprime::psos {

bool parser::feed(std::uint8_t b) {
  ++stats_.bytes;
  if (rp_ == rn_) return step(b);
  if (rn_ == replay_.size()) {  // cannot happen (rescans shrink); stay safe
    ++stats_.junk_bytes;
    ++rp_;
  }
  if (rp_ > 0) {  // compact
    for (std::size_t i = rp_; i < rn_; ++i) replay_[i - rp_] = replay_[i];
    rn_ -= rp_;
    rp_ = 0;
  }
  replay_[rn_++] = b;
  return drain();
}

bool parser::drain() {
  while (rp_ < rn_) {
    if (step(replay_[rp_++])) return true;
  }
  rp_ = rn_ = 0;
  return false;
}

// The rejected packet's count byte and body may hold the start of the next
// packet: replay them from their first FA, ahead of any bytes still queued.
void parser::rescan() {
  std::uint8_t bytes[max_count + 1];
  bytes[0] = static_cast<std::uint8_t>(size_);
  for (std::size_t i = 0; i < size_; ++i) bytes[1 + i] = buf_[i];
  std::size_t first = 0;
  while (first <= size_ && bytes[first] != header0) ++first;
  if (first > size_) return;
  const std::size_t n = size_ + 1 - first;
  const std::size_t rest = rn_ - rp_;
  if (n + rest > replay_.size()) return;  // cannot happen: rescans shrink
  for (std::size_t i = rest; i > 0; --i) replay_[n + i - 1] = replay_[rp_ + i - 1];
  for (std::size_t i = 0; i < n; ++i) replay_[i] = bytes[first + i];
  rp_ = 0;
  rn_ = n + rest;
}

bool parser::step(std::uint8_t b) {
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
          rescan();
          return false;
        }
      }
      ++stats_.packets;
      return true;
  }
  return false;
}

}  // namespace rprime::psos
