// What `rprime eval` prints and writes: the report of a greedy evaluation
// (rules: eval_rules, experiment/metrics.hpp) and, with --out, its files.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "rprime/experiment/runner.hpp"

namespace rprime::experiment {

// The report's lines after the header. `ground_truth`: the evaluation ran in
// the simulator (distance, coverage and parked are measured); on a robot
// link they read "not measured". A rate over no steps reads "n/a".
void print_eval_report(std::ostream& out, const eval_summary& s, bool ground_truth);

// trajectory.csv of an evaluation: episode, step, phase ("eval"), x_mm,
// y_mm, bump; `step` counts within the episode, from 0.
void write_eval_trajectory_csv(std::ostream& out, const std::vector<eval_point>& points);

// summary.json of an evaluation (schema "rprime-eval/1", docs/EXPERIMENTS.md).
std::string eval_summary_json(const eval_summary& s, const std::string& table, const std::string& world,
                              std::uint64_t seed, std::uint32_t steps_per_episode, bool full_length);

}  // namespace rprime::experiment
