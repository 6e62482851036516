// One complete simulated run, the unit of `rprime experiment` and of the
// training tests: teacher phase, learning phase, then a greedy evaluation
// of the final table from fresh start poses. Deterministic: the outcome is
// a pure function of (world, robot, spec); it uses no global state besides
// the Ctrl-C flag, so runs may execute on any thread in any order.
//
// Seeding, for paired designs (every arm of a seed shares all of these):
//   simulator streams  stream_seeds::from(seed): start pose, sonar noise, people;
//   agent streams      agent_config::seed = agent_seed(seed): exploration, actions, ties;
//   evaluation         a second simulator seeded eval_seed(seed): its start poses
//                      and its noise.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rprime/control/safety_reflex.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/experiment/metrics.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/experiment/teacher.hpp"
#include "rprime/posix/result.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::experiment {

// The agent's seed for run seed `seed` (a splitmix64 mix).
std::uint32_t agent_seed(std::uint64_t seed);
// The evaluation episodes' seed for run seed `seed` (another mix).
std::uint64_t eval_seed(std::uint64_t seed);

// One simulated run: teacher, learning and greedy evaluation phases.
struct run_spec {
  core::agent_config agent{};   // its seed is replaced by agent_seed(seed); holds every variant field
  encoder_kind encoder = encoder_kind::three;  // state encoder: the paper's three signals or seven discs
  shield_plan shield{};  // the turn encoder's shield rules per phase (controller.hpp)
  core::band_config bands{};  // fuzzy bands
  std::uint64_t seed = 1;  // run seed (simulator streams, agent, evaluation)
  std::uint32_t teacher_steps = 2000;  // teacher phase steps
  std::uint32_t learn_steps = 8000;  // learning phase steps
  std::uint32_t eval_episodes = 10;  // greedy episodes (0: no evaluation)
  std::uint32_t eval_steps = 2000;  // steps per episode
  bool eval_full_length = true;  // false: end an evaluation episode where it gets stuck (--eval-end-when-stuck)
  std::uint32_t window = 500;   // steps per windows.csv row
  std::uint32_t tail = 2000;    // the late learning window
  teacher_config teacher{};  // the reactive teacher's thresholds
  bool record_trajectory = false;  // keep (phase, x, y, bump) of every teacher/learn step
  bool safety_reflex = false;  // route the HAL through control::safety_reflex (learning and evaluation)
  control::reflex_config reflex{};  // its settings
  // The reference arm: the teacher drives the learning phase as well (its
  // steps are counted as learning steps) and the greedy evaluation, from the
  // same start poses as every arm.
  bool teacher_drives = false;
};

// Totals of the greedy evaluation episodes of a run (rules: eval_rules,
// experiment/metrics.hpp). Full length by default: every episode runs all its
// steps, so the rates cover the time pinned or parked too.
struct eval_summary {
  std::uint32_t episodes = 0;  // episodes run
  std::uint32_t stuck = 0;     // episodes that got stuck (= pinned, see eval_rules)
  std::uint32_t pinned = 0;    // episodes pinned (50 collision steps in a row)
  std::uint32_t parked = 0;    // episodes parked (500 steps within a 0.5 m box)
  std::uint64_t steps = 0;           // steps run (stuck episodes end early only with end_when_stuck)
  std::uint64_t collisions = 0;  // collision steps
  std::uint64_t contacts = 0;  // contact events
  std::uint64_t forward = 0;  // forward steps
  double distance_mm = 0.0;  // path length
  std::uint64_t free_steps = 0;      // steps of episodes that did not get stuck
  std::uint64_t free_collisions = 0; // their collision steps
  std::uint64_t dither = 0;          // dither steps (eval_rules)
  std::uint64_t coverage_cells = 0;  // coverage cells, summed over episodes
  std::uint64_t longest_collision_run = 0;  // most collision steps in a row, over all episodes

  // Collision steps per 1000 steps (0 without steps).
  [[nodiscard]] double collisions_per_1000() const {
    return steps ? 1000.0 * static_cast<double>(collisions) / static_cast<double>(steps) : 0.0;
  }
  // The same over the episodes that did not get stuck (0 without such steps: see has_free()).
  [[nodiscard]] double free_collisions_per_1000() const {
    return free_steps ? 1000.0 * static_cast<double>(free_collisions) / static_cast<double>(free_steps) : 0.0;
  }
  // Some episode did not get stuck (free_collisions_per_1000() means something).
  [[nodiscard]] bool has_free() const { return free_steps > 0; }
  // Metres travelled per 1000 steps (0 without steps).
  [[nodiscard]] double metres_per_1000() const {
    return steps ? distance_mm / static_cast<double>(steps) : 0.0;
  }
  // Mean coverage cells per episode (0 without episodes).
  [[nodiscard]] double coverage_per_episode() const {
    return episodes ? static_cast<double>(coverage_cells) / static_cast<double>(episodes) : 0.0;
  }
  // Collision steps per metre travelled (0 without distance).
  [[nodiscard]] double collisions_per_m() const {
    return distance_mm > 0.0 ? 1000.0 * static_cast<double>(collisions) / distance_mm : 0.0;
  }
  // Share of the steps that were dither steps, [0, 1].
  [[nodiscard]] double dither_fraction() const {
    return steps ? static_cast<double>(dither) / static_cast<double>(steps) : 0.0;
  }
  // Adds one episode.
  void add(const eval_episode& e);
};

// One evaluation step, for trajectory.png of `rprime eval --out`.
struct eval_point {
  std::uint32_t episode;  // episode index, from 0
  // Position after the step, mm.
  float x_mm, y_mm;
  bool bump;  // the step ended in contact
};

// How evaluate_greedy runs.
struct eval_options {
  std::uint32_t episodes = 10;  // start poses
  std::uint32_t steps = 2000;   // steps per episode
  bool end_when_stuck = false;  // end an episode where it gets stuck (else full length)
  eval_rules rules{};           // the metrics' thresholds
  const control::reflex_config* reflex = nullptr;  // route the HAL through control::safety_reflex
  bool teacher_drives = false;  // the reactive teacher (teacher_config below) drives instead of the table
  teacher_config teacher{};     // its thresholds
  std::vector<eval_point>* trajectory = nullptr;  // when set, every step is appended
  step_sink* watch = nullptr;  // when set, also gets every step (the live view)
};

// One step of trajectory.csv.
struct trajectory_point {
  phase ph = phase::teacher;  // the phase
  // Position after the step, mm.
  float x_mm = 0.0F, y_mm = 0.0F;
  bool bump = false;  // the step ended in contact
  float theta_deg = 0.0F;  // heading after the step, CCW from +x
  std::array<std::uint16_t, core::sonar_count> range_mm{};  // the readings the controller got, mm
  std::uint8_t valid_mask = 0;  // bit i: disc i had an echo
  std::uint16_t state = 0;  // encoded state
  float phi = 0.0F;  // its certainty
  core::action act = core::action::forward;  // the action driven
  float reward = 0.0F;  // the immediate reward given this step (to the previous action)
};

// The trajectory point of a step (pose from ground truth; the step's
// readings, state, action and reward).
trajectory_point trajectory_point_of(const step_event& e);

// Everything a run produced.
struct run_outcome {
  bool ok = false;  // the run completed
  std::string error;        // when !ok
  bool interrupted = false; // Ctrl-C cut the run short
  phase_counts teacher{};  // teacher phase totals
  phase_counts learn{};  // learning phase totals
  std::uint64_t learn_tail_collisions = 0;  // collision steps in the late learning window
  std::uint64_t learn_head_collisions = 0;  // collision steps in the early learning window (the first `tail` steps)
  double final_rho = 0.0;  // ρ after learning
  std::uint32_t saturations = 0;  // saturated fixed-point operations
  std::uint32_t table_crc = 0;  // CRC-32 of the final table
  std::uint32_t reflex_overrides = 0;  // forward commands the safety reflex replaced (teacher + learning)
  eval_summary eval{};  // greedy evaluation
  std::vector<window_row> windows;  // the learning curve
  std::vector<trajectory_point> trajectory;  // with run_spec::record_trajectory
  std::vector<std::uint8_t> image;  // the final policy image
};

// Runs teacher + learning (+ evaluation if eval_episodes > 0).
run_outcome simulate_run(const sim::world& w, const sim::robot_config& r, const run_spec& spec);

// Greedy evaluation of `ctrl` (unchanged: no learning): `o.episodes` fresh
// start poses from a simulator seeded `seed` (the same poses for every
// controller given the same seed), `o.steps` each. With o.teacher_drives
// the reactive teacher (reset at each start pose) chooses the actions and
// the controller only follows (its table learns from them; use a throwaway
// controller). The totals go to `out`; fails if the simulator cannot be
// built.
posix::result<void> evaluate_greedy(const sim::world& w, const sim::robot_config& r, runtime_controller& ctrl,
                                    std::uint64_t seed, const eval_options& o, eval_summary& out);

// The same with the default rules: full length unless !full_length.
posix::result<void> evaluate_greedy(const sim::world& w, const sim::robot_config& r, runtime_controller& ctrl,
                                    std::uint64_t seed, std::uint32_t episodes, std::uint32_t steps, eval_summary& out,
                                    const control::reflex_config* reflex = nullptr, bool full_length = true);

}  // namespace rprime::experiment
