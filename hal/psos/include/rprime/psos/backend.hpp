// The HAL over a PSOS robot: hal::sonar (the encoder's seven channels from
// the robot's ring, per the profile's signal_discs), hal::bump (the wheel
// stall bits, or odometry that does not move while driven) and hal::motor
// (VEL + RVEL), all backed by one psos::client; psos::robot bundles them as
// a hal::robot. No heap.
#pragma once

#include <cstdint>

#include "rprime/hal/bump.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/sonar.hpp"
#include "rprime/psos/client.hpp"

namespace rprime::psos {

// hal::sonar over a client: channel k (0 left, 1..5 front, 6 right) is
// the nearest latest range of the profile's signal_discs[k] (a Pioneer 1:
// disc k itself; a P3-DX: disc 0, 1, 2, the nearer of 3 and 4, 5, 6, 7).
class sonar final : public hal::sonar {
 public:
  // Over client `c`, which must outlive it.
  explicit sonar(const client& c) : client_(c) {}

 private:
  // Always signal_channels (7).
  std::uint8_t do_channel_count() const override;
  // Returns: the nearest latest range of the channel's discs (valid), aged
  // by its oldest disc on the client's clock; unread() (age_ms hal::never)
  // until a SIP of this session carried every disc of the channel (a
  // Pioneer SIP carries a few discs: the first full sweep takes several
  // SIPs); link_down while the client is not connected; unsupported while
  // the robot reports its motors disabled (client::motors_enabled()), so
  // that nothing learns from a robot that cannot move.
  core::result<hal::sonar_reading> do_read(std::uint8_t channel) override;
  const client& client_;
};

// hal::bump over a client: the SIP's wheel stall bits.
class bump final : public hal::bump {
 public:
  // Over client `c`, which must outlive it.
  explicit bump(const client& c) : client_(c) {}

 private:
  // Returns: the stall bits of the latest SIP (false before the first),
  // both set while client::odometry_stalled(); link_down while not
  // connected; unsupported while the motors are reported disabled.
  core::result<hal::bump_state> do_read() override;
  const client& client_;
};

// Clamps to the profile's TransVelMax / RotVelMax (Pioneer 1: 400 mm/s,
// 100 deg/s) and sends VEL then RVEL on every call.
class motor final : public hal::motor {
 public:
  // Over client `c`, which must outlive it.
  explicit motor(client& c) : client_(c) {}

 private:
  // Returns: ok; link_down when not connected (nothing is sent);
  // would_block if the transmit buffer is full.
  core::status do_set_velocity(hal::velocity cmd) override;
  // VEL 0 + RVEL 0 when connected. After a link loss the client already
  // sent its one stop, so this sends nothing and returns link_down.
  core::status do_stop() override;
  client& client_;
};

// A client and its three HAL faces as a hal::robot: sonar() is the
// psos::sonar, bump() the stall bits, motor() VEL/RVEL. poll() runs the
// client (client::poll) and reports each new valid SIP as a new cycle;
// link_up() is client::connected(); flush() drains the client's transmit
// queue; close() sends the stop and CLOSE (client::close) and flushes.
class robot final : public hal::robot {
 public:
  // A client on `stream` timed by `clock` (both must outlive it); call link().start().
  robot(hal::byte_stream& stream, const hal::clock& clock, const client_config& cfg = {})
      : clock_(clock), client_(stream, clock, cfg) {}
  robot(const robot&) = delete;
  robot& operator=(const robot&) = delete;
  ~robot() override = default;

  // The PSOS client: start(), close(), state, stats.
  psos::client& link() { return client_; }
  // The same, read-only.
  [[nodiscard]] const psos::client& link() const { return client_; }

 private:
  hal::sonar& do_sonar() override { return sonar_; }
  hal::bump& do_bump() override { return bump_; }
  hal::motor& do_motor() override { return motor_; }
  const hal::clock& do_clock() const override { return clock_; }
  hal::poll_result do_poll() override;
  bool do_link_up() const override { return client_.connected(); }
  core::status do_flush(hal::millis within_ms) override;
  core::status do_close(hal::millis flush_ms) override;

  const hal::clock& clock_;
  client client_;
  psos::sonar sonar_{client_};
  psos::bump bump_{client_};
  psos::motor motor_{client_};
  std::uint32_t seen_sips_ = 0;  // client::sip_seq() at the last reported cycle
};

}  // namespace rprime::psos
