// run_cli(): the `rprime` program's top level. Each subcommand registers
// its options and runs from its own file (commands/*.cpp); this file
// parses argv, installs the signal handlers and runs the one given.
#include "rprime/host/cli.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "commands/common.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/version.hpp"

namespace rprime::host {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"rprime: R'-learning collision avoidance for a Pioneer 1 (Faria & Romero), on the simulator or a robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rprime " RPRIME_VERSION_STRING);
  // In the order --help lists them.
  const std::vector<cli::command> commands{cli::add_run(app),     cli::add_train(app),        cli::add_eval(app),
                                           cli::add_teleop(app),  cli::add_inspect(app),      cli::add_export_table(app),
                                           cli::add_experiment(app),  cli::add_view(app)};

  if (argc > 1 && argv[1][0] != '-') {
    const std::string cmd = argv[1];
    bool known = false;
    std::string names;
    for (const cli::command& c : commands) {
      known = known || c.app->get_name() == cmd;
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) return cli::usage(err, "unknown command '" + cmd + "' (commands: " + names + "; see rprime --help)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? exit_ok : exit_usage;
  }
  install_interrupt_handlers();
  experiment::clear_interrupt();
  for (const cli::command& c : commands) {
    if (*c.app) return c.run(out, err);
  }
  return cli::usage(err, "no command");
}

}  // namespace rprime::host
