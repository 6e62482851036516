// `rprime eval`: a saved table run greedily from fresh start poses (or on
// a robot), with the evaluation report and, with --out, its files.
#include "common.hpp"

#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "rprime/experiment/eval_report.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/host/outputs.hpp"
#include "rprime/host/policy_file.hpp"

namespace rprime::host::cli {
namespace {

struct eval_opts {
  experiment::link_options link;
  std::string table;
  std::uint32_t episodes = 10;
  std::uint32_t steps = 2000;
  bool full_length = false;     // accepted for old scripts: full length is the default
  bool end_when_stuck = false;  // end an episode where it gets stuck
  std::string out;              // write trajectory.csv, world.json, summary.json, trajectory.png here
  view_options view;
};

int do_eval(const eval_opts& o, std::ostream& out, std::ostream& err) {
  const auto s = inspect_policy(o.table);
  if (!s) return usage(err, s.error().message);
  const core::image_info& info = s.value();
  experiment::encoder_kind enc = experiment::encoder_kind::three;
  (void)experiment::encoder_of_id(info.encoder_id, enc);  // inspect_policy accepted it
  auto ctrl = std::make_unique<experiment::runtime_controller>(enc);  // the image's encoder and (below) whole configuration
  core::agent_config ac = info.config;
  ac.seed = experiment::agent_seed(o.link.seed);
  if (ctrl->configure(ac) != core::status::ok || ctrl->configure_bands(info.bands) != core::status::ok) {
    return usage(err, "'" + o.table + "': its saved configuration is invalid");
  }
  const auto l = load_policy(o.table, *ctrl);
  if (!l) return usage(err, l.error().message);
  out << "rprime eval: " << o.table << " (" << core::to_string(info.config.algo) << ", encoder " << to_string(enc)
      << (info.config.interpolate ? ", interpolated" : "");
  if (!core::is_q_learning(info.config.algo)) out << ", rho " << fixed(info.rho.to_double(), 3);  // Q has no rho
  out << ")\n";

  experiment::eval_summary sum;
  const bool real = !o.link.serial.empty() || !o.link.tcp.empty() || !o.link.can.empty();
  if (real && !o.out.empty()) return usage(err, "--out: the trajectory needs the simulator's ground truth (not a robot link)");
  std::vector<experiment::eval_point> points;
  sim::world w;
  if (!real) {
    sim::robot_config rc;
    if (const auto loaded = experiment::load_sim_setup(o.link, w, rc); !loaded) return usage(err, loaded.error().message);
    if (!o.out.empty()) {
      if (const auto d = make_dir(o.out); !d) return usage(err, "--out: " + d.error().message);
    }
    out << "  world '" << w.name << "', " << o.episodes << " start poses x " << o.steps << " steps, seed "
        << o.link.seed << (o.end_when_stuck ? ", episodes end when stuck" : ", full length") << "\n";
    experiment::eval_options eo;
    eo.episodes = o.episodes;
    eo.steps = o.steps;
    eo.end_when_stuck = o.end_when_stuck;
    eo.trajectory = o.out.empty() ? nullptr : &points;
    live_view watch;
    if (const auto viewing = watch.start(o.view, w, rc, "eval", *ctrl, out); !viewing) {
      return usage(err, viewing.error().message);
    }
    eo.watch = watch.sink();
    if (const auto evaluated = experiment::evaluate_greedy(w, rc, *ctrl, experiment::eval_seed(o.link.seed), eo, sum); !evaluated) {
      return failure(err, evaluated.error().message);
    }
  } else {
    auto opened = open_robot_link(o.link);
    if (!opened) return usage(err, opened.error().message);
    const std::unique_ptr<experiment::robot_link> link = std::move(opened).value();
    live_view watch;
    if (const auto viewing = start_view(o.view, *link, "eval", *ctrl, watch, out); !viewing) {
      return usage(err, viewing.error().message);
    }
    experiment::phase_runner ss(*link, *ctrl);
    experiment::eval_recorder rec(experiment::eval_rules{}, o.end_when_stuck);
    const experiment::phase_result r = ss.run(experiment::phase::eval, o.steps, &rec);
    ss.stop_robot();
    link->close();
    sum.add(rec.episode());
    if (r.reason == experiment::phase_end::link_down) return failure(err, "stopped: " + r.message);
  }
  if (experiment::interrupted()) {
    out << "interrupted; robot stopped\n";
    return interrupted_exit_code();
  }
  experiment::print_eval_report(out, sum, !real);
  if (o.out.empty()) return exit_ok;
  std::ostringstream traj;
  experiment::write_eval_trajectory_csv(traj, points);
  // Every text first, then the files (write_outputs).
  std::vector<output_file> files;
  files.push_back({"trajectory.csv", traj.str()});
  files.push_back({"world.json", world_json(w)});
  files.push_back({"summary.json", experiment::eval_summary_json(sum, o.table, w.name, o.link.seed, o.steps, !o.end_when_stuck)});
  std::vector<std::string> errors;
  for (const auto& f : write_outputs(o.out, files, errors)) out << "  wrote: " << f << "\n";
  for (const auto& m : errors) err << "rprime: " << m << "\n";
  if (errors.empty()) run_plots(o.out, out);
  return errors.empty() ? exit_ok : exit_failure;
}

}  // namespace

command add_eval(CLI::App& app) {
  auto o = std::make_shared<eval_opts>();
  CLI::App* sub = app.add_subcommand("eval", "run a saved table greedily and report collisions and distance");
  sub->add_option("FILE", o->table, "policy image")->required()->check(CLI::ExistingFile);
  add_link_options(sub, o->link);
  add_seed_option(sub, o->link, "seed of the evaluation start poses and noise");
  sub->add_option("--episodes", o->episodes, "start poses (simulator)")->capture_default_str()->check(CLI::Range(1u, 100000u));
  sub->add_option("--steps", o->steps, "steps per episode")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  sub->add_flag("--full-length", o->full_length, "every episode runs all --steps (the default; kept for old scripts)");
  sub->add_flag("--end-when-stuck,--eval-end-when-stuck", o->end_when_stuck,
                 "end an episode where it gets stuck (pinned: 50 collision steps in a row)");
  sub->add_option("--out", o->out, "also write trajectory.csv, world.json, summary.json and trajectory.png (every episode over the map) here");
  add_view_options(sub, o->view);
  return {sub, [o](std::ostream& out, std::ostream& err) { return do_eval(*o, out, err); }};
}

}  // namespace rprime::host::cli
