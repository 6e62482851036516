// `rprime view DIR`: the replay of a run folder in the browser (replay.hpp).
#include <memory>

#include "common.hpp"
#include "rprime/host/replay.hpp"

namespace rprime::host::cli {

command add_view(CLI::App& app) {
  auto o = std::make_shared<replay_options>();
  CLI::App* sub = add_replay_command(app, *o);
  return {sub, [o](std::ostream& out, std::ostream& err) { return run_replay(*o, out, err); }};
}

}  // namespace rprime::host::cli
