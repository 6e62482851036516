#include "rprime/psos/backend.hpp"

namespace rprime::psos {
namespace {

std::int16_t clamp16(std::int16_t v, std::int16_t limit) {
  if (v > limit) return limit;
  if (v < -limit) return static_cast<std::int16_t>(-limit);
  return v;
}

}  // namespace

std::uint8_t sonar::do_channel_count() const { return static_cast<std::uint8_t>(signal_channels); }

core::result<hal::sonar_reading> sonar::do_read(std::uint8_t channel) {
  if (!client_.connected()) return core::status::link_down;
  if (!client_.motors_enabled()) return core::status::unsupported;
  hal::sonar_reading r;
  const std::uint16_t discs = client_.profile().signal_discs[channel];
  const hal::millis now = client_.clock().now_ms();
  bool any = false;
  for (std::uint8_t d = 0; d < client::max_discs; ++d) {
    if ((discs & (1u << d)) == 0) continue;
    std::uint16_t mm = 0;
    hal::millis stamp = 0;
    if (!client_.disc(d, mm, stamp)) return hal::sonar_reading{0, false, hal::never};  // a disc not carried since the connect
    const hal::millis age = hal::elapsed_ms(stamp, now);
    if (!any || mm < r.range_mm) r.range_mm = mm;
    if (!any || age > r.age_ms) r.age_ms = age;
    any = true;
  }
  if (!any) return hal::sonar_reading{0, false, hal::never};  // a profile channel with no disc: never driven on
  r.valid = true;
  return r;
}

core::result<hal::bump_state> bump::do_read() {
  if (!client_.connected()) return core::status::link_down;
  if (!client_.motors_enabled()) return core::status::unsupported;
  if (client_.sip_seq() == 0) return hal::bump_state{};
  const sip& s = client_.latest_sip();
  const bool stalled = client_.odometry_stalled();
  return hal::bump_state{s.stall_left || stalled, s.stall_right || stalled};
}

core::status motor::do_set_velocity(hal::velocity cmd) {
  const robot_profile& p = client_.profile();
  return client_.send_velocity(clamp16(cmd.v_mm_s, p.max_vel_mm_s), clamp16(cmd.omega_deg_s, p.max_rot_deg_s));
}

core::status motor::do_stop() { return client_.send_stop(); }

hal::poll_result robot::do_poll() {
  const poll_events ev = client_.poll();
  hal::poll_result r;
  r.connected = ev.connected;
  r.link_lost = ev.link_lost;
  const std::uint32_t seq = client_.sip_seq();
  r.new_cycle = seq != seen_sips_;
  seen_sips_ = seq;
  return r;
}

core::status robot::do_flush(hal::millis within_ms) {
  const hal::millis deadline = clock_.now_ms() + within_ms;
  for (;;) {
    const core::status s = client_.flush();
    if (s != core::status::ok) return s;
    if (client_.tx_pending() == 0) return core::status::ok;
    if (hal::reached(clock_.now_ms(), deadline)) return core::status::timeout;
  }
}

core::status robot::do_close(hal::millis flush_ms) {
  (void)client_.close();
  return do_flush(flush_ms);
}

}  // namespace rprime::psos
