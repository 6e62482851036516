// Builds consistent sensor sets from the robot's per-cycle frames (sonar_a,
// sonar_b, sonar_c and bump, one 8-bit cycle counter). A set is used only
// when all four frames of one cycle arrived; frames of older or repeated
// cycles are stale; a cycle abandoned for a newer one is incomplete.
// Cycle order is modulo 256: c is newer than p when (int8)(c - p) > 0.
// Freestanding, no heap. Not ISR-safe.
#pragma once

#include <cstdint>

#include "rprime/can/messages.hpp"
#include "rprime/core/action.hpp"
#include "rprime/hal/bump.hpp"

namespace rprime::can {

// One complete sensor cycle: all sonar frames and the bump frame.
struct sensor_set {
  std::uint8_t cycle = 0;  // the cycle counter all its frames carried
  std::uint16_t range_mm[sonar_count]{};  // disc ranges, mm
  std::uint8_t valid_mask = 0;  // bit i: disc i had an echo
  bump_msg bump{};  // the cycle's bump frame

  // Contact as hal::bump reports it: bumper or stalled wheel, per side.
  [[nodiscard]] constexpr hal::bump_state bump_state() const {
    return {bump.bump_left || bump.stall_left, bump.bump_right || bump.stall_right};
  }
};

// Collects the frames of one sensor cycle into a sensor_set. No heap.
class sensor_assembler {
 public:
  // Feeds one frame of the robot's cycle; counts stale frames and
  // incomplete sets in `rx`.
  // Returns: true when this frame completed a set (latest() holds it).
  bool feed(const sonar_msg& m, rx_counters& rx);
  // Same, for the bump frame.
  bool feed(const bump_msg& m, rx_counters& rx);

  // The most recent complete set. pre: a feed() returned true since reset().
  [[nodiscard]] const sensor_set& latest() const { return latest_; }
  // true once a set was completed since reset().
  [[nodiscard]] bool has_set() const { return have_last_; }

  // Forgets all history, so the next cycle counter is accepted whatever it
  // is (use after a link loss: the robot may have restarted).
  void reset();

 private:
  static constexpr std::uint8_t all_parts = 0x0F;  // bits 0..2 sonar_a/b/c, bit 3 bump
  // Returns: false if a frame of cycle `c` and part bit `part` must be dropped.
  bool admit(std::uint8_t c, std::uint8_t part, rx_counters& rx);
  bool complete_if_done();

  sensor_set latest_{};
  sensor_set partial_{};
  std::uint8_t parts_ = 0;  // parts of partial_ received
  std::uint8_t last_cycle_ = 0;
  bool have_last_ = false;
  bool building_ = false;
};

}  // namespace rprime::can
