// The simulator as a CAN robot on any hal::can_port (a SocketCAN vcan0, or
// a fake in tests): it publishes one sensor cycle (sonar_a, sonar_b,
// sonar_c, bump, robot_status; message_set.hpp) per control period and
// executes the controller's motor_cmd and stop frames.
//
// Pacing (can_robot_config::pacing):
//   realtime  one cycle every period_ms of the clock (100 ms: a Pioneer);
//             period_ms < sim_dt_ms runs the world faster than real time.
//   lockstep  the next cycle goes out as soon as a motor_cmd answering the
//             current one arrives (training at full speed), and at the
//             latest period_ms after the previous one.
// Each cycle advances the world by sim_dt_ms with the velocity in effect.
//
// Watchdog: no motor_cmd for watchdog_ms of the clock while driving stops
// the robot (state watchdog_stop) and counts a watchdog stop. Every timeout
// runs on the hal::clock. Not thread-safe; no allocation per cycle.
#pragma once

#include <cstdint>

#include "rprime/can/messages.hpp"
#include "rprime/core/ring.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/can_port.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::sim {

// realtime: a cycle every period_ms of clock time; lockstep: the next cycle
// as soon as the controller answered the current one (or period_ms passed).
enum class can_pacing : std::uint8_t { realtime, lockstep };

// Pacing and watchdog settings of a can_robot.
struct can_robot_config {
  can_pacing pacing = can_pacing::realtime;  // how cycles are timed
  hal::millis period_ms = 100;    // clock time between cycles (lockstep: at most); 0 acts as 1
  hal::millis sim_dt_ms = 0;      // world time per cycle; 0 = the robot's control period
  hal::millis watchdog_ms = 500;  // no motor_cmd this long while driving: stop
};

// Running totals of a can_robot since construction.
struct can_robot_stats {
  can::rx_counters rx{};            // frames received, by what became of them
  std::uint32_t cycles = 0;         // sensor cycles published
  std::uint32_t motor_frames = 0;   // motor_cmd frames executed
  std::uint32_t stop_frames = 0;    // stop frames executed
  std::uint32_t watchdog_stops = 0;  // stops for want of a motor_cmd
  std::uint32_t controller_status = 0;  // controller heartbeats received
  std::uint32_t tx_failures = 0;    // port send() errors
  std::uint32_t port_errors = 0;    // port poll() errors
  std::uint32_t collisions = 0;     // cycles whose advance was blocked by contact
};

// The simulator as a CAN robot: publishes sensor cycles, executes motor_cmd
// and stop frames, stops on a silent controller. Not thread-safe.
class can_robot {
 public:
  static constexpr std::size_t rx_capacity = 32;  // frames drained per port poll

  // `sim`, `port` and `clock` must outlive this object.
  can_robot(simulator& sim, hal::can_port& port, const hal::clock& clock, const can_robot_config& cfg = {});
  can_robot(const can_robot&) = delete;
  can_robot& operator=(const can_robot&) = delete;
  ~can_robot() = default;

  // Publishes the first cycle (the current scan) and starts the period
  // timer. Returns: ok; the port's send error.
  core::status start();

  // Runs until the next cycle is due and has been published: receives and
  // executes frames meanwhile (waiting on the port at most max_wait_ms per
  // call), then advances the world and publishes.
  // Returns: ok (a cycle went out); timeout (max_wait_ms passed first: call
  // again); the port's error.
  core::status run(hal::millis max_wait_ms);

  // The parts of run(), for tests and custom loops:
  // Receives what the port has (waiting at most timeout_ms) and executes
  // it; runs the watchdog. Returns: ok; the port's poll error.
  core::status poll(hal::millis timeout_ms);
  // true when the next cycle is due (realtime: the period elapsed;
  // lockstep: the current cycle was answered, or period_ms passed).
  [[nodiscard]] bool cycle_due() const;
  // Advances the world one cycle and publishes the new scan.
  // Returns: ok; the first send error (the other frames are still tried).
  core::status step_and_publish();

  // The cycle counter of the latest published cycle.
  [[nodiscard]] std::uint8_t cycle() const { return cycle_; }
  // What robot_status reports.
  [[nodiscard]] can::robot_state state() const { return state_; }
  // Totals since construction.
  [[nodiscard]] const can_robot_stats& stats() const { return stats_; }
  // The scan of the latest published cycle.
  [[nodiscard]] const sonar_scan& last_scan() const { return scan_; }
  // The latest controller heartbeat; meaningful once stats().controller_status > 0.
  [[nodiscard]] const can::status_msg& controller_status() const { return controller_status_; }
  // The simulator it serves.
  [[nodiscard]] simulator& sim() { return *sim_; }
  // The simulator it serves.
  [[nodiscard]] const simulator& sim() const { return *sim_; }

 private:
  void handle(const hal::can_frame& f, hal::millis now);
  void watchdog(hal::millis now);
  core::status publish();
  core::status send(const core::result<hal::can_frame>& f);

  simulator* sim_;
  hal::can_port* port_;
  const hal::clock* clock_;
  can_robot_config cfg_;
  hal::millis dt_ms_;
  core::fixed_ring<hal::can_frame, rx_capacity> rx_{};
  sonar_scan scan_{};
  can::status_msg controller_status_{};
  can_robot_stats stats_{};
  hal::millis next_cycle_ms_ = 0;
  hal::millis last_motor_ms_ = 0;
  std::uint8_t cycle_ = 0;
  std::uint8_t status_seq_ = 0;
  bool answered_ = false;  // lockstep: a motor_cmd for cycle_ arrived
  can::robot_state state_ = can::robot_state::idle;
};

}  // namespace rprime::sim
