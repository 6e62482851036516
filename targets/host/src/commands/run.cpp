// `rprime run`: the plain controller loop on the simulator or a robot,
// greedy or learning, with a per-step log and checkpoints.
#include "common.hpp"

#include <memory>

#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/host/preflight.hpp"

namespace rprime::host::cli {
namespace {

struct run_opts {
  experiment::link_options link;
  agent_opts agent;
  std::string table;
  bool learn = false;
  std::uint64_t steps = 1000;
  std::string log;
  std::string save;
  std::uint64_t checkpoint_every = 0;
  view_options view;
};

int do_run(const run_opts& o, std::ostream& out, std::ostream& err) {
  core::agent_config ac;
  core::band_config bc;
  if (const auto built = build_agent(o.agent, ac, bc); !built) return usage(err, built.error().message);
  experiment::encoder_kind enc = encoder_of(o.agent);
  if (!o.table.empty()) {
    const auto s = inspect_policy(o.table);
    if (!s) return usage(err, "--table " + s.error().message);
    const core::image_info& info = s.value();
    ac = info.config;  // a saved table runs with the configuration (and encoder) it was trained with
    bc = info.bands;
    (void)experiment::encoder_of_id(info.encoder_id, enc);
  }
  auto ctrl = std::make_unique<experiment::runtime_controller>(enc);
  ac.seed = experiment::agent_seed(o.link.seed);
  if (ctrl->configure(ac) != core::status::ok || ctrl->configure_bands(bc) != core::status::ok) {
    return usage(err, "configuration refused by the controller");
  }
  if (!o.table.empty()) {
    const auto s = load_policy(o.table, *ctrl);
    if (!s) return usage(err, "--table " + s.error().message);
  }
  const run_files files{{{"--table", o.table}},
                        {{"--save", o.learn ? o.save : std::string{}, false, true}, {"--log", o.log, true}}};
  if (const auto f = check_run_files(files); !f) return usage(err, f.error().message);
  auto opened = open_robot_link(o.link);
  if (!opened) return usage(err, opened.error().message);
  const std::unique_ptr<experiment::robot_link> link = std::move(opened).value();
  auto opened_log = open_log(o.log);
  if (!opened_log) return usage(err, opened_log.error().message);
  const std::unique_ptr<csv_log_sink> log = std::move(opened_log).value();
  out << "rprime run: " << link->describe() << (o.learn ? ", learning" : ", greedy") << "\n";
  live_view watch;
  if (const auto viewing = start_view(o.view, *link, "run", *ctrl, watch, out); !viewing) {
    return usage(err, viewing.error().message);
  }
  experiment::phase_runner s(*link, *ctrl);
  experiment::metrics_recorder metrics;
  progress_sink progress("run", o.steps);
  fanout_sink sinks;
  sinks.add(watch.sink());
  sinks.add(&metrics);
  sinks.add(log.get());
  sinks.add(&progress);
  std::unique_ptr<checkpoint_sink> ckpt;
  const std::string ckpt_path = o.save;
  if (o.checkpoint_every > 0 && !ckpt_path.empty()) {
    ckpt = std::make_unique<checkpoint_sink>(*ctrl, ckpt_path, o.checkpoint_every);
    sinks.add(ckpt.get());
  }
  const experiment::phase p = o.learn ? experiment::phase::learn : experiment::phase::run;
  const experiment::phase_result r = s.run(p, o.steps, &sinks);
  s.stop_robot();
  link->close();
  progress.finish();
  metrics.finish();
  const bool log_failed = log && !log->close();
  if (log_failed) err << "rprime: " << log->error() << "\n";
  if (r.reason == experiment::phase_end::interrupted) {
    return interrupted_exit(out, err, *ctrl, o.learn ? o.save : std::string{}, r.steps);
  }
  const experiment::phase_counts& t = metrics.totals(p);
  print_phase(out, o.learn ? "learning" : "greedy", t, link->simulator() != nullptr);
  out << "  collisions per 1000 steps: " << fixed(t.steps ? 1000.0 * static_cast<double>(t.collisions) / static_cast<double>(t.steps) : 0.0, 1)
      << "\n  rho: " << fixed(ctrl->rho_double(), 3) << "\n";
  if (r.reason == experiment::phase_end::link_down) return failure(err, "stopped: " + r.message);
  if (o.learn && !o.save.empty()) {
    const auto fs = save_policy(o.save, *ctrl);
    if (!fs) return failure(err, fs.error().message);
    out << "  saved table: " << o.save << "\n";
  }
  if (log_failed) return failure(err, "the --log file '" + o.log + "' is incomplete");
  if (!o.log.empty()) out << "  log: " << o.log << "\n";
  return exit_ok;
}

}  // namespace

command add_run(CLI::App& app) {
  auto o = std::make_shared<run_opts>();
  CLI::App* sub = app.add_subcommand("run", "the plain controller loop, as an onboard computer runs it");
  add_link_options(sub, o->link);
  add_agent_options(sub, o->agent);
  add_seed_option(sub, o->link, "seed of the simulator and the controller's random streams");
  sub->add_option("--table", o->table, "policy image to run (its saved configuration is used)")->check(CLI::ExistingFile);
  sub->add_flag("--learn", o->learn, "keep learning (epsilon-greedy) instead of running greedily");
  sub->add_option("--steps", o->steps, "control steps (100 ms each)")->capture_default_str()->check(CLI::Range(1ull, 100000000ull));
  sub->add_option("--log", o->log, "write every step (readings, state, phi, action, reward, rho) to this CSV file");
  sub->add_option("--save", o->save, "with --learn: save the table here at the end (and on Ctrl-C)");
  sub->add_option("--checkpoint-every", o->checkpoint_every, "with --save: also save every N steps");
  add_view_options(sub, o->view);
  return {sub, [o](std::ostream& out, std::ostream& err) { return do_run(*o, out, err); }};
}

}  // namespace rprime::host::cli
