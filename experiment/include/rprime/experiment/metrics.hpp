// Per-run measurements, as step_sinks:
//   metrics_recorder - totals per phase, per-window rows (default 500
//                      steps) and the collisions of the first and the last
//                      `tail` learning steps;
//   eval_recorder    - one greedy-evaluation episode (eval_rules below).
// Definitions: a collision step is a step that ends in bump; a
// contact event is a bump onset (a collision step whose previous step did
// not end in bump).
#pragma once

#include <cstdint>
#include <deque>
#include <unordered_set>
#include <vector>

#include "rprime/experiment/phase_runner.hpp"

namespace rprime::experiment {

// Totals of one phase of a session.
struct phase_counts {
  std::uint64_t steps = 0;  // steps in the phase
  std::uint64_t collisions = 0;  // collision steps
  std::uint64_t contacts = 0;    // contact events
  std::uint64_t forward = 0;     // steps that drove action::forward
  std::uint64_t explored = 0;    // learn steps whose action was exploratory
  double distance_mm = 0.0;      // path length (ground truth; 0 without a simulator)
  double phi_sum = 0.0;          // sum of φ of the encoded states
  double phi_bump_sum = 0.0;     // the same over steps whose state is the collision state
  std::uint64_t bump_states = 0; // steps whose encoded state is the collision state
  double rho_end = 0.0;          // ρ after the phase's last step

  // forward / steps (0 without steps).
  [[nodiscard]] double forward_fraction() const { return steps ? static_cast<double>(forward) / static_cast<double>(steps) : 0.0; }
  // Collision steps per metre driven (0 without distance).
  [[nodiscard]] double collisions_per_m() const { return distance_mm > 0 ? static_cast<double>(collisions) / (distance_mm / 1000.0) : 0.0; }
  // Mean φ of the encoded states (0 without steps).
  [[nodiscard]] double mean_phi() const { return steps ? phi_sum / static_cast<double>(steps) : 0.0; }
};

// One row of windows.csv: a window of consecutive steps of one phase.
struct window_row {
  phase ph = phase::learn;  // the phase
  std::uint64_t step_begin = 0;  // first step index (session steps)
  std::uint64_t step_end = 0;    // one past the last
  std::uint64_t collisions = 0;  // collision steps
  std::uint64_t contacts = 0;  // contact events
  std::uint64_t forward = 0;  // forward steps
  double distance_mm = 0.0;  // path length
  double rho = 0.0;              // at the window's last step
  double mean_phi = 0.0;  // mean φ
  std::uint64_t cumulative_collisions = 0;  // since the session began
};

// A step_sink that totals each phase and cuts the learning curve into windows.
class metrics_recorder final : public step_sink {
 public:
  // window: steps per window row (> 0); tail: the late learning window.
  explicit metrics_recorder(std::uint32_t window = 500, std::uint32_t tail = 2000);

  bool on_step(const step_event& e) override;
  // Closes the open window. Call once after the last phase.
  void finish();

  // The totals of phase p.
  [[nodiscard]] const phase_counts& totals(phase p) const { return totals_[static_cast<int>(p)]; }
  // Collision steps among the last `tail` learning steps (all of them if fewer).
  [[nodiscard]] std::uint64_t learn_tail_collisions() const;
  // Collision steps among the first `tail` learning steps (all of them if fewer).
  [[nodiscard]] std::uint64_t learn_head_collisions() const;
  // The closed windows, in order.
  [[nodiscard]] const std::vector<window_row>& windows() const { return windows_; }
  // Collision steps since the session began.
  [[nodiscard]] std::uint64_t cumulative_collisions() const { return cumulative_; }

 private:
  void close_window();
  std::uint32_t window_;
  std::uint32_t tail_;
  phase_counts totals_[4]{};
  std::vector<std::uint8_t> learn_bumps_;
  std::vector<window_row> windows_;
  window_row open_{};
  double open_phi_sum_ = 0.0;
  bool open_active_ = false;
  bool prev_bump_ = false;
  std::uint64_t cumulative_ = 0;
};

// The greedy-evaluation rules. Every metric is a function of the episode's
// trajectory: per step, the action driven, whether the step ended in
// contact, its path length and the centre's position after it.
//   collision step  a step that ends in contact (bump);
//   distance        path length, mm (forward and backward both count);
//   coverage        distinct cells of a cell_mm x cell_mm grid aligned with
//                   the world's axes (cell (floor(x / cell_mm), floor(y /
//                   cell_mm))) that hold the centre's position at the end
//                   of at least one step;
//   dither step     a spin whose previous step was the opposite spin
//                   (spin_left right after spin_right, or the reverse);
//   pinned          at least pinned_run collision steps in a row;
//   parked          for park_window consecutive steps, the centre's
//                   positions fit in a park_extent_mm x park_extent_mm
//                   axis-aligned box (spinning in place, or rocking against
//                   a wall, for park_window x 100 ms);
//   stuck           pinned. Parked is reported but is not stuck: the
//                   scripted teacher itself parks in 0-3% of its episodes
//                   in the shipped worlds (tight spots it turns its way
//                   out of), and is never pinned.
// Without ground truth (a robot link) distance and coverage are 0 and an
// episode is never parked.
struct eval_rules {
  std::uint32_t pinned_run = 50;     // collision steps in a row that pin an episode
  std::uint32_t park_window = 500;   // steps of the parked window
  double park_extent_mm = 500.0;     // side of the parked box, mm
  double cell_mm = 500.0;            // side of a coverage cell, mm
};

// One greedy evaluation episode.
struct eval_episode {
  std::uint64_t steps = 0;  // steps run
  std::uint64_t collisions = 0;  // collision steps
  std::uint64_t contacts = 0;  // contact events
  std::uint64_t forward = 0;  // forward steps
  double distance_mm = 0.0;  // path length
  std::uint64_t dither = 0;  // dither steps
  std::uint64_t coverage_cells = 0;  // distinct coverage cells visited
  std::uint64_t longest_collision_run = 0;  // most collision steps in a row
  bool pinned = false;  // pinned_run collision steps in a row happened
  std::uint64_t pinned_step = 0;  // steps run when it got pinned (0: never)
  bool parked = false;  // a parked window happened
  std::uint64_t parked_step = 0;  // steps run when the first parked window closed (0: never)
  bool stuck = false;  // pinned (see eval_rules)
  std::uint64_t stuck_step = 0;  // steps run when it got stuck (0: never)
};

// A step_sink that measures one evaluation episode by eval_rules. on_step()
// returns false when the episode gets stuck if `end_when_stuck` (then the
// episode ends there); otherwise the episode runs on to its full length and
// every metric covers every step.
class eval_recorder final : public step_sink {
 public:
  // With the thresholds `rules`; see above for `end_when_stuck`.
  explicit eval_recorder(const eval_rules& rules = {}, bool end_when_stuck = false);
  bool on_step(const step_event& e) override;
  // The episode so far.
  [[nodiscard]] const eval_episode& episode() const { return ep_; }

 private:
  struct sample {
    std::uint64_t at;  // step index (from 0)
    double v;          // coordinate, mm
  };
  // Sliding-window extremes (monotonic queues) over the last park_window positions.
  struct window_extreme {
    std::deque<sample> q;
    void push(std::uint64_t at, double v, bool is_min);
    void expire(std::uint64_t first_kept);
    [[nodiscard]] double value() const { return q.front().v; }
  };
  eval_rules rules_;
  bool end_when_stuck_;
  eval_episode ep_{};
  std::uint64_t bump_streak_ = 0;
  bool prev_bump_ = false;
  bool has_prev_act_ = false;
  core::action prev_act_ = core::action::forward;
  std::unordered_set<std::uint64_t> cells_;
  window_extreme min_x_, max_x_, min_y_, max_y_;
  std::uint64_t truth_steps_ = 0;
};

}  // namespace rprime::experiment
