// `rprime view DIR`: serves a finished run's folder (world.json +
// trajectory.csv, written by train, eval and experiment) to the view's
// page in replay mode: a time slider, play/pause and a speed control.
#pragma once

#include <ostream>
#include <string>

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11's namespace
class App;
}

namespace rprime::host {

// The command's arguments.
struct replay_options {
  std::string dir;             // the run folder
  std::string view = "8090";   // [HOST:]PORT
  std::string bind;            // a non-loopback address --view may use
  double duration_s = 0.0;     // > 0: exit after this long (tests, scripts)
};

// Adds the `view` subcommand to `app`. Returns it.
CLI::App* add_replay_command(CLI::App& app, replay_options& o);

// Serves until Ctrl-C (or duration_s). Returns: exit_ok; exit_usage for a
// folder without the files or a bad address; exit_failure if the server
// cannot start (port in use).
int run_replay(const replay_options& o, std::ostream& out, std::ostream& err);

}  // namespace rprime::host
