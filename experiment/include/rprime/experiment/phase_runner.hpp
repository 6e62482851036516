// The host's phase runner: control::loop (HAL sensors -> controller ->
// HAL motor) paced by a robot_link, one phase (teacher, learn, eval, run)
// of steps at a time, with every step reported to a sink. It
// talks to the robot only through the link's HAL, so it runs unchanged on
// the simulator and on a real robot; ground truth (pose, distance) is
// reported only when the link has a simulator behind it.
#pragma once

#include <cstdint>
#include <string>

#include "rprime/control/loop.hpp"
#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/experiment/runtime_controller.hpp"
#include "rprime/experiment/robot_link.hpp"
#include "rprime/experiment/teacher.hpp"

namespace rprime::experiment {

// The kind of steps a phase runs.
enum class phase : std::uint8_t { teacher, learn, eval, run };
// Name of a phase. Never nullptr.
const char* to_string(phase p);

// One control step, as the sinks see it.
struct step_event {
  std::uint64_t step = 0;        // index since the runner was made, from 0
  phase ph = phase::learn;  // the phase
  const core::observation* obs = nullptr;  // the controller's input this step
  const core::step_record* rec = nullptr;  // what the controller did (state, φ, reward, ρ, ...)
  core::action act = core::action::forward;  // the action driven
  bool bump_after = false;       // the period ended in contact (a collision step)
  bool has_truth = false;        // the fields below are ground truth from a simulator
  double moved_mm = 0.0;         // path length this period
  // Pose after the period (mm, mm, rad; with has_truth).
  double x_mm = 0.0, y_mm = 0.0, theta_rad = 0.0;  // pose after the period
  const sim::simulator* truth = nullptr;  // the simulator behind the link (people, time), or nullptr
};

// Receives every step of a phase_runner (logs, metrics, checkpoints, ...).
class step_sink {
 public:
  virtual ~step_sink() = default;
  // Returns false to end the phase after this step (e.g. stuck detection).
  virtual bool on_step(const step_event& e) = 0;
};

// Why a phase ended.
enum class phase_end : std::uint8_t { completed, sink_stopped, source_ended, interrupted, link_down };
// Name of a phase end. Never nullptr.
const char* to_string(phase_end r);

// How a phase ended.
struct phase_result {
  std::uint64_t steps = 0;  // steps run
  phase_end reason = phase_end::completed;  // why it ended
  std::string message;  // for link_down: what failed
};

// Runs phases of control steps over a robot_link, reporting each step to a sink.
class phase_runner {
 public:
  // `link` and `ctrl` must outlive the runner. The loop drives the link's
  // actions() (cfg.actions is replaced by them). A link that fails for
  // `max_failed_periods` periods in a row ends the phase with link_down.
  phase_runner(robot_link& link, runtime_controller& ctrl, control::loop_config cfg = {},
               std::uint32_t max_failed_periods = 30);

  // Runs up to `steps` steps of `ph`. phase::teacher needs `teacher`.
  // Stops early on Ctrl-C (interrupted()), a sink returning false, the
  // source finishing, or a failing link; the robot is stopped in every
  // case except completion (the caller stops it, see stop_robot()).
  phase_result run(phase ph, std::uint64_t steps, step_sink* sink, action_source* teacher = nullptr);

  // After the robot was moved (teleport, new episode): the controller
  // forgets its previous state/action.
  void restart_episode() { ctrl_->reset_episode(); }

  // Stops the motors (and forgets the previous state/action).
  void stop_robot() { (void)loop_.halt(); }
  // Steps run since construction.
  [[nodiscard]] std::uint64_t steps() const { return step_; }
  // The control loop's counters.
  [[nodiscard]] const control::loop_counters& loop_counters() const { return loop_.counters(); }

 private:
  robot_link* link_;
  runtime_controller* ctrl_;
  control::loop<runtime_controller> loop_;
  std::uint32_t max_failed_;
  std::uint64_t step_ = 0;
};

}  // namespace rprime::experiment
