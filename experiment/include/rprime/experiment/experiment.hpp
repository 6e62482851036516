// `rprime experiment`: arms (variants, experiment/variants.hpp) x conditions x
// paired seeds, run on a thread pool, written as runs.csv, windows.csv,
// summary.json and a printed table (formats: docs/EXPERIMENTS.md), with the
// issue's win rule computed per condition (win_verdict below).
//
// Results are independent of the thread count: each run is a pure function
// of its (condition, arm, seed) and lands in its own slot; output is written
// in (condition, arm, seed) order after all runs finish.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "rprime/core/agent.hpp"
#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/variants.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::experiment {

// Everything but the algorithm that a sweep varies.
struct condition {
  std::string world = "corridor";  // world name or file
  core::phi_source phi = core::phi_source::reached;  // R'/Q': whose φ weights r
  double beta = 0.001;  // ρ learning rate
  double band_scale = 1.0;  // multiplies the half-widths
  double noise = 0.01;      // sonar noise sigma as a fraction of range
  // e.g. "corridor phi=reached beta=0.001 bands=1 noise=0.01"
  [[nodiscard]] std::string label() const;
};

// The win rule: a candidate arm wins on a condition when, on
// `metric` (lower is better), its paired Wilcoxon p against the baseline,
// Holm-adjusted across all candidates of that condition, is below `alpha`,
// its mean is below the baseline's, and its mean learning forward fraction
// and learning distance are each at least (1 - tolerance) x the baseline's.
// The baseline is the better (lower mean `metric`) of the baseline arms
// (arm_def::is_baseline(): the published R and Q, variants.cpp); the
// candidates are the candidate arms (arm_def::is_candidate(): neither a
// baseline, nor the reference teacher, nor an arm with the reflex: those
// are reported, never judged).
struct win_rule {
  std::string metric = "learn_collisions_per_m";  // a run_metrics() name, lower is better
  double alpha = 0.01;  // after Holm
  double tolerance = 0.05;  // forward fraction and distance at most this far below the baseline
  std::string validation_world = "holdout";  // the verdict that decides the default
};

// A sweep: every arm x every condition x `seeds` paired seeds.
struct experiment_spec {
  // The arms when `arms` is empty (plain algorithms, named as core::to_string).
  std::vector<core::algorithm> algos{core::algorithm::r, core::algorithm::rprime};
  std::vector<arm_def> arms;  // the arms by variant; overrides `algos` when non-empty
  win_rule win{};  // the verdict's settings
  std::vector<condition> conditions{condition{}};  // the conditions
  std::uint32_t seeds = 30;  // seeds per arm and condition
  std::uint64_t first_seed = 1;  // seeds first_seed .. first_seed + seeds - 1
  run_spec base{};           // steps, eval, α, ε, γ, rewards, base bands
  std::string robot;         // robot file; "" = Pioneer 1
  unsigned jobs = 0;         // 0 = std::thread::hardware_concurrency()
  bool progress = true;      // report to run_experiment()'s progress function
};

// One metric of a run, by name, for runs.csv / summary.json / the table.
struct metric_def {
  const char* name;  // column name
  const char* description;  // one line, for docs
  double (*get)(const run_outcome&);  // the value of a run
};
// Every per-run metric, in column order.
const std::vector<metric_def>& run_metrics();

// The metric named `name` (run_metrics()), or nullptr.
const metric_def* find_metric(const std::string& name);

// The arms of `spec`: `arms`, or one per entry of `algos`.
std::vector<arm_def> arm_list(const experiment_spec& spec);

// Which run an outcome belongs to.
struct run_key {
  std::size_t condition = 0;  // index in experiment_spec::conditions
  core::algorithm algo = core::algorithm::rprime;  // the arm's base algorithm
  std::uint64_t seed = 0;  // the run seed
  std::size_t arm = 0;  // index in arm_list(spec)
};

// Every run of an experiment.
struct experiment_result {
  std::vector<run_key> keys;          // (condition, arm, seed) order
  std::vector<run_outcome> outcomes;  // same order
  std::vector<sim::world> worlds;     // per condition
  double elapsed_s = 0.0;  // wall time
  bool interrupted = false;  // Ctrl-C cut the experiment short
};

// Progress of a sweep: runs done of runs to do, reported from the calling
// thread about five times a second while the workers run.
using progress_fn = std::function<void(std::size_t done, std::size_t total)>;

// Loads the worlds, validates every configuration, runs everything (or,
// with `only`, just those indices into the (condition, arm, seed) order;
// the other outcomes stay default, ok = false). With spec.progress, reports
// to `progress` (when set). Fails on bad input, an interruption or a failed
// run (`out` then holds what was run).
posix::result<void> run_experiment(const experiment_spec& spec, experiment_result& out,
                                   const std::vector<std::size_t>* only = nullptr, const progress_fn& progress = {});

// Metric `m` of every run of (condition, arm) in `res`, in seed order.
std::vector<double> metric_values(const experiment_result& res, std::size_t condition, std::size_t arm,
                                  const metric_def& m);

// The reference (teacher, without the reflex) arm's index in `arms`, or
// arms.size() without one.
std::size_t reference_arm(const std::vector<arm_def>& arms);

// Fills out.keys (all runs, in order) and out.worlds without running;
// for --merge. Fails on bad input.
posix::result<void> plan_experiment(const experiment_spec& spec, experiment_result& out);

// Index of the run whose trajectory is recorded (condition 0, last arm, first seed).
std::size_t trajectory_run(const experiment_spec& spec);

// Writers (they write what they are given; the caller opens the files).
void write_runs_csv(std::ostream& out, const experiment_spec& spec, const experiment_result& res);
// windows.csv: each run's learning-curve windows.
void write_windows_csv(std::ostream& out, const experiment_spec& spec, const experiment_result& res);
/// windows.csv for runs outside a sweep (`rprime train`): its header row.
void write_windows_header(csv_writer& w);
/// windows.csv for runs outside a sweep: one run's rows, labelled with the
/// condition's label(), the arm's name and the run seed.
void write_windows_rows(csv_writer& w, const std::string& condition, const std::string& arm, std::uint64_t seed,
                        const std::vector<window_row>& rows);
// summary.json: schema "rprime-experiment/3" (docs/EXPERIMENTS.md). A pure
// function of the runs (no timing), so a merged sweep gives the same bytes.
std::string summary_json(const experiment_spec& spec, const experiment_result& res);
// The printed table: per condition, mean +/- sd per arm and the p-values.
void print_summary(std::ostream& out, const experiment_spec& spec, const experiment_result& res);

// Builds the run spec of one (condition, algo, seed).
run_spec make_run_spec(const experiment_spec& spec, const condition& c, core::algorithm a, std::uint64_t seed);
// The same for an arm: the condition, then the arm's variant (and reflex).
run_spec make_run_spec(const experiment_spec& spec, const condition& c, const arm_def& a, std::uint64_t seed);

// One candidate's line of a verdict.
struct win_candidate {
  std::string arm;  // the candidate
  double mean = 0.0;  // the candidate's mean of the rule's metric
  double baseline_mean = 0.0;  // the baseline's mean of the rule's metric
  double p = 1.0;  // paired two-sided Wilcoxon p against the baseline
  double p_holm = 1.0;  // p, Holm-adjusted across the condition's candidates
  double forward_ratio = 0.0;  // candidate / baseline mean learning forward fraction
  double distance_ratio = 0.0;  // candidate / baseline mean learning distance
  bool win = false;  // every condition of the rule holds
  std::string reason;  // why not (empty when win)
};
// The win rule applied to one condition.
struct win_verdict {
  bool applicable = false;  // false without a baseline arm, or without candidates
  std::string baseline;  // the baseline arm's name ("r" or "q")
  std::vector<win_candidate> candidates;  // in arm order
};
// Applies spec.win to condition `condition` of `res` (see win_rule).
win_verdict judge(const experiment_spec& spec, const experiment_result& res, std::size_t condition);

// The goal a learned policy must meet in greedy full-length evaluation,
// against the teacher arm from the same start poses (docs/EXPERIMENTS.md).
struct goal_rule {
  double max_collisions_per_1000 = 2.0;  // mean over seeds, at most
  double min_distance_to_teacher = 0.7;  // metres per 1000 steps / the teacher's, at least
  double min_coverage_to_teacher = 0.6;  // coverage cells / the teacher's, at least
  double min_improved_share = 25.0 / 30.0;  // share of seeds whose last 2000 learning steps collide less than the first 2000
};
// One arm's standing against goal_rule on one condition.
struct goal_check {
  std::size_t seeds = 0;  // runs of the arm on the condition
  double collisions_per_1000 = 0.0;  // mean eval_collisions_per_1000
  std::uint64_t pinned_episodes = 0;  // pinned episodes over every seed
  std::size_t improved_seeds = 0;  // seeds with fewer collisions late than early in learning
  bool has_reference = false;  // a teacher arm ran: the ratios below mean something
  double distance_ratio = 0.0;  // mean metres per 1000 steps / the teacher's
  double coverage_ratio = 0.0;  // mean coverage cells / the teacher's
  bool collisions = false;  // collisions_per_1000 <= max
  bool no_pinned = false;  // pinned_episodes == 0
  bool distance = false;  // distance_ratio >= min (with a reference)
  bool coverage = false;  // coverage_ratio >= min (with a reference)
  bool learning = false;  // improved_seeds >= min share of seeds
  bool all = false;  // every goal met (needs a reference)
};
// Checks arm `arm` of condition `condition` against `rule`, the ratios
// against arm `reference` (pass SIZE_MAX without a teacher arm).
goal_check check_goals(const experiment_result& res, std::size_t condition, std::size_t arm, std::size_t reference,
                       const goal_rule& rule);

}  // namespace rprime::experiment
