// Builds consistent sensor sets from the robot's per-cycle frames (sonar_a,
// sonar_b, sonar_c and bump, one 8-bit cycle counter).
//
// The rule: a set is only ever made from the four frames of one cycle,
// received within one period (assembler_config::period_ms) of the first of
// them. A partial set older than that is abandoned (incomplete), never
// completed. Cycle order is modulo 256: c is `k` cycles after p when
// (uint8)(c - p) == k.
// - A frame of the last completed cycle, or of one up to stale_window
//   cycles before it, is stale (a late or repeated frame): dropped, and the
//   set being built is kept.
// - Any other cycle differing from the set being built abandons that set
//   (incomplete) and starts one for the new cycle: a counter that jumps,
//   ahead or back, is a new epoch, never a reason to wait for it.
// run() counts consecutive sets whose cycles advanced by 1..stale_window:
// a jump restarts it at 1, reset() at 0.
// Freestanding, no heap. Not ISR-safe.
#pragma once

#include <cstdint>

#include "rprime/can/messages.hpp"
#include "rprime/core/action.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::can {

// One complete sensor cycle: all sonar frames and the bump frame.
struct sensor_set {
  std::uint8_t cycle = 0;  // the cycle counter all its frames carried
  std::uint16_t range_mm[core::sonar_count]{};  // disc ranges, mm
  std::uint8_t valid_mask = 0;  // bit i: disc i had an echo
  bump_msg bump{};  // the cycle's bump frame

  // Contact as hal::bump reports it: bumper or stalled wheel, per side.
  [[nodiscard]] constexpr hal::bump_state bump_state() const {
    return {bump.bump_left || bump.stall_left, bump.bump_right || bump.stall_right};
  }
};

// Timing of a sensor_assembler.
struct assembler_config {
  hal::millis period_ms = 100;  // the robot's cycle: a set's frames arrive within this of its first
  std::uint8_t stale_window = 8;  // cycles behind the last set that count as late frames (1..127)
};

// Collects the frames of one sensor cycle into a sensor_set. No heap.
class sensor_assembler {
 public:
  // An assembler with the given limits; no cycle seen yet.
  explicit sensor_assembler(const assembler_config& cfg = {}) : cfg_(cfg) {}

  // Feeds one frame of the robot's cycle, received at `now_ms`; counts
  // stale frames and incomplete sets in `rx`.
  // Returns: true when this frame completed a set (latest() holds it).
  bool feed(const sonar_msg& m, hal::millis now_ms, rx_counters& rx);
  // Same, for the bump frame.
  bool feed(const bump_msg& m, hal::millis now_ms, rx_counters& rx);

  // The most recent complete set. pre: a feed() returned true since reset().
  [[nodiscard]] const sensor_set& latest() const { return latest_; }
  // true once a set was completed since reset().
  [[nodiscard]] bool has_set() const { return have_last_; }
  // Consecutive sets, up to latest(), whose cycles advanced (see above).
  [[nodiscard]] std::uint32_t run() const { return run_; }

  // Forgets all history, so the next cycle counter is accepted whatever it
  // is (use after a link loss: the robot may have restarted).
  void reset();

 private:
  static constexpr std::uint8_t all_parts = 0x0F;  // bits 0..2 sonar_a/b/c, bit 3 bump
  // Returns: false if a frame of cycle `c` and part bit `part` must be dropped.
  bool admit(std::uint8_t c, std::uint8_t part, hal::millis now_ms, rx_counters& rx);
  bool complete_if_done();

  assembler_config cfg_;
  sensor_set latest_{};
  sensor_set partial_{};
  hal::millis partial_ms_ = 0;  // when partial_'s first frame arrived
  std::uint32_t run_ = 0;
  std::uint8_t parts_ = 0;  // parts of partial_ received
  std::uint8_t last_cycle_ = 0;
  bool have_last_ = false;
  bool building_ = false;
};

}  // namespace rprime::can
