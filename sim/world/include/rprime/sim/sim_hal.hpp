// The in-process HAL backend: the simulator as a hal::robot (hal::sonar,
// hal::motor, hal::bump and a hal::clock), so the controller loop runs
// against the simulator unchanged.
//
// Time is the simulator's: the clock reads simulated milliseconds and only
// tick() moves it. tick() advances one control period with the velocity
// last commanded through motor(), then takes a fresh sonar scan (all discs
// at once; a reading's age is now - scan time). There is no link to wait
// on, so each poll() is the next control period: it calls tick() and
// reports a new cycle. Motor commands are clamped
// to the robot's limits. The robot's action velocities are
// sim.robot().actions (give them to the control loop's loop_config).
// Nothing here allocates after construction. Not thread-safe.
#pragma once

#include <cstdint>

#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/robot_parts.hpp"
#include "rprime/hal/sonar.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::sim {

// A simulator's time as a hal::clock: simulated milliseconds since reset.
class sim_clock final : public hal::clock {
 public:
  // Of `sim`, which must outlive it.
  explicit sim_clock(const simulator& sim) : sim_(&sim) {}

 private:
  hal::millis do_now_ms() const override { return sim_->clock_ms(); }
  const simulator* sim_;
};

// The simulator as a hal::robot, in-process: sonar() the last scan, motor()
// commands the simulated robot, bump() its contact state, clock() simulated
// time; poll() advances one control period (tick()) and reports it as a
// new cycle; link_up() is false while the injected fault is on (poll()
// reports link_lost once when it starts); close() stops the robot.
// Not thread-safe.
class sim_hal final : public hal::robot_parts<sim_hal> {
 public:
  // `sim` must outlive this object. Takes an initial scan.
  explicit sim_hal(simulator& sim);
  sim_hal(const sim_hal&) = delete;
  sim_hal& operator=(const sim_hal&) = delete;
  ~sim_hal() override = default;

  // Advances one control period (robot_config::control_period_ms) and
  // rescans. Returns what the simulator's advance() did.
  step_info tick();
  // Advances `dt` ms and rescans (for servers with their own cadence).
  step_info tick(hal::millis dt);

  // Re-reads the sonar after the caller moved the robot or reset the
  // simulator directly.
  void rescan();

  // Fault injection: while down, reads return link_down and motor commands
  // return link_down without reaching the robot (stop() still stops it).
  void set_link_down(bool down) { link_down_ = down; }
  // true while the injected fault is on.
  [[nodiscard]] bool link_down() const { return link_down_; }

  // The scan the sonar reports.
  [[nodiscard]] const sonar_scan& last_scan() const { return scan_; }
  // The simulator.
  [[nodiscard]] simulator& sim() { return *sim_; }
  // Motor commands accepted, and stop() calls, since construction.
  [[nodiscard]] std::uint32_t commands() const { return commands_; }
  [[nodiscard]] std::uint32_t stops() const { return stops_; }  // stop() calls

 private:
  friend struct hal::part_access;

  // The scan's disc count.
  std::uint8_t sonar_channel_count() const { return scan_.count; }
  // The last scan's reading, aged since the scan; link_down while down.
  core::result<hal::sonar_reading> sonar_read(std::uint8_t channel);
  // The simulated robot's contact state; link_down while down.
  core::result<hal::bump_state> bump_read();
  // Commands the simulated robot (it clamps to its limits); link_down
  // while down, without reaching the robot.
  core::status motor_set_velocity(hal::velocity cmd);
  // Stops the simulated robot, also while down (then returns link_down).
  core::status motor_stop();
  // Simulated time.
  const hal::clock& robot_clock() const { return clock_; }

  hal::poll_result do_poll() override;
  bool do_link_up() const override { return !link_down_; }
  core::status do_close(hal::millis flush_ms) override;

  simulator* sim_;
  sim_clock clock_;
  sonar_scan scan_;
  bool link_down_ = false;
  bool reported_down_ = false;  // poll() has reported the injected fault as link_lost
  std::uint32_t commands_ = 0;
  std::uint32_t stops_ = 0;
};

}  // namespace rprime::sim
