// A HAL-side safety supervisor between a controller's drive commands and
// the motors: it never lets the robot drive forward into something it has
// just bumped.
//
// Rule: a velocity command with v_mm_s > 0 is replaced by `replacement`
// (default: the backward velocity of reflex_config::actions) when both hold at the
// time of the command:
//   - the front reading is "nearest": the smallest fresh, valid range of the
//     front discs (front_mask; Pioneer 1: discs 1..5, the paper encoder's
//     front) is below nearest_mm (default 450 mm, the encoder's
//     nearest/near boundary);
//   - a bump was "just seen": some bump read through this supervisor
//     reported contact at most hold_ms (default 1000 ms, ten 100 ms control
//     periods) before the command, by hal::clock.
// Invalid readings (unread discs among them), readings older than
// max_age_ms, and missing discs count as far (never nearest), as in the
// encoder; the control loop's stop policy is what keeps an unread front
// disc from being driven on. Spins, backward and stop pass
// unchanged.
//
// It never holds the robot where every override fails (a wall behind, a
// box ahead: backward is blocked, and spinning in contact keeps the bump
// set, so "just seen" never expires). An override has failed when the next
// bump read through the supervisor still reports contact. After a failed
// override, forward is replaced by a spin instead of backward: away from
// the nearer side (the smaller of the fresh, valid left_mask and
// right_mask readings; left on a tie), the same direction until a bump
// read reports no contact. After max_failed_overrides failed overrides in
// a row the supervisor lets commands through unchanged (counted as
// released) until a bump read reports no contact; then it is armed again,
// with backward first. The controller is not told: it learns from the action it
// chose. Off unless the caller routes its HAL through it; the paper's
// reproduction never does.
//
// Use: construct over the real sonar, bump, motor and clock, and give the
// control loop sonar(), bump() and motor() instead of the real ones; give
// it the loop's action profile (reflex_config::actions), whose backward and
// spins it substitutes. Its three faces are hal::sonar_part,
// hal::bump_part and hal::motor_part over its own hooks (sonar_read,
// bump_read, motor_set_velocity, ...: hal/robot_parts.hpp), private bases
// reached only through sonar(), bump() and motor(). Not ISR-safe; one
// context. No heap.
#pragma once

#include <cstdint>

#include "rprime/control/action_profile.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot_parts.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::control {

// Supervisor settings.
struct reflex_config {
  std::uint16_t nearest_mm = 450;     // front range below this is "nearest", mm
  hal::millis hold_ms = 1000;         // a bump seen at most this long ago is "just seen"
  hal::millis max_age_ms = 300;       // older sonar readings count as far
  std::uint16_t front_mask = 0x3E;    // bit i: disc i is a front disc (discs 1..5)
  bool replace_with_backward = true;  // true: actions.backward; false: `replacement`
  hal::velocity replacement{0, 0};    // used when !replace_with_backward
  std::uint16_t left_mask = 0x07;     // bit i: disc i looks left (Pioneer 1: discs 0..2)
  std::uint16_t right_mask = 0x70;    // bit i: disc i looks right (discs 4..6)
  // Failed overrides in a row before commands pass unchanged (60: a full
  // turn at the Pioneer's 60 deg/s spin and 100 ms periods).
  std::uint32_t max_failed_overrides = 60;
  action_profile actions{};  // the robot's action velocities: backward and the spins replace forward
};

// Totals since construction.
struct reflex_counters {
  std::uint32_t commands = 0;     // velocity commands seen
  std::uint32_t overrides = 0;    // forward commands replaced
  std::uint32_t bump_reads = 0;   // bump reads that reported contact
  std::uint32_t failed_overrides = 0;  // overrides after which the next bump read still reported contact
  std::uint32_t escape_spins = 0;  // overrides that were a spin (after a failed one)
  std::uint32_t released = 0;  // forward commands let through because overrides kept failing
};

// The supervisor: sonar(), bump() and motor() are the gated HAL.
class safety_reflex : private hal::sonar_part<safety_reflex>,
                      private hal::bump_part<safety_reflex>,
                      private hal::motor_part<safety_reflex> {
 public:
  // Over the real HAL objects, which must outlive the supervisor.
  safety_reflex(hal::sonar& s, hal::bump& b, hal::motor& m, const hal::clock& clk, reflex_config cfg = {});
  ~safety_reflex() override = default;
  safety_reflex(const safety_reflex&) = delete;
  safety_reflex& operator=(const safety_reflex&) = delete;
  safety_reflex(safety_reflex&&) = delete;
  safety_reflex& operator=(safety_reflex&&) = delete;

  // The supervised sonar (records the front readings): give it to the control loop.
  [[nodiscard]] hal::sonar& sonar() { return *this; }
  // The supervised bump sensor (records contact times).
  [[nodiscard]] hal::bump& bump() { return *this; }
  // The gated motor: forward is replaced while blocking().
  [[nodiscard]] hal::motor& motor() { return *this; }

  // Returns: true when a forward command issued now would be replaced.
  [[nodiscard]] bool blocking() const;
  // Smallest fresh valid front range, mm (0xFFFF when none).
  [[nodiscard]] std::uint16_t front_mm() const;
  // Smallest fresh valid range of the discs in `mask`, mm (0xFFFF when none).
  [[nodiscard]] std::uint16_t nearest_mm(std::uint16_t mask) const;
  // Totals since construction.
  [[nodiscard]] const reflex_counters& counters() const { return counters_; }
  // The settings in use.
  [[nodiscard]] const reflex_config& config() const { return config_; }

 private:
  static constexpr std::uint8_t max_channels = 16;

  friend struct hal::part_access;

  // The faces' hooks (hal/robot_parts.hpp): the real sonar's channel count.
  std::uint8_t sonar_channel_count() const;
  // The real sonar's reading of `channel`, recorded for front_mm().
  core::result<hal::sonar_reading> sonar_read(std::uint8_t channel);
  // The real bump's state, recorded (contact time, failed override).
  core::result<hal::bump_state> bump_read();
  // `cmd`, or its replacement while blocking(), to the real motor.
  core::status motor_set_velocity(hal::velocity cmd);
  // The real motor's stop.
  core::status motor_stop();

  hal::sonar* real_sonar_;
  hal::bump* real_bump_;
  hal::motor* real_motor_;
  const hal::clock* clock_;
  reflex_config config_;
  std::uint16_t range_mm_[max_channels]{};
  bool usable_[max_channels]{};
  hal::millis read_at_[max_channels]{};
  bool bump_seen_ = false;
  hal::millis bump_at_ = 0;
  bool override_pending_ = false;  // an override awaits the next bump read
  std::uint32_t failed_in_row_ = 0;  // failed overrides since contact last ended
  std::int8_t escape_ = 0;  // +1 spin left, -1 spin right, 0 none chosen
  reflex_counters counters_{};
};

}  // namespace rprime::control
