// The single-slot hand-over from the stepping thread to the server's
// threads. The writer never waits: if a reader is copying the slot at that
// instant the new frame is dropped (counted) and the next one goes in. The
// readers copy the latest frame out; nothing queues, so a slow reader
// costs the writer nothing. Thread-safe: one writer, any number of readers.
#pragma once

#include <atomic>
#include <cstdint>

#include "rprime/view/snapshot.hpp"

namespace rprime::view {

// A single-slot, fixed-size mailbox of the latest snapshot.
class publisher {
 public:
  // Offers `s` (its seq is ignored). Returns true when it is now the
  // latest frame; false (dropped() + 1) when a reader held the slot.
  // Never blocks, never allocates.
  bool try_publish(const snapshot& s);

  // Copies the latest frame into `out` if its seq is newer than `after`.
  // Returns true when `out` was written. Spins (yielding) only while the
  // writer copies into the slot, a few hundred nanoseconds.
  bool read(snapshot& out, std::uint64_t after = 0) const;

  // Runs f(const snapshot&) on the slot while holding it (the writer drops
  // meanwhile). For tests and for serialising without a copy.
  template <class F>
  void with_latest(F&& f) const {
    lock();
    f(static_cast<const snapshot&>(slot_));
    unlock();
  }

  // Frames accepted so far (the latest frame's seq).
  [[nodiscard]] std::uint64_t published() const { return seq_.load(std::memory_order_acquire); }
  // Frames dropped because a reader held the slot.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  void lock() const;
  void unlock() const { busy_.clear(std::memory_order_release); }

  mutable std::atomic_flag busy_ = ATOMIC_FLAG_INIT;
  snapshot slot_{};
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

// At most one frame per `interval_ms` of real time: the stepping thread
// asks due() every step and fills a snapshot only when it says so.
class rate_gate {
 public:
  // One frame per `interval_ms` (50: 20 Hz).
  explicit rate_gate(std::uint32_t interval_ms = 50) : interval_ms_(interval_ms) {}
  // true (and the next frame is due interval_ms after now_ms) when a frame
  // is due at `now_ms` (a monotonic clock, ms). The first call is due.
  bool due(std::uint64_t now_ms) {
    if (started_ && now_ms < next_ms_) return false;
    started_ = true;
    next_ms_ = now_ms + interval_ms_;
    return true;
  }

 private:
  std::uint32_t interval_ms_;
  std::uint64_t next_ms_ = 0;
  bool started_ = false;
};

}  // namespace rprime::view
