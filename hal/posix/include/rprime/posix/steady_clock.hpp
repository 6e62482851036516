// hal::clock over std::chrono::steady_clock (host / embedded Linux), and a
// clock that runs `factor` times faster than its base, for accelerated
// simulation.
#pragma once

#include <chrono>
#include <cstdint>

#include "rprime/hal/clock.hpp"

namespace rprime::posix {

// hal::clock over std::chrono::steady_clock: ms since construction. Thread-safe.
class steady_clock final : public hal::clock {
 public:
  steady_clock() : start_(std::chrono::steady_clock::now()) {}

 private:
  hal::millis do_now_ms() const override {
    const auto d = std::chrono::steady_clock::now() - start_;
    return static_cast<hal::millis>(std::chrono::duration_cast<std::chrono::milliseconds>(d).count());
  }
  std::chrono::steady_clock::time_point start_;
};

// now = base.now x factor (factor > 0; e.g. 10 = ten times faster).
class scaled_clock final : public hal::clock {
 public:
  // Starts at 0 now; `base` must outlive it. pre: factor > 0.
  scaled_clock(const hal::clock& base, double factor) : base_(base), factor_(factor), origin_(base.now_ms()) {}

 private:
  hal::millis do_now_ms() const override {
    const double t = static_cast<double>(hal::elapsed_ms(origin_, base_.now_ms())) * factor_;
    return static_cast<hal::millis>(static_cast<std::uint64_t>(t));
  }
  const hal::clock& base_;
  double factor_;
  hal::millis origin_;
};

}  // namespace rprime::posix
