// One controller step per sensor cycle of a hal::robot: the main loop of
// every program that drives a robot from its own cycle (rprime-linux, the
// Cortex-M firmware), for every backend (PSOS, CAN, the in-process
// simulator).
//
// run_once() is one pass:
//  1. robot.poll() (never blocks).
//  2. A link loss ends the episode (halt(): stop once, forget the previous
//     state/action), so that no update spans the outage: the loop ticks on
//     cycles only and would otherwise take the first step after the
//     reconnect as the successor of the last one before it.
//  3. On a new sensor cycle: one control::loop tick in the given mode, then
//     robot.flush() (one attempt) so the command leaves in this pass.
// Not ISR-safe: call from one context. No heap.
#pragma once

#include <cstdint>

#include "rprime/control/loop.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/robot.hpp"

namespace rprime::control {

// The step a run_once() takes on a new cycle.
enum class tick_mode : std::uint8_t {
  learn,  // ε-greedy, learning
  eval,   // greedy, no learning
};

// What one run_once() did.
enum class pass : std::uint8_t {
  idle,     // no new sensor cycle
  stepped,  // a controller step ran and its action was commanded
  failed,   // a new cycle whose tick failed (handled by the loop: stopped, counted)
};

// Running totals of a robot_loop since construction.
struct cycle_counters {
  std::uint32_t cycles = 0;         // new sensor cycles seen
  std::uint32_t steps = 0;          // of those, ticks that stepped and drove
  std::uint32_t step_failures = 0;  // of those, ticks that failed
  std::uint32_t link_losses = 0;    // polls that reported the link lost
};

// See above. Controller as for control::loop.
template <class Controller>
class robot_loop {
 public:
  // Over controller `c` and robot `r`, which must outlive the loop.
  robot_loop(Controller& c, hal::robot& r, loop_config cfg = {})
      : robot_(&r), loop_(c, r.sonar(), r.bump(), r.motor(), r.clock(), cfg) {}
  robot_loop(const robot_loop&) = delete;
  robot_loop& operator=(const robot_loop&) = delete;
  ~robot_loop() = default;

  // One pass (see above). Returns what it did.
  pass run_once(tick_mode mode = tick_mode::learn) {
    const hal::poll_result p = robot_->poll();
    if (p.link_lost) {
      ++counters_.link_losses;
      (void)loop_.halt();
    }
    if (!p.new_cycle) return pass::idle;
    ++counters_.cycles;
    const core::status s = mode == tick_mode::learn ? loop_.tick_learn() : loop_.tick_eval();
    (void)robot_->flush();
    if (s != core::status::ok) {
      ++counters_.step_failures;
      return pass::failed;
    }
    ++counters_.steps;
    return pass::stepped;
  }

  // Stops the motors and forgets the previous state/action (loop::halt).
  // Returns: the motor's status.
  core::status halt() { return loop_.halt(); }

  // The end of a run: halt(), then robot.close(flush_ms) (the robot is told,
  // and what is queued is flushed for up to flush_ms).
  // Returns: the motor's status from halt().
  core::status shut_down(hal::millis flush_ms = 200) {
    const core::status s = loop_.halt();
    (void)robot_->close(flush_ms);
    return s;
  }

  // The control loop (its counters, last tick).
  [[nodiscard]] const loop<Controller>& control_loop() const { return loop_; }
  // The robot.
  [[nodiscard]] hal::robot& robot() { return *robot_; }
  // Totals since construction.
  [[nodiscard]] const cycle_counters& counters() const { return counters_; }

 private:
  hal::robot* robot_;
  loop<Controller> loop_;
  cycle_counters counters_{};
};

}  // namespace rprime::control
