#include "my_robot/rover_hal.hpp"

#include <cstdlib>

namespace my_robot {

using rprime::core::result;
using rprime::core::status;
namespace hal = rprime::hal;

result<hal::sonar_reading> rover_sonar::do_read(std::uint8_t channel) {
  // channel < channel_count() is checked by hal::sonar::read().
  const auto transducer = static_cast<std::uint8_t>(rover_sonar_count - 1 - channel);
  const std::uint16_t cm = rover_->sonar_range_cm(transducer);
  hal::sonar_reading r;
  r.valid = cm != 0;
  r.range_mm = static_cast<std::uint16_t>(cm > 6553 ? 65535 : cm * 10);
  r.age_ms = hal::elapsed_ms(rover_->sonar_stamp_ms(transducer), rover_->ticks_ms());
  return r;
}

result<hal::bump_state> rover_bump::do_read() {
  const std::uint8_t bits = rover_->bumper_bits();
  return hal::bump_state{(bits & 1u) != 0, (bits & 2u) != 0};
}

wheel_speeds to_wheels(hal::velocity cmd) {
  const std::int32_t turn = cmd.omega_deg_s * 2618 / 1000;  // mm/s at each wheel
  std::int32_t left = cmd.v_mm_s - turn;
  std::int32_t right = cmd.v_mm_s + turn;
  const std::int32_t peak = std::abs(left) > std::abs(right) ? std::abs(left) : std::abs(right);
  if (peak > rover_max_wheel_mm_s) {  // scale both: same curvature, slower
    left = left * rover_max_wheel_mm_s / peak;
    right = right * rover_max_wheel_mm_s / peak;
  }
  return {left, right};
}

status rover_motor::do_set_velocity(hal::velocity cmd) {
  const wheel_speeds w = to_wheels(cmd);
  rover_->set_wheel_speeds(w.left_mm_s, w.right_mm_s);
  return status::ok;
}

status rover_motor::do_stop() {
  rover_->set_wheel_speeds(0, 0);
  return status::ok;
}

}  // namespace my_robot
