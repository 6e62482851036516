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
#include "rprime/hal/sonar.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::sim {

// The simulator as a hal::robot, in-process: sonar() the last scan, motor()
// commands the simulated robot, bump() its contact state, clock() simulated
// time; poll() advances one control period (tick()) and reports it as a
// new cycle; link_up() is false while the injected fault is on (poll()
// reports link_lost once when it starts); close() stops the robot.
// Not thread-safe.
class sim_hal final : public hal::robot {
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
  hal::sonar& do_sonar() override { return sonar_; }
  hal::bump& do_bump() override { return bump_; }
  hal::motor& do_motor() override { return motor_; }
  const hal::clock& do_clock() const override { return clock_; }
  hal::poll_result do_poll() override;
  bool do_link_up() const override { return !link_down_; }
  core::status do_close(hal::millis flush_ms) override;

  class sonar_impl final : public hal::sonar {
   public:
    explicit sonar_impl(sim_hal& h) : h_(&h) {}
   private:
    std::uint8_t do_channel_count() const override;
    core::result<hal::sonar_reading> do_read(std::uint8_t channel) override;
    sim_hal* h_;
  };
  class motor_impl final : public hal::motor {
   public:
    explicit motor_impl(sim_hal& h) : h_(&h) {}
   private:
    core::status do_set_velocity(hal::velocity cmd) override;
    core::status do_stop() override;
    sim_hal* h_;
  };
  class bump_impl final : public hal::bump {
   public:
    explicit bump_impl(sim_hal& h) : h_(&h) {}
   private:
    core::result<hal::bump_state> do_read() override;
    sim_hal* h_;
  };
  class clock_impl final : public hal::clock {
   public:
    explicit clock_impl(const sim_hal& h) : h_(&h) {}
   private:
    hal::millis do_now_ms() const override;
    const sim_hal* h_;
  };

  simulator* sim_;
  sonar_impl sonar_{*this};
  motor_impl motor_{*this};
  bump_impl bump_{*this};
  clock_impl clock_{*this};
  sonar_scan scan_;
  bool link_down_ = false;
  bool reported_down_ = false;  // poll() has reported the injected fault as link_lost
  std::uint32_t commands_ = 0;
  std::uint32_t stops_ = 0;
};

}  // namespace rprime::sim
