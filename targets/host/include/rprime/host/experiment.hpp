// `rprime experiment`: arms (algorithms) x conditions x paired seeds, run
// on a thread pool, written as runs.csv, windows.csv, summary.json and a
// printed table (formats: docs/EXPERIMENTS.md).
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
#include "rprime/host/runner.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::host {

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

// A sweep: every algorithm x every condition x `seeds` paired seeds.
struct experiment_spec {
  std::vector<core::algorithm> algos{core::algorithm::r, core::algorithm::rprime};  // the arms
  std::vector<condition> conditions{condition{}};  // the conditions
  std::uint32_t seeds = 30;  // seeds per arm and condition
  std::uint64_t first_seed = 1;  // seeds first_seed .. first_seed + seeds - 1
  run_spec base{};           // steps, eval, α, ε, γ, rewards, base bands
  std::string robot;         // robot file; "" = Pioneer 1
  unsigned jobs = 0;         // 0 = std::thread::hardware_concurrency()
  bool progress = true;      // progress bar on stderr (when a terminal)
};

// One metric of a run, by name, for runs.csv / summary.json / the table.
struct metric_def {
  const char* name;  // column name
  const char* description;  // one line, for docs
  double (*get)(const run_outcome&);  // the value of a run
};
// Every per-run metric, in column order.
const std::vector<metric_def>& run_metrics();

// Which run an outcome belongs to.
struct run_key {
  std::size_t condition = 0;  // index in experiment_spec::conditions
  core::algorithm algo = core::algorithm::rprime;  // the arm
  std::uint64_t seed = 0;  // the run seed
};

// Every run of an experiment.
struct experiment_result {
  std::vector<run_key> keys;          // (condition, arm, seed) order
  std::vector<run_outcome> outcomes;  // same order
  std::vector<sim::world> worlds;     // per condition
  double elapsed_s = 0.0;  // wall time
  bool interrupted = false;  // Ctrl-C cut the experiment short
};

// Loads the worlds, validates every configuration, runs everything.
// Returns false with `error` on bad input or a failed run.
bool run_experiment(const experiment_spec& spec, experiment_result& out, std::string& error);

// Writers (they write what they are given; the caller opens the files).
void write_runs_csv(std::ostream& out, const experiment_spec& spec, const experiment_result& res);
// windows.csv: each run's learning-curve windows.
void write_windows_csv(std::ostream& out, const experiment_spec& spec, const experiment_result& res);
// summary.json: schema "rprime-experiment/1" (docs/EXPERIMENTS.md).
std::string summary_json(const experiment_spec& spec, const experiment_result& res);
// The printed table: per condition, mean +/- sd per arm and the p-values.
void print_summary(std::ostream& out, const experiment_spec& spec, const experiment_result& res);

// Builds the run spec of one (condition, algo, seed).
run_spec make_run_spec(const experiment_spec& spec, const condition& c, core::algorithm a, std::uint64_t seed);

}  // namespace rprime::host
