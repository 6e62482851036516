// The HAL over a PSOS robot: psos::robot is one psos::client as a
// hal::robot, its sonar (the encoder's seven channels from the robot's
// ring, per the profile's signal_discs), bump (the wheel stall bits, or
// odometry that does not move while driven) and motor (VEL + RVEL). No heap.
#pragma once

#include <cstdint>

#include "rprime/hal/bump.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/robot_parts.hpp"
#include "rprime/hal/sonar.hpp"
#include "rprime/psos/client.hpp"

namespace rprime::psos {

// A psos::client as a hal::robot.
//
// sonar(): channel k (0 left, 1..5 front, 6 right) is the nearest latest
// range of the profile's signal_discs[k] (a Pioneer 1: disc k itself; a
// P3-DX: disc 0, 1, 2, the nearer of 3 and 4, 5, 6, 7), signal_channels (7)
// channels. bump(): the SIP's wheel stall bits. motor(): VEL then RVEL on
// every call, clamped to the profile's TransVelMax / RotVelMax (Pioneer 1:
// 400 mm/s, 100 deg/s). clock(): the clock it was built with (the client's).
//
// poll() runs the client (client::poll) and reports each new valid SIP as
// a new cycle; link_up() is client::connected(); flush() drains the
// client's transmit queue; close() sends the stop and CLOSE (client::close)
// and flushes. No heap.
class robot final : public hal::robot_parts<robot> {
 public:
  // A client on `stream` timed by `clock` (both must outlive it); call link().start().
  robot(hal::byte_stream& stream, const hal::clock& clock, const client_config& cfg = {})
      : client_(stream, clock, cfg) {}
  robot(const robot&) = delete;
  robot& operator=(const robot&) = delete;
  ~robot() override = default;

  // The PSOS client: start(), close(), state, stats.
  psos::client& link() { return client_; }
  // The same, read-only.
  [[nodiscard]] const psos::client& link() const { return client_; }

 private:
  friend struct hal::part_access;

  // Always signal_channels (7).
  std::uint8_t sonar_channel_count() const { return static_cast<std::uint8_t>(signal_channels); }
  // Returns: the nearest latest range of the channel's discs (valid), aged
  // by its oldest disc on the client's clock; unread() (age_ms hal::never)
  // until a SIP of this session carried every disc of the channel (a
  // Pioneer SIP carries a few discs: the first full sweep takes several
  // SIPs); link_down while the client is not connected; unsupported while
  // the robot reports its motors disabled (client::motors_enabled()), so
  // that nothing learns from a robot that cannot move.
  core::result<hal::sonar_reading> sonar_read(std::uint8_t channel);
  // Returns: the stall bits of the latest SIP (false before the first),
  // both set while client::odometry_stalled(); link_down while not
  // connected; unsupported while the motors are reported disabled.
  core::result<hal::bump_state> bump_read();
  // Returns: ok; link_down when not connected (nothing is sent);
  // would_block if the transmit buffer is full.
  core::status motor_set_velocity(hal::velocity cmd);
  // VEL 0 + RVEL 0 when connected. After a link loss the client already
  // sent its one stop, so this sends nothing and returns link_down.
  core::status motor_stop() { return client_.send_stop(); }
  // The client's clock.
  const hal::clock& robot_clock() const { return client_.clock(); }

  hal::poll_result do_poll() override;
  bool do_link_up() const override { return client_.connected(); }
  core::status do_flush(hal::millis within_ms) override;
  core::status do_close(hal::millis flush_ms) override;

  client client_;
  std::uint32_t seen_sips_ = 0;  // client::sip_seq() at the last reported cycle
};

// The parts' behaviour is defined in this header so that each part's
// virtual function (hal::robot_parts) is this code, not a call to it: the
// firmware pays nothing for the adapter.

namespace detail {
// v limited to [-limit, limit]. pre: limit >= 0.
constexpr std::int16_t clamp16(std::int16_t v, std::int16_t limit) {
  if (v > limit) return limit;
  if (v < -limit) return static_cast<std::int16_t>(-limit);
  return v;
}
}  // namespace detail

inline core::result<hal::sonar_reading> robot::sonar_read(std::uint8_t channel) {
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

inline core::result<hal::bump_state> robot::bump_read() {
  if (!client_.connected()) return core::status::link_down;
  if (!client_.motors_enabled()) return core::status::unsupported;
  if (client_.sip_seq() == 0) return hal::bump_state{};
  const sip& s = client_.latest_sip();
  const bool stalled = client_.odometry_stalled();
  return hal::bump_state{s.stall_left || stalled, s.stall_right || stalled};
}

inline core::status robot::motor_set_velocity(hal::velocity cmd) {
  const robot_profile& p = client_.profile();
  return client_.send_velocity(detail::clamp16(cmd.v_mm_s, p.max_vel_mm_s), detail::clamp16(cmd.omega_deg_s, p.max_rot_deg_s));
}

}  // namespace rprime::psos
