// A robot as one object: its sonar ring, contact sensor, motor and clock,
// and the link that carries them, with one way to learn that a new sensor
// cycle has arrived. Every backend is one (psos::robot over a PSOS byte
// stream, can::robot over a CAN port, sim::sim_hal in-process), so the
// loop "poll, on a new cycle tick, flush" is written once
// (control::robot_loop) for every program and every robot.
#pragma once

#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::hal {

// What one robot::poll() found.
struct poll_result {
  bool new_cycle = false;  // a sensor cycle newer than the last one reported has arrived
  bool connected = false;  // the link came up (or back) during this poll
  bool link_lost = false;  // the link went down during this poll (the backend has stopped the motors)
};

// The robot a backend implements (the do_* functions). Not ISR-safe; use
// from one context.
class robot {
 public:
  virtual ~robot() = default;

  // The sonar ring.
  [[nodiscard]] hal::sonar& sonar() { return do_sonar(); }
  // The contact sensor.
  [[nodiscard]] hal::bump& bump() { return do_bump(); }
  // The drive (velocities only).
  [[nodiscard]] hal::motor& motor() { return do_motor(); }
  // The clock the backend times its link and readings by.
  [[nodiscard]] const hal::clock& clock() const { return do_clock(); }

  // Receives what the link has, runs its timers and sends what is queued.
  // Never blocks. Call at least once per control period (PSOS: every
  // ~20 ms). Each sensor cycle (a PSOS SIP, a complete CAN sensor set, a
  // simulator period) is reported as new_cycle by exactly one poll.
  poll_result poll() { return do_poll(); }

  // true while the robot is talking (its sensor cycles arrive in time).
  [[nodiscard]] bool link_up() const { return do_link_up(); }

  // Writes queued commands: at least one attempt, then until nothing is
  // queued or `within_ms` has passed by clock().
  // Returns: ok when nothing is left queued; timeout when some is; the
  // transport's error.
  core::status flush(millis within_ms = 0) { return do_flush(within_ms); }

  // Ends the session: stops the motors and tells the robot (PSOS CLOSE,
  // a CAN stop frame), then flushes for up to `flush_ms`. Best effort,
  // also when the link is down. Returns: flush()'s status.
  core::status close(millis flush_ms = 200) { return do_close(flush_ms); }

 private:
  virtual hal::sonar& do_sonar() = 0;
  virtual hal::bump& do_bump() = 0;
  virtual hal::motor& do_motor() = 0;
  virtual const hal::clock& do_clock() const = 0;
  virtual poll_result do_poll() = 0;
  virtual bool do_link_up() const = 0;
  // Default: nothing is ever queued.
  virtual core::status do_flush(millis within_ms) {
    (void)within_ms;
    return core::status::ok;
  }
  virtual core::status do_close(millis flush_ms) = 0;
};

}  // namespace rprime::hal
