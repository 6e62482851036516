#include "rprime/psos/backend.hpp"

namespace rprime::psos {
namespace {

std::int16_t clamp16(std::int16_t v, std::int16_t limit) {
  if (v > limit) return limit;
  if (v < -limit) return static_cast<std::int16_t>(-limit);
  return v;
}

}  // namespace

std::uint8_t sonar::do_channel_count() const {
  const std::uint8_t n = client_.profile().sonar_count;
  return n < client::max_discs ? n : static_cast<std::uint8_t>(client::max_discs);
}

result<hal::sonar_reading> sonar::do_read(std::uint8_t channel) {
  if (!client_.connected()) return status::link_down;
  hal::sonar_reading r;
  hal::millis stamp = 0;
  if (!client_.disc(channel, r.range_mm, stamp)) {
    r.age_ms = hal::never;  // no SIP carried this disc since the connect
    return r;
  }
  r.valid = true;
  r.age_ms = hal::elapsed_ms(stamp, client_.clock().now_ms());
  return r;
}

result<hal::bump_state> bump::do_read() {
  if (!client_.connected()) return status::link_down;
  if (client_.sip_seq() == 0) return hal::bump_state{};
  const sip& s = client_.latest_sip();
  return hal::bump_state{s.stall_left, s.stall_right};
}

status motor::do_set_velocity(hal::velocity cmd) {
  const robot_profile& p = client_.profile();
  return client_.send_velocity(clamp16(cmd.v_mm_s, p.max_vel_mm_s), clamp16(cmd.omega_deg_s, p.max_rot_deg_s));
}

status motor::do_stop() { return client_.send_stop(); }

}  // namespace rprime::psos
