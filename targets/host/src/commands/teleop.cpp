// `rprime teleop`: its options; the keyboard loop is run_teleop() (teleop.hpp).
#include "common.hpp"

#include <memory>

#include "rprime/experiment/runner.hpp"
#include "rprime/host/teleop.hpp"

namespace rprime::host::cli {

command add_teleop(CLI::App& app) {
  auto o = std::make_shared<teleop_opts>();
  auto agent = std::make_shared<agent_opts>();
  CLI::App* sub = app.add_subcommand("teleop", "drive with the keyboard; the steps are recorded as teacher steps");
  add_link_options(sub, o->link);
  add_agent_options(sub, *agent);
  add_seed_option(sub, o->link, "simulator seed");
  sub->add_option("--steps", o->steps, "stop after this many steps")->capture_default_str()->check(CLI::Range(1ull, 100000000ull));
  sub->add_option("--resume", o->resume, "start from this saved table")->check(CLI::ExistingFile);
  sub->add_option("--save", o->save, "save the table here when done")->capture_default_str();
  return {sub, [o, agent](std::ostream& out, std::ostream& err) {
    teleop_opts t = *o;
    if (const auto built = build_agent(*agent, t.agent, t.bands); !built) return usage(err, built.error().message);
    t.agent.seed = experiment::agent_seed(t.link.seed);
    t.encoder = encoder_of(*agent);
    return run_teleop(t, out, err);
  }};
}

}  // namespace rprime::host::cli
