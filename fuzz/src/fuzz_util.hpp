// Shared helpers of the fuzz targets (fuzz/*.cpp): invariant checks that
// abort (so libFuzzer records the input as a crash), and the "script"
// input format of the stateful targets.
//
// Script format (psos_client, psos_server, can_link): a sequence of records,
// each starting with a tag byte T:
//   0x00..0x7F  the next T + 1 bytes (1..128) are delivered to the target
//               (bytes on the stream, or 12-byte CAN records), then it is
//               polled;
//   0x80..0xEF  the clock advances by (T - 0x7F) x 5 ms (5..560 ms), then
//               the target is polled;
//   0xF0..0xFF  a target-specific action (see each target); actions read
//               their arguments from the following bytes.
// A truncated record at the end delivers what is left. Captures convert to
// this format with fuzz/tools/make_corpus.py.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace rprime::fuzz {

// Aborts with `what` when `ok` is false: an invariant of the code under
// test is broken (libFuzzer saves the input as a crash).
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

// true when RPRIME_FUZZ_TRACE is set: targets then print what an input
// did (to check that seeds reach deep states; run a target on one file).
inline bool tracing() {
  static const bool on = std::getenv("RPRIME_FUZZ_TRACE") != nullptr;
  return on;
}

// Reads the script records of one input.
class script {
 public:
  script(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  // What the next record is.
  enum class kind : std::uint8_t { bytes, advance, action, end };
  struct record {
    kind k = kind::end;
    const std::uint8_t* data = nullptr;  // kind::bytes: the bytes
    std::size_t size = 0;                // kind::bytes: how many
    std::uint32_t advance_ms = 0;        // kind::advance
    std::uint8_t action = 0;             // kind::action: 0..15
  };

  // The next record (kind::end when the input is used up).
  record next() {
    record r;
    if (p_ >= end_) return r;
    const std::uint8_t t = *p_++;
    if (t < 0x80) {
      const std::size_t want = std::size_t{t} + 1;
      const std::size_t left = static_cast<std::size_t>(end_ - p_);
      r.k = kind::bytes;
      r.data = p_;
      r.size = want < left ? want : left;
      p_ += r.size;
    } else if (t < 0xF0) {
      r.k = kind::advance;
      r.advance_ms = std::uint32_t{t - 0x7Fu} * 5u;
    } else {
      r.k = kind::action;
      r.action = static_cast<std::uint8_t>(t - 0xF0);
    }
    return r;
  }

  // An argument byte of an action (0 when the input is used up).
  std::uint8_t u8() { return p_ < end_ ? *p_++ : 0; }
  // A little-endian 16-bit argument.
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (std::uint16_t{u8()} << 8));
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace rprime::fuzz
