// Sonar ring interface: N discs, each with its latest range, a validity flag
// and the age of that reading (or "unread": no reading since the link came up).
#pragma once

#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::hal {

// sonar_reading::age_ms of a disc that has not reported since the link came
// up (the backend has no reading of it yet): valid is false, range_mm 0.
inline constexpr millis never = 0xFFFFFFFFu;

// One disc's latest reading.
struct sonar_reading {
  std::uint16_t range_mm = 0;  // distance to the nearest echo, mm; 0..65535
  bool valid = false;          // false: no echo, the disc failed, or unread (age_ms == never)
  millis age_ms = 0;           // time since this reading was taken, by hal::clock; never: unread

  // true when the disc has not reported since the link came up: no reading
  // exists, so there is nothing to drive on (unlike "no echo", which says
  // the space in front of the disc is clear). A backend reports it as
  // {range_mm 0, valid false, age_ms never}; no real reading of an invalid
  // disc is 2^32 - 1 ms (~49.7 days) old.
  [[nodiscard]] constexpr bool unread() const { return !valid && age_ms == never; }
};

// The range-sensor ring a backend implements (do_channel_count, do_read).
class sonar {
 public:
  virtual ~sonar() = default;

  // Number of discs. Constant for the lifetime of the object.
  [[nodiscard]] std::uint8_t channel_count() const { return do_channel_count(); }

  // Latest reading of disc `channel` (Pioneer 1: 0 = left ... 6 = right).
  // Non-blocking; not ISR-safe.
  // Returns: the reading (valid may be false; unread() before the disc's
  // first reading since the link came up); out_of_range if
  // channel >= channel_count(); link_down if the backend has lost its robot.
  [[nodiscard]] core::result<sonar_reading> read(std::uint8_t channel) {
    if (channel >= channel_count()) return core::status::out_of_range;
    return do_read(channel);
  }

 private:
  virtual std::uint8_t do_channel_count() const = 0;
  virtual core::result<sonar_reading> do_read(std::uint8_t channel) = 0;
};

}  // namespace rprime::hal
