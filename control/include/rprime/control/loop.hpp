// The controller loop: HAL sensors -> core controller -> HAL motor, one
// control period per tick(). It knows nothing of the simulator; the caller
// paces ticks (the Pioneer sonar sweep is ~100 ms per disc group).
//
// Each tick:
//  1. reads the sonar discs 0..6 and the bump state. A disc reading that
//     the backend flags invalid gets its valid_mask bit cleared (the encoder
//     then treats it as farthest); a missing disc (sonar with < 7 channels)
//     is invalid too. An unread disc (hal::sonar_reading::unread(): no
//     report since the link came up) is invalid, and has no age.
//  2. If any read fails (link_down or another error) the loop stops the
//     motors once (motor.stop()), forgets the controller's previous
//     state/action (no update across an outage) and drives nothing until a
//     later tick reads everything successfully. Every failing tick is
//     counted; so is every outage (transition to stopped).
//     Freshness (on_stale = stale_policy::stop, the default): a tick where
//     even the freshest reported reading is older than max_silence_ms (no
//     sensor packet for over two periods; unread discs do not count as
//     fresh), where a present disc is unread (after every (re)connect, until
//     the first full sweep: a PSOS SIP carries 3 of the 7 discs), or where a
//     valid reading is older than max_age_ms (one full sonar sweep), is
//     handled like a failed read with status::timeout: stop once, no step,
//     no motion, counted in silent_ticks, unread_ticks or stale_ticks (the
//     first that applies, in that order). With stale_policy::invalid an old
//     reading only loses its valid bit, and an unread disc is invalid (the
//     encoder sees "farthest"), as is a missing one.
//  3. Otherwise runs the controller step of the tick's mode (learn, teach
//     with the teacher's action, eval) and commands the action's velocity
//     (loop_config::actions) with motor.set_velocity(). A drive failure is
//     counted and handled like a read failure.
// Not ISR-safe: call tick() from one context.
#pragma once

#include <cstdint>

#include "rprime/control/action_profile.hpp"
#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::control {

// What a tick does with a reading older than loop_config::max_age_ms, and
// with an unread disc.
enum class stale_policy : std::uint8_t {
  stop,     // no motion: the tick fails with status::timeout (stop once, no step)
  invalid,  // clear the reading's valid bit and step (the encoder sees "farthest")
};

// Loop settings.
struct loop_config {
  hal::millis max_age_ms = 300;  // older valid readings are stale (~ one full sonar sweep, 3 periods)
  stale_policy on_stale = stale_policy::stop;  // what a stale reading does
  // stop policy only: no motion when the freshest reading (valid or not;
  // unread discs have none) is older than this (no sensor packet for over
  // 2 periods of 100 ms).
  hal::millis max_silence_ms = 200;
  action_profile actions{};  // the velocity each action commands
};

// Running totals since construction; every failure path increments one.
struct loop_counters {
  std::uint32_t ticks = 0;             // tick calls
  std::uint32_t steps = 0;             // ticks that ran a controller step and drove its action
  std::uint32_t read_failures = 0;     // ticks whose sonar or bump read failed
  std::uint32_t link_down = 0;         // of those, with status::link_down
  std::uint32_t drive_failures = 0;    // motor.set_velocity() calls of a step that failed
  std::uint32_t outages = 0;           // transitions from driving to stopped
  std::uint32_t stops = 0;             // motor.stop() commands issued
  std::uint32_t stale_readings = 0;    // valid readings older than max_age_ms (dropped or stopping)
  std::uint32_t invalid_readings = 0;  // readings the backend flagged invalid (or unread, or missing discs)
  std::uint32_t stale_ticks = 0;       // ticks not driven: a stale reading (stop policy)
  std::uint32_t silent_ticks = 0;      // ticks not driven: freshest reading > max_silence_ms
  std::uint32_t unread_ticks = 0;      // ticks not driven: a present disc unread since the connect (stop policy)
};

// Everything about one tick, for logging.
struct tick_record {
  hal::millis time_ms = 0;       // clock at the start of the tick
  core::status result = core::status::ok;    // ok, or the failure that stopped the tick
  bool stepped = false;          // a controller step ran and its action was commanded
  core::observation obs{};             // what the controller saw (when stepped)
  core::step_record step{};      // state, φ, reward, action, ρ (when stepped; default unless telemetry::full)
};

// Teacher callback for teach mode: the action to take for `obs`.
using teacher_fn = core::action (*)(void* ctx, const core::observation& obs);

// The non-template part; loop<Controller> below adds the controller step.
class loop_base {
 public:
  loop_base(const loop_base&) = delete;
  loop_base& operator=(const loop_base&) = delete;

  // What the last tick did.
  [[nodiscard]] const tick_record& last() const { return last_; }
  // Totals since construction.
  [[nodiscard]] const loop_counters& counters() const { return counters_; }
  // false while stopped after a failure, until a tick succeeds.
  [[nodiscard]] bool driving() const { return driving_; }
  // The settings in use.
  [[nodiscard]] const loop_config& config() const { return config_; }

  // Commands motor.stop() and forgets the previous state/action; the next
  // successful tick drives again. Returns the motor's status.
  core::status halt();

 protected:
  // Over the agent and the HAL objects, which must outlive the loop.
  loop_base(core::agent& agent, hal::sonar& s, hal::bump& b, hal::motor& m, const hal::clock& clk,
            loop_config cfg)
      : agent_(&agent), sonar_(&s), bump_(&b), motor_(&m), clock_(&clk), config_(cfg) {}
  ~loop_base() = default;

  // Starts a tick: stamps the time and reads the sensors into last_.obs.
  // Returns: ok; the read failure (already handled: stopped, counted).
  core::status begin_tick();
  // Ends a stepped tick: drives `a`. Returns ok or the drive failure (handled).
  core::status finish_tick(core::action a);

 private:
  void fail(core::status s);

  core::agent* agent_;
  hal::sonar* sonar_;
  hal::bump* bump_;
  hal::motor* motor_;
  const hal::clock* clock_;
  loop_config config_;
  bool driving_ = true;
  loop_counters counters_{};
  tick_record last_{};
};

// Controller: a core::controller<Encoder> (anything with learn_step,
// teach_step, eval_step and a public core::agent base).
template <class Controller>
class loop : public loop_base {
 public:
  // Over controller `c` and the HAL objects, which must outlive the loop.
  loop(Controller& c, hal::sonar& s, hal::bump& b, hal::motor& m, const hal::clock& clk, loop_config cfg = {})
      : loop_base(c, s, b, m, clk, cfg), ctrl_(&c) {}

  // One period learning (ε-greedy). Returns: ok; the failure (handled).
  core::status tick_learn() {
    const core::status s = begin_tick();
    return s == core::status::ok ? finish_tick(ctrl_->learn_step(last().obs)) : s;
  }
  // One period taking the teacher's action (and learning from it).
  core::status tick_teach(core::action teacher) {
    const core::status s = begin_tick();
    return s == core::status::ok ? finish_tick(ctrl_->teach_step(last().obs, teacher)) : s;
  }
  // One period with the teacher callback choosing from the observation.
  // pre: fn != nullptr.
  core::status tick_teach(teacher_fn fn, void* ctx) {
    const core::status s = begin_tick();
    return s == core::status::ok ? finish_tick(ctrl_->teach_step(last().obs, fn(ctx, last().obs))) : s;
  }
  // One period greedy, no learning.
  core::status tick_eval() {
    const core::status s = begin_tick();
    return s == core::status::ok ? finish_tick(ctrl_->eval_step(last().obs)) : s;
  }

  // The controller being driven.
  [[nodiscard]] Controller& controller() { return *ctrl_; }

 private:
  Controller* ctrl_;
};

}  // namespace rprime::control
