// rprime's HAL implemented for the Rover R7 (rover.hpp): the part of a port
// that is specific to the robot. Each class states how it maps the rover's
// units and numbering onto the HAL contracts (rprime/hal/*.hpp).
#pragma once

#include <cstdint>

#include "my_robot/rover.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/sonar.hpp"

namespace my_robot {

// hal::clock over the rover's 1 kHz tick counter: already milliseconds and
// wrapping at 2^32, exactly hal::millis. ISR-safe (one 32-bit register read).
class rover_clock final : public rprime::hal::clock {
 public:
  explicit rover_clock(const rover& r) : rover_(&r) {}

 private:
  rprime::hal::millis do_now_ms() const override { return rover_->ticks_ms(); }
  const rover* rover_;
};

// hal::sonar over the ring. HAL channel c (rprime's order: 0 = left,
// 1..5 = front from left to right, 6 = right) is rover transducer 6 - c,
// since the rover numbers clockwise from the right. Ranges: cm -> mm
// (x10); 0 cm ("no echo") -> valid = false. Age: now - the result's stamp.
class rover_sonar final : public rprime::hal::sonar {
 public:
  explicit rover_sonar(const rover& r) : rover_(&r) {}

 private:
  std::uint8_t do_channel_count() const override { return rover_sonar_count; }
  rprime::core::result<rprime::hal::sonar_reading> do_read(std::uint8_t channel) override;
  const rover* rover_;
};

// hal::bump over the two bumper switches (bit 0 left, bit 1 right).
class rover_bump final : public rprime::hal::bump {
 public:
  explicit rover_bump(const rover& r) : rover_(&r) {}

 private:
  rprime::core::result<rprime::hal::bump_state> do_read() override;
  const rover* rover_;
};

// hal::motor over the wheel registers. A body velocity (v mm/s, omega deg/s,
// positive = counter-clockwise) becomes wheel speeds
//   left = v - omega * pi/180 * track/2,  right = v + omega * pi/180 * track/2
// in integers (pi/180 * 150 mm ~= 2618/1000 mm per deg), each clamped to
// +-500 mm/s. Clamping: the wheel pair is scaled down together so that the
// turn radius is kept. Never fails (the rover has no link to lose).
class rover_motor final : public rprime::hal::motor {
 public:
  explicit rover_motor(rover& r) : rover_(&r) {}

 private:
  rprime::core::status do_set_velocity(rprime::hal::velocity cmd) override;
  rprime::core::status do_stop() override;
  rover* rover_;
};

// The wheel speeds rover_motor commands for `cmd` (exposed for tests).
struct wheel_speeds {
  std::int32_t left_mm_s = 0;
  std::int32_t right_mm_s = 0;
};
[[nodiscard]] wheel_speeds to_wheels(rprime::hal::velocity cmd);

}  // namespace my_robot
