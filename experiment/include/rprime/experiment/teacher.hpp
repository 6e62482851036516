// The scripted teacher: a reactive obstacle avoider that plays the paper's
// keyboard during the teacher phase. It sees only what the controller sees
// (the sonar observation and the bump flag), never the simulator's ground
// truth, so it runs unchanged against a real robot.
//
// Policy, per control step:
//   - bump: back off for `backoff_steps`, then turn (see below);
//   - a side disc (0 or 6) under side_mm, or the front (discs 1..5) under
//     front_mm: spin away from the nearer side, keeping the same direction
//     until the front reads clear (over clear_mm) so it never dithers;
//   - otherwise forward.
// In a tight spot where no heading reads clear, a full turn (full_turn_steps)
// ends at the most open heading seen (within 30 mm + 6%), and the
// thresholds relax to escape_front_mm / escape_side_mm for escape_steps so
// the robot drives out instead of spinning for ever.
// Invalid (no echo) readings count as 5000 mm. Deterministic: the same
// observations give the same actions.
#pragma once

#include <cstdint>

#include "rprime/core/action.hpp"

namespace rprime::experiment {

// Something that picks the teacher's action (the scripted avoider, or a
// person at the keyboard).
class action_source {
 public:
  virtual ~action_source() = default;
  // The action for this step's observation.
  virtual core::action next(const core::observation& obs) = 0;
  // true when the source has nothing more to give (e.g. the person quit);
  // checked before every step.
  [[nodiscard]] virtual bool finished() const { return false; }
};

// Thresholds of the reactive teacher (mm, steps).
struct teacher_config {
  std::uint16_t front_mm = 650;   // start turning when the front is nearer
  std::uint16_t clear_mm = 900;   // stop turning when the front is farther
  std::uint16_t side_mm = 330;    // a side disc nearer than this turns away
  std::uint8_t backoff_steps = 3; // backward steps after a bump
  std::uint16_t full_turn_steps = 60;   // 360 deg at 60 deg/s and 100 ms steps
  std::uint16_t escape_front_mm = 330;  // relaxed front threshold while escaping
  std::uint16_t escape_side_mm = 250;   // relaxed side threshold while escaping
  std::uint16_t escape_steps = 40;      // how long the relaxed thresholds last
};

// The teacher standing in for the paper's operator: forward, turn away
// from near obstacles, back off after a bump, escape tight spots.
class reactive_teacher final : public action_source {
 public:
  // With thresholds `c`.
  explicit reactive_teacher(const teacher_config& c = {}) : config_(c) {}

  // The action for this step's observation.
  core::action choose(const core::observation& obs);
  core::action next(const core::observation& obs) override { return choose(obs); }

  // Forgets any turn, back-off or escape in progress.
  void reset();
  // The thresholds in use.
  [[nodiscard]] const teacher_config& config() const { return config_; }

 private:
  void start_turn(std::int8_t direction);
  teacher_config config_;
  std::int8_t turning_ = 0;       // +1 left, -1 right, 0 not turning
  std::uint8_t backing_off_ = 0;  // backward steps still to go
  std::uint16_t turned_ = 0;      // steps in the current turn
  std::uint16_t best_front_ = 0;  // most open front reading in the current turn
  std::uint16_t escaping_ = 0;    // relaxed-threshold steps still to go
};

}  // namespace rprime::experiment
