// The monotonic millisecond clock. Every timeout in rprime is measured on a
// hal::clock, so tests inject time (fakes::manual_clock) instead of sleeping.
#pragma once

#include <cstdint>

namespace rprime::hal {

// Milliseconds since an arbitrary epoch. Wraps after 2^32 ms (~49.7 days):
// compare times only through elapsed_ms(), never with < on raw values.
using millis = std::uint32_t;

// Time from `from` to `to`, correct across one wrap. pre: the true interval
// is shorter than 2^32 ms.
constexpr millis elapsed_ms(millis from, millis to) { return static_cast<millis>(to - from); }

// true when `deadline` is at or before `now` (wrap-safe, horizon 2^31 ms).
constexpr bool reached(millis now, millis deadline) {
  return static_cast<std::int32_t>(now - deadline) >= 0;
}

// The monotonic millisecond clock a target implements (do_now_ms).
class clock {
 public:
  virtual ~clock() = default;
  // Monotonic: never goes backwards (modulo the 2^32 wrap). ISR-safe in every
  // rprime backend. Resolution: 1 ms or better.
  [[nodiscard]] millis now_ms() const { return do_now_ms(); }

 private:
  virtual millis do_now_ms() const = 0;
};

}  // namespace rprime::hal
