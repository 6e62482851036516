#include "rprime/host/replay.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <thread>

#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/view/server.hpp"

namespace rprime::host {

CLI::App* add_replay_command(CLI::App& app, replay_options& o) {
  CLI::App* cmd = app.add_subcommand("view", "replay a run's folder (world.json + trajectory.csv) in the browser");
  cmd->add_option("DIR", o.dir, "a folder written by rprime train, eval or experiment")->required();
  cmd->add_option("--view", o.view, "serve on [HOST:]PORT (loopback unless --bind)")->capture_default_str();
  cmd->add_option("--bind", o.bind, "listen on this address even if it is not loopback (e.g. 0.0.0.0)");
  cmd->add_option("--duration", o.duration_s, "exit after this many seconds (0: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  return cmd;
}

int run_replay(const replay_options& o, std::ostream& out, std::ostream& err) {
  view::server_config cfg;
  if (const auto parsed = view::parse_view_address(o.view, o.bind, cfg); !parsed) {
    err << "rprime: error: " << parsed.error().message << "\n";
    return exit_usage;
  }
  view::server srv;
  if (const auto replaying = srv.serve_replay(o.dir); !replaying) {
    err << "rprime: error: " << replaying.error().message << "\n";
    return exit_usage;
  }
  if (const auto listening = srv.start(cfg); !listening) {
    err << "rprime: " << listening.error().message << "\n";
    return exit_failure;
  }
  out << "rprime view: replaying " << o.dir << " at " << srv.url() << " (Ctrl-C to stop)" << std::endl;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                            std::chrono::duration<double>(o.duration_s));
  while (!experiment::interrupted() && (o.duration_s <= 0.0 || std::chrono::steady_clock::now() < until)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  srv.stop();
  return exit_ok;
}

}  // namespace rprime::host
