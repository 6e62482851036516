// Sonar ring interface: N discs, each with its latest range, a validity flag
// and the age of that reading.
#pragma once

#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::hal {

// One disc's latest reading.
struct sonar_reading {
  std::uint16_t range_mm = 0;  // distance to the nearest echo, mm; 0..65535
  bool valid = false;          // false: never read, no echo, or the disc failed
  millis age_ms = 0;           // time since this reading was taken, by hal::clock
};

// The range-sensor ring a backend implements (do_channel_count, do_read).
class sonar {
 public:
  virtual ~sonar() = default;

  // Number of discs. Constant for the lifetime of the object.
  [[nodiscard]] std::uint8_t channel_count() const { return do_channel_count(); }

  // Latest reading of disc `channel` (Pioneer 1: 0 = left ... 6 = right).
  // Non-blocking; not ISR-safe.
  // Returns: the reading (valid may be false); out_of_range if
  // channel >= channel_count(); link_down if the backend has lost its robot.
  [[nodiscard]] result<sonar_reading> read(std::uint8_t channel) {
    if (channel >= channel_count()) return status::out_of_range;
    return do_read(channel);
  }

 private:
  virtual std::uint8_t do_channel_count() const = 0;
  virtual result<sonar_reading> do_read(std::uint8_t channel) = 0;
};

}  // namespace rprime::hal
