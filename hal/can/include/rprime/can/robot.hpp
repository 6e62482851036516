// The controller's end of the CAN link, as a hal::robot: hal::sonar,
// hal::bump and hal::motor over the rprime message set on any
// hal::can_port, with link supervision and the controller heartbeat.
// Poll-driven, no heap, no threads; every timeout runs on the hal::clock.
// Not ISR-safe: use from one context.
//
// Call poll() (or receive(), or wait_sensors()) at least once per control
// period: it drains the port, assembles sensor sets, sends the heartbeat
// and runs the supervision. poll() and wait_sensors() report each complete
// set that arrives while the link is up once (sets of a link recovering
// from a loss are not cycles to act on). The HAL reads return the latest
// complete set and never touch the port.
//
// Link supervision: the link is up from the first complete sensor set until
// no complete set has arrived for link_timeout_ms (default 300). Going down
// sends a stop frame (reason link_lost) and a zero motor command, counts a
// link loss, and from then on sonar/bump reads return link_down and
// set_velocity sends nothing and returns link_down. After a loss the link
// comes back only with recover_sets (default 3) consecutive sets of
// advancing cycles (sensor_assembler::run()): a robot re-sending one old
// set never drives again.
//
// The controller_status heartbeat goes out every status_period_ms, on its
// own schedule: wait_sensors() never sleeps past its due time.
#pragma once

#include <cstdint>

#include "rprime/can/messages.hpp"
#include "rprime/can/sensor_assembler.hpp"
#include "rprime/core/ring.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/can_port.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/robot_parts.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::can {

// Supervision and clamping settings of a can::robot.
struct link_config {
  hal::millis link_timeout_ms = 300;   // no complete sensor set for this long: link down
  hal::millis status_period_ms = 100;  // controller_status heartbeat period
  hal::millis sensor_period_ms = 100;  // the robot's cycle: one set's frames arrive within this
  std::uint8_t recover_sets = 3;       // advancing sets that bring the link back after a loss (>= 1)
  std::int16_t max_v_mm_s = 400;       // set_velocity clamps |v| to this (Pioneer 1)
  std::int16_t max_omega_deg_s = 100;  // ... and |omega| to this
};

// Running totals of a can::robot since construction.
struct link_stats {
  rx_counters rx{};                    // every frame received, by what became of it
  std::uint32_t sensor_sets = 0;       // complete sets assembled
  std::uint32_t robot_status = 0;      // robot_status frames received
  std::uint32_t link_ups = 0;  // times the link came up
  std::uint32_t link_losses = 0;  // times it went down
  std::uint32_t motor_frames = 0;      // motor_cmd frames sent
  std::uint32_t stop_frames = 0;       // stop frames sent
  std::uint32_t status_frames = 0;     // controller_status frames sent
  std::uint32_t tx_failures = 0;       // port send() errors
  std::uint32_t port_errors = 0;       // port poll() errors
  core::status last_port_error = core::status::ok;  // the latest send/poll error
};

// The controller's end of the CAN message set: assembles sensor sets,
// supervises the link, sends motor commands, stops and heartbeats, and
// exposes the robot as a hal::robot: sonar() the discs of the latest set
// (every disc of a complete set reported: valid when it had an echo, aged
// since the set arrived, never unread(); link_down before the first set),
// bump() its contact flags, motor() motor_cmd/stop frames (clamped to
// link_config). link_up() is true while complete sets arrive within
// link_timeout_ms; close() sends a stop frame (reason shutdown). No heap.
class robot final : public hal::robot_parts<robot> {
 public:
  static constexpr std::size_t rx_capacity = 32;  // frames drained per port poll

  // On `port`, timed by `clock` (both must outlive it).
  robot(hal::can_port& port, const hal::clock& clock, const link_config& cfg = {});
  robot(const robot&) = delete;
  robot& operator=(const robot&) = delete;
  ~robot() override = default;

  // Receives what the port has (waiting at most timeout_ms for the first
  // frame), then runs the supervision and the heartbeat.
  // Returns: ok; the port's poll error (bus_error when the interface is
  // down, io_error) - supervision still ran.
  core::status receive(hal::millis timeout_ms = 0);

  // Receives until a complete sensor set not yet reported arrives while
  // the link is up, at most timeout_ms by the clock.
  // Returns: its cycle counter; timeout; link_down when the link is down
  // after the wait; the port's error.
  core::result<std::uint8_t> wait_sensors(hal::millis timeout_ms);

  // The latest complete set and when it arrived. pre: has_sensors().
  [[nodiscard]] bool has_sensors() const { return asm_.has_set(); }
  // The latest complete sensor set. pre: has_sensors().
  [[nodiscard]] const sensor_set& sensors() const { return asm_.latest(); }
  // When it arrived, by the clock.
  [[nodiscard]] hal::millis sensors_ms() const { return set_ms_; }
  // The robot's latest heartbeat; meaningful once stats().robot_status > 0.
  [[nodiscard]] const status_msg& robot_status() const { return robot_status_; }
  // Totals since construction.
  [[nodiscard]] const link_stats& stats() const { return stats_; }
  // The settings in use.
  [[nodiscard]] const link_config& config() const { return cfg_; }

  // Commands an action in the robot's own action profile.
  // Returns: ok; link_down (nothing sent); the port's send error.
  core::status send_action(core::action a);
  // Sends a stop frame (best effort, also when the link is down).
  core::status send_stop(stop_reason why);

 private:
  friend struct hal::part_access;

  // core::sonar_count discs.
  std::uint8_t sonar_channel_count() const { return core::sonar_count; }
  // The disc's range in the latest set (valid when it had an echo), aged
  // since the set arrived; link_down while the link is down.
  core::result<hal::sonar_reading> sonar_read(std::uint8_t channel);
  // The latest set's contact flags; link_down while the link is down.
  core::result<hal::bump_state> bump_read();
  // A motor_cmd frame of `cmd` clamped to link_config, tagged with the
  // latest set's cycle. Returns: ok; link_down (nothing sent); the port's
  // send error.
  core::status motor_set_velocity(hal::velocity cmd);
  // A stop frame (reason commanded), also when the link is down.
  core::status motor_stop() { return send_stop(stop_reason::commanded); }
  // The clock it was built with.
  const hal::clock& robot_clock() const { return clock_; }

  // receive(0); a new cycle is a set not yet reported, while up.
  hal::poll_result do_poll() override;
  bool do_link_up() const override { return up_; }
  core::status do_close(hal::millis flush_ms) override;

  void handle(const hal::can_frame& f, hal::millis now);
  void supervise(hal::millis now);
  core::status send_frame(const core::result<hal::can_frame>& f);

  hal::can_port& port_;
  const hal::clock& clock_;
  link_config cfg_;
  core::fixed_ring<hal::can_frame, rx_capacity> rx_{};
  sensor_assembler asm_;
  status_msg robot_status_{};
  link_stats stats_{};
  hal::millis set_ms_ = 0;
  hal::millis next_status_ms_ = 0;
  std::uint32_t reported_sets_ = 0;  // stats_.sensor_sets when a set was last reported (poll, wait_sensors)
  std::uint8_t status_seq_ = 0;
  bool up_ = false;
};

}  // namespace rprime::can
