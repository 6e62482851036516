// Files `rprime train` and `rprime experiment` write besides the CSVs:
// world.json (the map for plots), trajectory.csv, and the plots themselves
// (tools/plot.py with Debian's python3-matplotlib).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "rprime/posix/files.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::host {

// The world's static geometry and people's paths as JSON:
// {"name", "segments": [[x1,y1,x2,y2]...], "boxes": [[[x,y]x4]...],
//  "circles": [[x,y,r]...], "dynamic_paths": [[[x,y]...]...], "bounds": [x0,y0,x1,y1]} (mm).
std::string world_json(const sim::world& w);

// trajectory.csv: arm, seed, step, phase, x_mm, y_mm, bump, then theta_deg,
// r0..r6 (mm), valid_mask, state, phi, action, reward (the step's readings,
// encoded state, action and the reward given that step).
void write_trajectory_csv(std::ostream& out, const std::string& arm, std::uint64_t seed,
                          const std::vector<experiment::trajectory_point>& points);

// Writes `text` to dir/name atomically. Returns the status (message names the file).
posix::result<void> write_text(const std::string& dir, const std::string& name, const std::string& text);

// One file of a run folder, its text made before anything is written.
struct output_file {
  std::string name;  // in the folder
  std::string text;  // the whole file
};

// Writes each file to dir/name (write_text). A command makes every text
// first and then calls this, so running out of memory while making them
// leaves no file of the set written; an I/O failure loses only that file.
// Returns: the paths written; `errors` gets one message per file that
// could not be written.
std::vector<std::string> write_outputs(const std::string& dir, const std::vector<output_file>& files,
                                       std::vector<std::string>& errors);

// Creates `dir` (and parents). Returns a failure naming it if impossible.
posix::result<void> make_dir(const std::string& dir);

// Runs tools/plot.py on `dir`. Prints the written plots, or why none were
// (matplotlib missing: how to install it) to `msg`. Returns true when
// plots were written.
bool run_plots(const std::string& dir, std::ostream& msg);

}  // namespace rprime::host
