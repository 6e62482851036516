// Sweeps larger than one machine: `rprime experiment ... --emit-jobs FILE`
// writes one self-contained command line per run; each such job writes its
// run as JSON into a results folder; `rprime experiment --merge DIR` turns
// the folder back into the same outputs as the in-process sweep.
//
// Results folder layout:
//   DIR/sweep.args            the sweep's canonical arguments, one per line
//   DIR/runs/C-A-SEED.json    one run: condition index C, arm index A, seed
//                             (schema "rprime-run/2", every field of the
//                             run's outcome that the outputs use; doubles
//                             round-trip exactly)
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rprime/experiment/experiment.hpp"
#include "rprime/posix/result.hpp"

namespace rprime::experiment {

// The run file of key k, relative to the results folder: "runs/C-A-SEED.json".
std::string run_file_name(const run_key& k);

// The run as JSON text (schema "rprime-run/2").
std::string run_json(const experiment_spec& spec, const run_key& k, const run_outcome& o);

// Parses a run file. Fails on malformed input or when it does not belong
// to `expect` (condition, arm, seed must match).
posix::result<run_outcome> parse_run_json(const std::string& text, const run_key& expect);

// Reads every run file of `plan` from `dir` into plan.outcomes. Fails
// naming the missing or malformed files (the first few, and how many in
// all).
posix::result<void> load_runs(const std::string& dir, const experiment_spec& spec, experiment_result& plan);

}  // namespace rprime::experiment
