// Per-run measurements, as step_sinks:
//   metrics_recorder - totals per phase, per-window rows (default 500
//                      steps) and the collisions of the last `tail` learning
//                      steps;
//   eval_recorder    - one greedy-evaluation episode with stuck detection.
// Definitions (issue 3): a collision step is a step that ends in bump; a
// contact event is a bump onset (a collision step whose previous step did
// not end in bump).
#pragma once

#include <cstdint>
#include <vector>

#include "rprime/host/session.hpp"

namespace rprime::host {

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

// One greedy evaluation episode.
struct eval_episode {
  std::uint64_t steps = 0;  // steps run
  std::uint64_t collisions = 0;  // collision steps
  std::uint64_t contacts = 0;  // contact events
  std::uint64_t forward = 0;  // forward steps
  double distance_mm = 0.0;  // path length
  bool stuck = false;  // ended as stuck (see eval_recorder)
  bool stuck_bumping = false;    // stuck by `bump_run` bump steps in a row (else by displacement)
  std::uint64_t dither = 0;  // spin steps that reverse the previous step's spin (left after right, right after left)
  std::uint64_t stuck_step = 0;  // steps run when it got stuck (0: never)
};

// Stuck: `bump_run` consecutive collision steps, or (with ground truth)
// under `min_displacement_mm` of net displacement over the last
// `displacement_window` steps; spinning in place counts. on_step() returns
// false when stuck, ending the episode there, unless `end_when_stuck` is
// false: then the episode is marked stuck (once, at stuck_step) and goes on
// to its full length. Dither steps (a spin that undoes the previous step's
// spin) are counted whether or not it gets stuck.
class eval_recorder final : public step_sink {
 public:
  // With the stuck rules' thresholds (see above).
  eval_recorder(std::uint32_t bump_run = 50, std::uint32_t displacement_window = 500,
                double min_displacement_mm = 500.0, bool end_when_stuck = true);
  bool on_step(const step_event& e) override;
  // The episode so far.
  [[nodiscard]] const eval_episode& episode() const { return ep_; }

 private:
  std::uint32_t bump_run_;
  std::uint32_t window_;
  double min_disp_;
  bool end_when_stuck_;
  eval_episode ep_{};
  std::uint32_t bump_streak_ = 0;
  bool prev_bump_ = false;
  bool has_prev_act_ = false;
  action prev_act_ = action::forward;
  std::vector<double> xs_, ys_;  // ring of the last window_ + 1 positions
  std::uint64_t seen_ = 0;
};

}  // namespace rprime::host
