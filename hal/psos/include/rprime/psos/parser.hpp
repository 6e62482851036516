// Byte-at-a-time PSOS packet parser. It hunts for FA FB, rejects counts
// outside 3..200 and bad checksums, and counts every rejection. After a bad
// checksum it rescans the rejected bytes for the next FA FB, so a dropped
// or inserted byte costs one packet, not two. No heap; ~600 bytes of
// buffers. Not ISR-safe (feed from one context).
//
// Use: if (p.feed(b)) use(p.packet()); while (p.next()) use(p.packet());
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "rprime/psos/packet.hpp"

namespace rprime::psos {

// Running totals of a parser; every dropped byte or packet is counted.
struct parser_stats {
  std::uint32_t bytes = 0;          // every byte fed
  std::uint32_t packets = 0;        // packets with a good checksum
  std::uint32_t junk_bytes = 0;     // bytes skipped while hunting for FA FB
  std::uint32_t count_too_small = 0;  // count byte < 3
  std::uint32_t count_too_large = 0;  // count byte > max_count
  std::uint32_t bad_checksum = 0;  // checksum mismatch (the parser rescans for the next header)
  // Total rejected packets (junk bytes are not packets).
  [[nodiscard]] constexpr std::uint32_t rejected() const {
    return count_too_small + count_too_large + bad_checksum;
  }
};

// The PSOS packet parser: bytes in, checksum-verified packets out. No heap.
class parser {
 public:
  // Consumes one byte. Returns: true when it completed a packet with a good
  // checksum; packet() then describes it until the next feed()/next()/reset().
  bool feed(std::uint8_t b);
  // Completes further packets from bytes already fed (a rescan can hold
  // more than one). Returns: true with packet() set; false when none is left.
  bool next() { return drain(); }

  // The last completed packet. pre: the last feed() returned true.
  [[nodiscard]] packet_view packet() const { return {buf_[0], buf_.data() + 1, size_ >= 3 ? size_ - 3u : 0u}; }

  // Drops any partial packet and goes back to hunting (stats are kept).
  void reset() {
    state_ = state::hunt0;
    rp_ = rn_ = 0;
  }
  // Totals since construction or clear_stats().
  [[nodiscard]] const parser_stats& stats() const { return stats_; }
  // Zeroes the totals.
  void clear_stats() { stats_ = {}; }

 private:
  enum class state : std::uint8_t { hunt0, hunt1, count, body };
  bool step(std::uint8_t b);
  bool drain();
  void rescan();
  static constexpr std::size_t replay_capacity = std::size_t{2} * (std::size_t{max_count} + 1);
  std::array<std::uint8_t, replay_capacity> replay_{};  // bytes to run through step() again
  std::size_t rp_ = 0;  // next replay byte
  std::size_t rn_ = 0;  // end of replay bytes
  std::array<std::uint8_t, max_count> buf_{};  // type, data, checksum hi, lo
  std::size_t size_ = 0;                       // count byte of the packet in buf_
  std::size_t got_ = 0;
  state state_ = state::hunt0;
  parser_stats stats_{};
};

}  // namespace rprime::psos
