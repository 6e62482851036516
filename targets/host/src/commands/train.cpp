// `rprime train`: the teacher phase and learning on the simulator or a
// robot, then the table, windows.csv, trajectory.csv, summary.json, plots.
#include "common.hpp"

#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/experiment/teacher.hpp"
#include "rprime/experiment/variants.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/outputs.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/host/preflight.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host::cli {
namespace {

struct train_opts {
  experiment::link_options link;
  agent_opts agent;
  std::uint64_t teacher_steps = 2000;
  std::uint64_t steps = 8000;
  std::string save;
  std::string resume;
  std::string out = "rprime-out";
  std::uint64_t checkpoint_every = 0;
  std::string log;
  bool no_plot = false;
  bool teacher_given = false;
  view_options view;
  bool paper = false;             // --paper: the paper's learner, as the learner options say
  std::string variant = "default";  // otherwise this registered variant (experiment/variants.hpp)
  bool steps_given = false;
  std::string learner_option;     // a learner option given on the command line ("" if none)
};

int do_train(train_opts o, std::ostream& out, std::ostream& err) {
  core::agent_config ac;
  core::band_config bc;
  if (const auto built = build_agent(o.agent, ac, bc); !built) return usage(err, built.error().message);
  experiment::encoder_kind enc = encoder_of(o.agent);
  const experiment::variant_def* variant = nullptr;
  if (!o.paper) {
    if (!o.learner_option.empty()) {
      return usage(err, o.learner_option + " sets the paper's learner: add --paper (the default learner is --variant " +
                            o.variant + ")");
    }
    experiment::arm_def arm;
    if (const auto parsed = experiment::parse_arm(o.variant, arm); !parsed)
      return usage(err, "--variant: " + parsed.error().message);
    if (arm.reflex || arm.is_reference()) {
      return usage(
          err, "--variant: " + o.variant +
                   ": a learner variant without +reflex (the reference arm and the reflex are for rprime experiment)");
    }
    if (arm.variant->experiment_only) {
      return usage(err, "--variant " + o.variant + ": a research arm of rprime experiment only");
    }
    variant = arm.variant;
    experiment::run_spec rs;
    rs.agent = ac;
    rs.bands = bc;
    variant->apply(rs);
    ac = rs.agent;
    bc = rs.bands;
    enc = rs.encoder;
    if (!o.steps_given) o.steps = 20000;  // the recommended learner's length (the paper's is 8000)
    if (!o.resume.empty()) {
      const auto s = inspect_policy(o.resume);
      if (!s) return usage(err, "--resume " + s.error().message);
      const core::image_info& info = s.value();
      if (info.encoder_id != static_cast<std::uint8_t>(enc)) {
        return usage(err, "--resume " + o.resume + ": trained by another learner (encoder id " +
                              std::to_string(unsigned{info.encoder_id}) + "); a table of the paper's learner resumes with --paper");
      }
    }
  }
  ac.seed = experiment::agent_seed(o.link.seed);
  auto ctrl = std::make_unique<experiment::runtime_controller>(enc);
  if (ctrl->configure(ac) != core::status::ok || ctrl->configure_bands(bc) != core::status::ok) {
    return usage(err, "configuration refused by the controller");
  }
  if (!o.resume.empty()) {
    core::image_info info;
    const auto s = load_policy(o.resume, *ctrl, &info);
    if (!s) return usage(err, "--resume " + s.error().message);
    if (info.config.algo != ac.algo) {
      err << "rprime: warning: " << o.resume << " was trained with --algo " << core::to_string(info.config.algo)
          << "; continuing with " << core::to_string(ac.algo) << "\n";
    }
    if (!o.teacher_given) o.teacher_steps = 0;  // the teacher already played
  }
  if (const auto d = make_dir(o.out); !d) return usage(err, "--out: " + d.error().message);
  if (o.save.empty()) o.save = o.out + "/table.rpt";
  const run_files files{{{"--resume", o.resume}},
                        {{"--save", o.save, false, true}, {"--out", o.out + "/summary.json"}, {"--log", o.log, true}}};
  if (const auto f = check_run_files(files); !f) return usage(err, f.error().message);

  auto opened = open_robot_link(o.link);
  if (!opened) return usage(err, opened.error().message);
  const std::unique_ptr<experiment::robot_link> link = std::move(opened).value();
  // world.json is made before the run: a map too large for this machine's
  // memory stops here, before anything is learned or written.
  std::string world_text;
  if (link->simulator() != nullptr) world_text = world_json(link->simulator()->get_world());
  auto opened_log = open_log(o.log);
  if (!opened_log) return usage(err, opened_log.error().message);
  const std::unique_ptr<csv_log_sink> log = std::move(opened_log).value();
  out << "rprime train: " << core::to_string(ac.algo) << " on " << link->describe() << ", seed " << o.link.seed
      << "\n";
  out << "  learner: " << (variant != nullptr ? std::string("--variant ") + variant->name + " (" + variant->description + ")"
                                              : std::string("--paper (Faria & Romero's setup)"))
      << "\n";
  if (ctrl->encoder() != experiment::encoder_kind::three || core::image_version_for(ac) != 1) {
    out << "  variant: encoder " << to_string(ctrl->encoder()) << (ac.interpolate ? ", interpolated" : ", crisp");
    if (ac.interpolate && ac.prune != 0) out << " (top " << unsigned{ac.prune} << ")";
    out << ", phi^" << unsigned{ac.phi_power} << ", rho0 " << fixed(ac.rho_init.to_double(), 1);
    if (ac.beta_anneal != 0) out << ", rho rate annealed tau " << ac.beta_anneal;
    if (core::is_differential(ac.algo)) out << ", eta " << fixed(ac.diffq.eta.to_double(), 3);
    out << "\n";
  }
  out << "  " << o.teacher_steps << " teacher steps (scripted avoider) + " << o.steps << " learning steps"
      << (o.resume.empty() ? "" : ", resumed from " + o.resume) << "\n";

  live_view watch;
  if (const auto viewing = start_view(o.view, *link, "train", *ctrl, watch, out); !viewing) {
    return usage(err, viewing.error().message);
  }
  experiment::phase_runner s(*link, *ctrl);
  experiment::metrics_recorder metrics;
  trajectory_capture traj;
  progress_sink progress("train", o.teacher_steps + o.steps);
  fanout_sink sinks;
  sinks.add(watch.sink());
  sinks.add(&metrics);
  sinks.add(&traj);
  sinks.add(log.get());
  sinks.add(&progress);
  std::unique_ptr<checkpoint_sink> ckpt;
  if (o.checkpoint_every > 0) {
    ckpt = std::make_unique<checkpoint_sink>(*ctrl, o.save, o.checkpoint_every);
    sinks.add(ckpt.get());
  }
  experiment::reactive_teacher teacher;
  experiment::phase_result r = s.run(experiment::phase::teacher, o.teacher_steps, &sinks, &teacher);
  if (r.reason == experiment::phase_end::completed) r = s.run(experiment::phase::learn, o.steps, &sinks);
  s.stop_robot();
  link->close();
  progress.finish();
  metrics.finish();
  bool lost_output = log && !log->close();  // something asked for was not (fully) written: exit 1
  if (lost_output) err << "rprime: " << log->error() << "\n";
  if (ckpt && !ckpt->last_error().empty()) err << "rprime: checkpoint failed: " << ckpt->last_error() << "\n";
  // Checkpoints count generations 1, 2, ...; the final save is the next one.
  const std::uint32_t generation = ckpt ? ckpt->saved() + 1 : 0;
  if (r.reason == experiment::phase_end::interrupted) return interrupted_exit(out, err, *ctrl, o.save, s.steps(), generation);
  if (r.reason == experiment::phase_end::link_down) {
    const auto saved = save_policy(o.save, *ctrl, generation);
    if (!saved) return failure(err, "stopped: " + r.message + " (checkpoint not saved: " + saved.error().message + ")");
    return failure(err, "stopped: " + r.message + " (checkpoint saved to " + o.save + ")");
  }

  const bool truth = link->simulator() != nullptr;
  const experiment::phase_counts& tp = metrics.totals(experiment::phase::teacher);
  const experiment::phase_counts& lp = metrics.totals(experiment::phase::learn);
  print_phase(out, "teacher phase", tp, truth);
  print_phase(out, "learning phase", lp, truth);
  out << "    collision steps in the last 2000 learning steps: " << metrics.learn_tail_collisions() << "\n";
  out << "    collision steps per 500-step window:";
  for (const experiment::window_row& w : metrics.windows()) {
    if (w.ph == experiment::phase::learn) out << " " << w.collisions;
  }
  out << "\n  final rho: " << fixed(ctrl->rho_double(), 3) << "  (table CRC " << hex32(ctrl->table_crc()) << ")\n";

  const auto fs = save_policy(o.save, *ctrl, generation);
  if (!fs) return failure(err, fs.error().message);
  out << "  saved table: " << o.save << "\n";

  // Outputs for plots and scripts; the condition labels windows.csv as an experiment's would.
  experiment::condition c;
  c.world = truth ? link->simulator()->get_world().name : std::string("robot");
  c.phi = ac.phi;
  c.beta = o.agent.beta;
  c.band_scale = o.agent.band_scale;
  c.noise = truth ? link->simulator()->sonar().noise_fraction : 0.0;
  std::ostringstream windows;
  {
    experiment::csv_writer w(windows);
    experiment::write_windows_header(w);
    experiment::write_windows_rows(w, c.label(), core::to_string(ac.algo), o.link.seed, metrics.windows());
  }
  // Every text first, then the files (write_outputs).
  std::vector<output_file> outputs;
  outputs.push_back({"windows.csv", windows.str()});
  if (truth) {
    std::ostringstream t;
    write_trajectory_csv(t, core::to_string(ac.algo), o.link.seed, traj.points);
    outputs.push_back({"trajectory.csv", t.str()});
    outputs.push_back({"world.json", std::move(world_text)});
  }
  nlohmann::ordered_json j;
  j["schema"] = "rprime-train/1";
  j["learner"] = variant != nullptr ? variant->name : "paper";
  j["algo"] = core::to_string(ac.algo);
  j["encoder"] = to_string(ctrl->encoder());
  j["interpolate"] = ac.interpolate;
  j["prune"] = ac.prune;
  j["phi_power"] = ac.phi_power;
  j["rho_init"] = ac.rho_init.to_double();
  j["beta_anneal"] = ac.beta_anneal;
  j["eta"] = ac.diffq.eta.to_double();
  j["world"] = c.world;
  j["seed"] = o.link.seed;
  j["teacher_steps"] = tp.steps;
  j["teacher_collisions"] = tp.collisions;
  j["teacher_contacts"] = tp.contacts;
  j["learn_steps"] = lp.steps;
  j["learn_collisions"] = lp.collisions;
  j["learn_contacts"] = lp.contacts;
  j["learn_collisions_last2000"] = metrics.learn_tail_collisions();
  j["learn_distance_m"] = lp.distance_mm / 1000.0;
  j["learn_forward_fraction"] = lp.forward_fraction();
  j["final_rho"] = ctrl->rho_double();
  j["table"] = o.save;
  j["table_crc"] = hex32(ctrl->table_crc());
  outputs.push_back({"summary.json", j.dump(2) + "\n"});
  std::vector<std::string> errors;
  for (const auto& w : write_outputs(o.out, outputs, errors)) out << "  wrote: " << w << "\n";
  for (const auto& m : errors) err << "rprime: " << m << "\n";
  if (!errors.empty()) lost_output = true;
  if (!o.no_plot) run_plots(o.out, out);
  return lost_output ? exit_failure : exit_ok;
}

}  // namespace

command add_train(CLI::App& app) {
  auto o = std::make_shared<train_opts>();
  CLI::App* sub = app.add_subcommand("train", "teacher phase + learning, then save the table, summary and plots");
  add_link_options(sub, o->link);
  add_agent_options(sub, o->agent);
  add_seed_option(sub, o->link, "seed of the simulator and the controller's random streams");
  auto* teach_opt = sub->add_option("--teacher-steps", o->teacher_steps,
                                      "steps driven by the scripted avoider (the paper's keyboard); 0 with --resume")
                        ->capture_default_str()
                        ->check(CLI::Range(0ull, 100000000ull));
  auto* train_steps = sub->add_option("--steps", o->steps, "learning steps after the teacher (default 20000; 8000 with --paper)")
                          ->check(CLI::Range(0ull, 100000000ull));
  auto* paper_flag = sub->add_flag("--paper", o->paper,
                                     "the paper's learner (R', 65 states, its rewards, 8000 steps): the learner options "
                                     "below describe it; without --paper they are refused");
  std::string train_variants = "the learner (without --paper): ";
  for (const experiment::variant_def& v : experiment::variants()) {
    if (!v.experiment_only) train_variants += std::string("\n    ") + v.name + ": " + v.description;
  }
  sub->add_option("--variant", o->variant, train_variants)->capture_default_str()->excludes(paper_flag);
  // The learner options add_agent_options() registered: only with --paper.
  std::vector<CLI::Option*> train_learner_opts;
  for (CLI::Option* opt : sub->get_options()) {
    const std::string n = opt->get_name();
    for (const char* l : {"--algo", "--encoder", "--interpolate", "--prune", "--phi-power", "--rho-init", "--beta-anneal",
                          "--eta", "--beta", "--phi", "--band-scale", "--alpha", "--epsilon", "--gamma", "--boundaries",
                          "--half-widths", "--rewards"}) {
      if (n == l) train_learner_opts.push_back(opt);
    }
  }
  sub->add_option("--save", o->save, "where to save the table (default OUT/table.rpt)");
  sub->add_option("--resume", o->resume, "continue from this saved table")->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output directory: table, windows.csv, trajectory.csv, summary.json, plots")->capture_default_str();
  sub->add_option("--checkpoint-every", o->checkpoint_every, "also save the table every N steps");
  sub->add_option("--log", o->log, "write every step to this CSV file");
  sub->add_flag("--no-plot", o->no_plot, "do not run tools/plot.py");
  add_view_options(sub, o->view);
  return {sub, [o, teach_opt, train_steps, train_learner_opts](std::ostream& out, std::ostream& err) {
    train_opts t = *o;
    t.teacher_given = teach_opt->count() > 0;
    t.steps_given = train_steps->count() > 0;
    for (const CLI::Option* opt : train_learner_opts) {
      if (opt->count() > 0 && t.learner_option.empty()) t.learner_option = opt->get_name();
    }
    return do_train(t, out, err);
  }};
}

}  // namespace rprime::host::cli
