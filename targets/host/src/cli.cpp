#include "rprime/host/cli.hpp"

#include <CLI/CLI.hpp>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rprime/core/policy_image.hpp"
#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/eval_report.hpp"
#include "rprime/experiment/experiment.hpp"
#include "rprime/host/export_table.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/host/jobs.hpp"
#include "rprime/experiment/metrics.hpp"
#include "rprime/host/outputs.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/host/preflight.hpp"
#include "rprime/host/progress.hpp"
#include "rprime/host/robot_link.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/session.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/host/sinks.hpp"
#include "rprime/experiment/teacher.hpp"
#include "rprime/host/teleop.hpp"
#include "rprime/posix/process.hpp"
#include "rprime/version.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host {
namespace {

// ---------------------------------------------------------------- options

struct agent_opts {
  std::string algo = "rprime";
  double alpha = 0.2;
  double beta = 0.001;
  double epsilon = 0.1;
  double gamma = 0.9;
  std::string phi = "reached";
  std::vector<int> boundaries{450, 900, 1675};
  std::vector<int> half_widths{75, 150, 250};
  double band_scale = 1.0;
  std::vector<double> rewards{100, 50, 50, -50, -700};
  // Variants beyond the paper (defaults: the paper's behaviour).
  int phi_power = 1;
  double rho_init = 0.0;
  std::uint32_t beta_anneal = 0;
  double eta = 0.125;
  bool interpolate = false;
  int prune = 0;
  std::string encoder = "three";
};

// The registered algorithms' names (core::algorithms), in enum order.
const std::vector<std::string> algo_names = [] {
  std::vector<std::string> v;
  for (const core::algorithm_info& i : core::algorithms) v.emplace_back(i.name);
  return v;
}();
// "r, rprime, ..." for messages.
std::string algo_list() {
  std::string out;
  for (const auto& n : algo_names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// pre: s is one of algo_names (CLI11 or the caller checked it).
core::algorithm parse_algo(const std::string& s) {
  const core::algorithm_info* i = core::find_algorithm(s.c_str());
  return i != nullptr ? i->algo : core::algorithm::rprime;
}
encoder_kind encoder_of(const agent_opts& a) {
  encoder_kind e = encoder_kind::three;
  (void)parse_encoder(a.encoder, e);  // CLI11 checked the name
  return e;
}
core::phi_source parse_phi(const std::string& s) {
  return s == "acted" ? core::phi_source::acted : core::phi_source::reached;
}

// An unsigned option's text: CLI11 would wrap "-1" to 2^64 - 1.
std::string no_minus_sign(const std::string& text) {
  if (text.find('-') != std::string::npos) return "must be a non-negative integer, not '" + text + "'";
  return {};
}

void add_link_options(CLI::App* app, link_options& o) {
  app->add_option("--world", o.world,
                  "simulated world: a shipped world's name (corridor, ...) or a .toml / ARIA .map file")
      ->capture_default_str();
  app->add_option("--robot", o.robot, "robot file (TOML: action velocities, limits, sonar poses); default Pioneer 1");
  app->add_flag("--allow-outside-includes", o.allow_outside_includes,
                "let a world file's `map = ...` include a file outside the world file's directory");
  app->add_option("--noise", o.noise_fraction, "sonar noise sigma as a fraction of the range (simulator), e.g. 0.01")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--serial", o.serial, "drive a PSOS robot on this serial device instead of the simulator");
  app->add_option("--baud", o.baud, "serial baud rate, 50 to 4000000")->capture_default_str()->check(CLI::Range(50u, 4000000u));
  app->add_option("--tcp", o.tcp, "drive a PSOS robot at HOST:PORT instead of the simulator");
  app->add_option("--robot-profile", o.robot_profile,
                  "with --serial/--tcp: decode the robot as this model whatever its SYNC2 subclass says "
                  "(psos1m, pionat, p2dx, p2at, p3dx, p3at, amigo); default: by the subclass, refusing unknown ones");
  app->add_option("--can", o.can, "drive a CAN robot on this SocketCAN interface instead of the simulator");
  app->add_option("--give-up", o.give_up_s,
                  "--serial/--tcp/--can: after a link loss, wait this many seconds for the robot, then stop (exit 1)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  app->add_flag("--safety-reflex", o.safety_reflex,
                "HAL-side safety reflex: never drive forward when the front reads nearest (< 450 mm) and a bump "
                "was seen in the last 1000 ms (backward instead); off by default, never part of the paper's setup");
}

void add_agent_options(CLI::App* app, agent_opts& a, bool with_algo_and_beta = true) {
  if (with_algo_and_beta) {
    app->add_option("--algo", a.algo, "learning rule: " + algo_list() + " (the paper's is rprime)")
        ->capture_default_str()
        ->check(CLI::IsMember(algo_names));
    app->add_option("--encoder", a.encoder, "state encoder: three (the paper's left/front/right, 65 states) or seven "
                                            "(every disc, 16385 states)")
        ->capture_default_str()
        ->check(CLI::IsMember({"three", "seven"}));
    app->add_flag("--interpolate", a.interpolate,
                  "fuzzy state interpolation: values and updates shared by the neighbouring states by membership");
    app->add_option("--prune", a.prune, "with --interpolate: keep the K heaviest neighbour states (0: all)")
        ->capture_default_str()
        ->check(CLI::Range(0, 128));
    app->add_option("--phi-power", a.phi_power, "weighted rules: r' = phi^K * r, K in 1..4 (1: the paper)")
        ->capture_default_str()
        ->check(CLI::Range(1, 4));
    app->add_option("--rho-init", a.rho_init, "initial average reward rho (R/R'/DiffQ; 0: the paper)")
        ->capture_default_str()
        ->check(CLI::Range(-1000.0, 1000.0));
    app->add_option("--beta-anneal", a.beta_anneal,
                    "anneal the rho rate: beta / (1 + t/TAU), t = table updates (0: constant, the paper)")
        ->capture_default_str();
    app->add_option("--eta", a.eta, "DiffQ: rho += eta * alpha * delta, (0, 1]")->capture_default_str();
    app->add_option("--beta", a.beta, "rho learning rate beta (R/R'), (0, 1]")->capture_default_str();
    app->add_option("--phi", a.phi, "phi source for R'/Q': reached (paper Fig. 6) or acted")
        ->capture_default_str()
        ->check(CLI::IsMember({"reached", "acted"}));
    app->add_option("--band-scale", a.band_scale, "multiply the fuzzy band half-widths by this")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
  }
  app->add_option("--alpha", a.alpha, "table learning rate alpha, (0, 1]")->capture_default_str();
  app->add_option("--epsilon", a.epsilon, "exploration probability epsilon, [0, 1]")->capture_default_str();
  app->add_option("--gamma", a.gamma, "discount gamma (Q/Q' only), [0, 0.95]")->capture_default_str();
  app->add_option("--boundaries", a.boundaries, "fuzzy class boundaries, mm (3 values)")
      ->expected(3)
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--half-widths", a.half_widths, "fuzzy transition band half-widths, mm (3 values)")
      ->expected(3)
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--rewards", a.rewards, "rewards forward,spin_right,spin_left,backward,bump")
      ->expected(5)
      ->delimiter(',')
      ->capture_default_str();
}

bool fits_u16(int v) { return v >= 0 && v <= 65535; }

// Builds and validates the agent and band configuration.
bool build_agent(const agent_opts& a, core::agent_config& ac, core::band_config& bc, std::string& err) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(a.alpha, 1e-9, 1.0)) return err = "--alpha " + format_double(a.alpha) + ": must be in (0, 1]", false;
  if (!in(a.beta, 1e-9, 1.0)) return err = "--beta " + format_double(a.beta) + ": must be in (0, 1]", false;
  if (!in(a.epsilon, 0.0, 1.0)) return err = "--epsilon " + format_double(a.epsilon) + ": must be in [0, 1]", false;
  if (!in(a.gamma, 0.0, 0.95)) return err = "--gamma " + format_double(a.gamma) + ": must be in [0, 0.95]", false;
  if (!in(a.eta, 1e-9, 1.0)) return err = "--eta " + format_double(a.eta) + ": must be in (0, 1]", false;
  if (a.phi_power < 1 || a.phi_power > 4) return err = "--phi-power must be 1..4", false;
  if (!in(a.rho_init, -1000.0, 1000.0)) return err = "--rho-init must be within [-1000, 1000]", false;
  if (a.prune < 0 || a.prune > 128) return err = "--prune must be 0..128", false;
  if (a.prune != 0 && !a.interpolate) return err = "--prune needs --interpolate", false;
  ac = core::agent_config{};
  ac.phi_power = static_cast<std::uint8_t>(a.phi_power);
  ac.rho_init = core::q16::from_double(a.rho_init);
  ac.beta_anneal = a.beta_anneal;
  ac.diffq.eta = core::q30::from_double(a.eta);
  ac.interpolate = a.interpolate;
  ac.prune = static_cast<std::uint8_t>(a.prune);
  ac.algo = parse_algo(a.algo);
  ac.phi = parse_phi(a.phi);
  ac.alpha = core::q30::from_double(a.alpha);
  ac.r.beta = core::q30::from_double(a.beta);
  ac.epsilon = core::q30::from_double(a.epsilon);
  ac.q.gamma = core::q30::from_double(a.gamma);
  for (double r : a.rewards) {
    if (!in(r, -core::max_abs_reward, core::max_abs_reward)) {
      return err = "--rewards: " + format_double(r) + " is outside +/-" + std::to_string(core::max_abs_reward), false;
    }
  }
  ac.rewards.forward = core::q16::from_double(a.rewards[0]);
  ac.rewards.spin_right = core::q16::from_double(a.rewards[1]);
  ac.rewards.spin_left = core::q16::from_double(a.rewards[2]);
  ac.rewards.backward = core::q16::from_double(a.rewards[3]);
  ac.rewards.bump = core::q16::from_double(a.rewards[4]);
  if (const char* why = core::describe_invalid(ac)) return err = std::string("agent configuration: ") + why, false;
  for (int i = 0; i < 3; ++i) {
    const double hw = std::round(a.half_widths[static_cast<std::size_t>(i)] * a.band_scale);
    if (!fits_u16(a.boundaries[static_cast<std::size_t>(i)])) {
      return err = "--boundaries: values must be 0..65535 mm", false;
    }
    if (!(hw >= 0 && hw <= 65535)) {
      char scale[40];
      std::snprintf(scale, sizeof scale, "--band-scale %g x ", a.band_scale);
      return err = std::string(a.band_scale != 1.0 ? scale : "") + "--half-widths: each half-width must be 0..65535 mm",
             false;
    }
    bc.boundary_mm[i] = static_cast<std::uint16_t>(a.boundaries[static_cast<std::size_t>(i)]);
    bc.half_width_mm[i] = static_cast<std::uint16_t>(hw);
  }
  if (const char* why = core::describe_invalid(bc)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "fuzzy bands (boundaries %u/%u/%u mm, half-widths %u/%u/%u mm): ",
                  bc.boundary_mm[0], bc.boundary_mm[1], bc.boundary_mm[2], bc.half_width_mm[0], bc.half_width_mm[1],
                  bc.half_width_mm[2]);
    return err = std::string(buf) + why, false;
  }
  return true;
}

int usage(std::ostream& err, const std::string& msg) {
  err << "rprime: error: " << msg << "\n";
  return exit_usage;
}
int failure(std::ostream& err, const std::string& msg) {
  err << "rprime: " << msg << "\n";
  return exit_failure;
}

std::string fixed(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

// ---------------------------------------------------------------- run / train

struct run_opts {
  link_options link;
  agent_opts agent;
  std::string table;
  bool learn = false;
  std::uint64_t steps = 1000;
  std::string log;
  std::string save;
  std::uint64_t checkpoint_every = 0;
};

struct train_opts {
  link_options link;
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
  bool paper = false;             // --paper: the paper's learner, as the learner options say
  std::string variant = "default";  // otherwise this registered variant (experiment/variants.hpp)
  bool steps_given = false;
  std::string learner_option;     // a learner option given on the command line ("" if none)
};

// Saves a checkpoint after an interrupted run and reports it.
int interrupted_exit(std::ostream& out, std::ostream& err, const controller& c, const std::string& path,
                     std::uint64_t steps, std::uint32_t generation = 0) {
  out << "interrupted after " << steps << " steps; robot stopped\n";
  if (path.empty()) return interrupted_exit_code();
  const file_status s = save_policy(path, c, generation);
  if (s.ok) {
    out << "checkpoint saved: " << path << "\n";
  } else {
    err << "rprime: checkpoint not saved: " << s.message << "\n";
  }
  return interrupted_exit_code();
}

// --log: the per-step CSV sink for `path`, or none for an empty path. False,
// with the reason in `problem`, when the file cannot be opened.
bool open_log(const std::string& path, std::unique_ptr<csv_log_sink>& log, std::string& problem) {
  if (path.empty()) return true;
  log = std::make_unique<csv_log_sink>(path);
  if (log->ok()) return true;
  problem = log->error();
  return false;
}

void print_phase(std::ostream& out, const char* name, const phase_counts& p, bool truth) {
  out << "  " << name << ": " << p.steps << " steps, " << p.collisions << " collision steps (" << p.contacts
      << " contacts)";
  if (truth) out << ", " << fixed(p.distance_mm / 1000.0, 1) << " m";
  out << ", forward " << fixed(100.0 * p.forward_fraction(), 1) << "%\n";
}

int do_run(const run_opts& o, std::ostream& out, std::ostream& err) {
  core::agent_config ac;
  core::band_config bc;
  std::string problem;
  if (!build_agent(o.agent, ac, bc, problem)) return usage(err, problem);
  encoder_kind enc = encoder_of(o.agent);
  if (!o.table.empty()) {
    core::image_info info;
    const file_status s = inspect_policy(o.table, info);
    if (!s.ok) return usage(err, "--table " + s.message);
    ac = info.config;  // a saved table runs with the configuration (and encoder) it was trained with
    bc = info.bands;
    (void)encoder_of_id(info.encoder_id, enc);
  }
  auto ctrl = std::make_unique<controller>(enc);
  ac.seed = agent_seed(o.link.seed);
  if (ctrl->configure(ac) != status::ok || ctrl->configure_bands(bc) != status::ok) {
    return usage(err, "configuration refused by the controller");
  }
  if (!o.table.empty()) {
    const file_status s = load_policy(o.table, *ctrl);
    if (!s.ok) return usage(err, "--table " + s.message);
  }
  const run_files files{{{"--table", o.table}},
                        {{"--save", o.learn ? o.save : std::string{}, false, true}, {"--log", o.log, true}}};
  if (const file_status f = check_run_files(files); !f.ok) return usage(err, f.message);
  std::string e;
  auto link = open_robot_link(o.link, e);
  if (!link) return usage(err, e);
  std::unique_ptr<csv_log_sink> log;
  if (!open_log(o.log, log, e)) return usage(err, e);
  out << "rprime run: " << link->describe() << (o.learn ? ", learning" : ", greedy") << "\n";
  session s(*link, *ctrl);
  metrics_recorder metrics;
  progress_sink progress("run", o.steps);
  fanout_sink sinks;
  sinks.add(&metrics);
  sinks.add(log.get());
  sinks.add(&progress);
  std::unique_ptr<checkpoint_sink> ckpt;
  const std::string ckpt_path = o.save;
  if (o.checkpoint_every > 0 && !ckpt_path.empty()) {
    ckpt = std::make_unique<checkpoint_sink>(*ctrl, ckpt_path, o.checkpoint_every);
    sinks.add(ckpt.get());
  }
  const phase p = o.learn ? phase::learn : phase::run;
  const phase_result r = s.run(p, o.steps, &sinks);
  s.stop_robot();
  link->close();
  progress.finish();
  metrics.finish();
  const bool log_failed = log && !log->close();
  if (log_failed) err << "rprime: " << log->error() << "\n";
  if (r.reason == stop_reason::interrupted) {
    return interrupted_exit(out, err, *ctrl, o.learn ? o.save : std::string{}, r.steps);
  }
  const phase_counts& t = metrics.totals(p);
  print_phase(out, o.learn ? "learning" : "greedy", t, link->simulator() != nullptr);
  out << "  collisions per 1000 steps: " << fixed(t.steps ? 1000.0 * static_cast<double>(t.collisions) / static_cast<double>(t.steps) : 0.0, 1)
      << "\n  rho: " << fixed(ctrl->rho_double(), 3) << "\n";
  if (r.reason == stop_reason::link_down) return failure(err, "stopped: " + r.message);
  if (o.learn && !o.save.empty()) {
    const file_status fs = save_policy(o.save, *ctrl);
    if (!fs.ok) return failure(err, fs.message);
    out << "  saved table: " << o.save << "\n";
  }
  if (log_failed) return failure(err, "the --log file '" + o.log + "' is incomplete");
  if (!o.log.empty()) out << "  log: " << o.log << "\n";
  return exit_ok;
}

int do_train(train_opts o, std::ostream& out, std::ostream& err) {
  core::agent_config ac;
  core::band_config bc;
  std::string problem;
  if (!build_agent(o.agent, ac, bc, problem)) return usage(err, problem);
  encoder_kind enc = encoder_of(o.agent);
  const variant_def* variant = nullptr;
  if (!o.paper) {
    if (!o.learner_option.empty()) {
      return usage(err, o.learner_option + " sets the paper's learner: add --paper (the default learner is --variant " +
                            o.variant + ")");
    }
    arm_def arm;
    std::string why;
    if (!parse_arm(o.variant, arm, why) || arm.reflex || arm.is_reference()) {
      return usage(err, "--variant: " + (why.empty() ? o.variant + ": a learner variant without +reflex (the reference arm and the reflex are for rprime experiment)" : why));
    }
    variant = arm.variant;
    run_spec rs;
    rs.agent = ac;
    rs.bands = bc;
    variant->apply(rs);
    ac = rs.agent;
    bc = rs.bands;
    enc = rs.encoder;
    if (!o.steps_given) o.steps = 20000;  // the recommended learner's length (the paper's is 8000)
    if (!o.resume.empty()) {
      core::image_info info;
      const file_status s = inspect_policy(o.resume, info);
      if (!s.ok) return usage(err, "--resume " + s.message);
      if (info.encoder_id != static_cast<std::uint8_t>(enc)) {
        return usage(err, "--resume " + o.resume + ": trained by another learner (encoder id " +
                              std::to_string(unsigned{info.encoder_id}) + "); a table of the paper's learner resumes with --paper");
      }
    }
  }
  ac.seed = agent_seed(o.link.seed);
  auto ctrl = std::make_unique<controller>(enc);
  if (ctrl->configure(ac) != status::ok || ctrl->configure_bands(bc) != status::ok) {
    return usage(err, "configuration refused by the controller");
  }
  if (!o.resume.empty()) {
    core::image_info info;
    const file_status s = load_policy(o.resume, *ctrl, &info);
    if (!s.ok) return usage(err, "--resume " + s.message);
    if (info.config.algo != ac.algo) {
      err << "rprime: warning: " << o.resume << " was trained with --algo " << core::to_string(info.config.algo)
          << "; continuing with " << core::to_string(ac.algo) << "\n";
    }
    if (!o.teacher_given) o.teacher_steps = 0;  // the teacher already played
  }
  if (const file_status d = make_dir(o.out); !d.ok) return usage(err, "--out: " + d.message);
  if (o.save.empty()) o.save = o.out + "/table.rpt";
  const run_files files{{{"--resume", o.resume}},
                        {{"--save", o.save, false, true}, {"--out", o.out + "/summary.json"}, {"--log", o.log, true}}};
  if (const file_status f = check_run_files(files); !f.ok) return usage(err, f.message);

  std::string e;
  auto link = open_robot_link(o.link, e);
  if (!link) return usage(err, e);
  std::unique_ptr<csv_log_sink> log;
  if (!open_log(o.log, log, e)) return usage(err, e);
  out << "rprime train: " << core::to_string(ac.algo) << " on " << link->describe() << ", seed " << o.link.seed
      << "\n";
  out << "  learner: " << (variant != nullptr ? std::string("--variant ") + variant->name + " (" + variant->description + ")"
                                              : std::string("--paper (Faria & Romero's setup)"))
      << "\n";
  if (ctrl->encoder() != encoder_kind::three || core::image_version_for(ac) != 1) {
    out << "  variant: encoder " << to_string(ctrl->encoder()) << (ac.interpolate ? ", interpolated" : ", crisp");
    if (ac.interpolate && ac.prune != 0) out << " (top " << unsigned{ac.prune} << ")";
    out << ", phi^" << unsigned{ac.phi_power} << ", rho0 " << fixed(ac.rho_init.to_double(), 1);
    if (ac.beta_anneal != 0) out << ", rho rate annealed tau " << ac.beta_anneal;
    if (core::is_differential(ac.algo)) out << ", eta " << fixed(ac.diffq.eta.to_double(), 3);
    out << "\n";
  }
  out << "  " << o.teacher_steps << " teacher steps (scripted avoider) + " << o.steps << " learning steps"
      << (o.resume.empty() ? "" : ", resumed from " + o.resume) << "\n";

  session s(*link, *ctrl);
  metrics_recorder metrics;
  trajectory_capture traj;
  progress_sink progress("train", o.teacher_steps + o.steps);
  fanout_sink sinks;
  sinks.add(&metrics);
  sinks.add(&traj);
  sinks.add(log.get());
  sinks.add(&progress);
  std::unique_ptr<checkpoint_sink> ckpt;
  if (o.checkpoint_every > 0) {
    ckpt = std::make_unique<checkpoint_sink>(*ctrl, o.save, o.checkpoint_every);
    sinks.add(ckpt.get());
  }
  reactive_teacher teacher;
  phase_result r = s.run(phase::teacher, o.teacher_steps, &sinks, &teacher);
  if (r.reason == stop_reason::completed) r = s.run(phase::learn, o.steps, &sinks);
  s.stop_robot();
  link->close();
  progress.finish();
  metrics.finish();
  bool lost_output = log && !log->close();  // something asked for was not (fully) written: exit 1
  if (lost_output) err << "rprime: " << log->error() << "\n";
  if (ckpt && !ckpt->last_error().empty()) err << "rprime: checkpoint failed: " << ckpt->last_error() << "\n";
  // Checkpoints count generations 1, 2, ...; the final save is the next one.
  const std::uint32_t generation = ckpt ? ckpt->saved() + 1 : 0;
  if (r.reason == stop_reason::interrupted) return interrupted_exit(out, err, *ctrl, o.save, s.steps(), generation);
  if (r.reason == stop_reason::link_down) {
    const file_status saved = save_policy(o.save, *ctrl, generation);
    if (!saved.ok) return failure(err, "stopped: " + r.message + " (checkpoint not saved: " + saved.message + ")");
    return failure(err, "stopped: " + r.message + " (checkpoint saved to " + o.save + ")");
  }

  const bool truth = link->simulator() != nullptr;
  const phase_counts& tp = metrics.totals(phase::teacher);
  const phase_counts& lp = metrics.totals(phase::learn);
  print_phase(out, "teacher phase", tp, truth);
  print_phase(out, "learning phase", lp, truth);
  out << "    collision steps in the last 2000 learning steps: " << metrics.learn_tail_collisions() << "\n";
  out << "    collision steps per 500-step window:";
  for (const window_row& w : metrics.windows()) {
    if (w.ph == phase::learn) out << " " << w.collisions;
  }
  out << "\n  final rho: " << fixed(ctrl->rho_double(), 3) << "  (table CRC " << hex32(ctrl->table_crc()) << ")\n";

  const file_status fs = save_policy(o.save, *ctrl, generation);
  if (!fs.ok) return failure(err, fs.message);
  out << "  saved table: " << o.save << "\n";

  // Outputs for plots and scripts.
  experiment_spec es;
  es.algos = {ac.algo};
  condition c;
  c.world = truth ? link->simulator()->get_world().name : std::string("robot");
  c.phi = ac.phi;
  c.beta = o.agent.beta;
  c.band_scale = o.agent.band_scale;
  c.noise = truth ? link->simulator()->sonar().noise_fraction : 0.0;
  es.conditions = {c};
  es.seeds = 1;
  es.first_seed = o.link.seed;
  experiment_result res;
  res.keys = {{0, ac.algo, o.link.seed}};
  run_outcome ro;
  ro.ok = true;
  ro.teacher = tp;
  ro.learn = lp;
  ro.learn_tail_collisions = metrics.learn_tail_collisions();
  ro.final_rho = ctrl->rho_double();
  ro.windows = metrics.windows();
  ro.table_crc = ctrl->table_crc();
  res.outcomes = {ro};
  std::ostringstream windows;
  write_windows_csv(windows, es, res);
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const file_status w = write_text(o.out, name, text);
    if (w.ok) {
      written.push_back(o.out + "/" + name);
    } else {
      err << "rprime: " << w.message << "\n";
      lost_output = true;
    }
  };
  put("windows.csv", windows.str());
  if (truth) {
    std::ostringstream t;
    write_trajectory_csv(t, core::to_string(ac.algo), o.link.seed, traj.points);
    put("trajectory.csv", t.str());
    put("world.json", world_json(link->simulator()->get_world()));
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
  put("summary.json", j.dump(2) + "\n");
  for (const auto& w : written) out << "  wrote: " << w << "\n";
  if (!o.no_plot) run_plots(o.out, out);
  return lost_output ? exit_failure : exit_ok;
}

// ---------------------------------------------------------------- eval

struct eval_opts {
  link_options link;
  std::string table;
  std::uint32_t episodes = 10;
  std::uint32_t steps = 2000;
  bool full_length = false;     // accepted for old scripts: full length is the default
  bool end_when_stuck = false;  // end an episode where it gets stuck
  std::string out;              // write trajectory.csv, world.json, summary.json, trajectory.png here
};

int do_eval(const eval_opts& o, std::ostream& out, std::ostream& err) {
  core::image_info info;
  const file_status s = inspect_policy(o.table, info);
  if (!s.ok) return usage(err, s.message);
  encoder_kind enc = encoder_kind::three;
  (void)encoder_of_id(info.encoder_id, enc);  // inspect_policy accepted it
  auto ctrl = std::make_unique<controller>(enc);  // the image's encoder and (below) whole configuration
  core::agent_config ac = info.config;
  ac.seed = agent_seed(o.link.seed);
  if (ctrl->configure(ac) != status::ok || ctrl->configure_bands(info.bands) != status::ok) {
    return usage(err, "'" + o.table + "': its saved configuration is invalid");
  }
  const file_status l = load_policy(o.table, *ctrl);
  if (!l.ok) return usage(err, l.message);
  out << "rprime eval: " << o.table << " (" << core::to_string(info.config.algo) << ", encoder " << to_string(enc)
      << (info.config.interpolate ? ", interpolated" : "");
  if (!core::is_q_learning(info.config.algo)) out << ", rho " << fixed(info.rho.to_double(), 3);  // Q has no rho
  out << ")\n";

  eval_summary sum;
  const bool real = !o.link.serial.empty() || !o.link.tcp.empty() || !o.link.can.empty();
  if (real && !o.out.empty()) return usage(err, "--out: the trajectory needs the simulator's ground truth (not a robot link)");
  std::vector<eval_point> points;
  sim::world w;
  if (!real) {
    sim::robot_config rc;
    std::string e;
    if (!load_sim_setup(o.link, w, rc, e)) return usage(err, e);
    if (!o.out.empty()) {
      if (const file_status d = make_dir(o.out); !d.ok) return usage(err, "--out: " + d.message);
    }
    out << "  world '" << w.name << "', " << o.episodes << " start poses x " << o.steps << " steps, seed "
        << o.link.seed << (o.end_when_stuck ? ", episodes end when stuck" : ", full length") << "\n";
    eval_options eo;
    eo.episodes = o.episodes;
    eo.steps = o.steps;
    eo.end_when_stuck = o.end_when_stuck;
    eo.trajectory = o.out.empty() ? nullptr : &points;
    if (!evaluate_greedy(w, rc, *ctrl, eval_seed(o.link.seed), eo, sum, e)) return failure(err, e);
  } else {
    std::string e;
    auto link = open_robot_link(o.link, e);
    if (!link) return usage(err, e);
    session ss(*link, *ctrl);
    eval_recorder rec(eval_rules{}, o.end_when_stuck);
    const phase_result r = ss.run(phase::eval, o.steps, &rec);
    ss.stop_robot();
    link->close();
    sum.add(rec.episode());
    if (r.reason == stop_reason::link_down) return failure(err, "stopped: " + r.message);
  }
  if (interrupted()) {
    out << "interrupted; robot stopped\n";
    return interrupted_exit_code();
  }
  print_eval_report(out, sum, !real);
  if (o.out.empty()) return exit_ok;
  std::ostringstream traj;
  write_eval_trajectory_csv(traj, points);
  bool ok = true;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"trajectory.csv", traj.str()},
                                   {"world.json", world_json(w)},
                                   {"summary.json", eval_summary_json(sum, o.table, w.name, o.link.seed, o.steps,
                                                                      !o.end_when_stuck)}}) {
    const file_status f = write_text(o.out, name, text);
    if (f.ok) {
      out << "  wrote: " << o.out << "/" << name << "\n";
    } else {
      ok = false;
      err << "rprime: " << f.message << "\n";
    }
  }
  if (ok) run_plots(o.out, out);
  return ok ? exit_ok : exit_failure;
}

// ---------------------------------------------------------------- inspect

std::string state_name(const controller& c, std::uint16_t s) {
  if (s == c.bump_state()) return "bump";
  const char* n[4] = {"nearest", "near", "far", "farthest"};
  if (c.encoder() == encoder_kind::seven) {
    std::string out = "discs";
    for (int d = 6; d >= 0; --d) out += std::string(" ") + n[(s >> (2 * d)) & 3][0] + n[(s >> (2 * d)) & 3][1];
    return out;
  }
  return std::string("L=") + n[(s >> 4) & 3] + " F=" + n[(s >> 2) & 3] + " R=" + n[s & 3];
}

int do_inspect(const std::string& path, bool all, std::ostream& out, std::ostream& err) {
  core::image_info info;
  const file_status s = inspect_policy(path, info);
  if (!s.ok) return usage(err, s.message);
  std::unique_ptr<controller> ctrl;
  const file_status l = load_policy_as_saved(path, ctrl, info);
  if (!l.ok) return usage(err, l.message);
  const auto& c = info.config;
  out << path << ": rprime policy image, " << info.size << " bytes, generation " << info.generation << "\n"
      << "  encoder " << static_cast<unsigned>(info.encoder_id) << ", " << info.state_count << " states; algo "
      << core::to_string(c.algo) << ", phi " << core::to_string(c.phi) << "\n"
      << "  alpha " << c.alpha.to_double() << ", beta " << c.r.beta.to_double() << ", epsilon " << c.epsilon.to_double()
      << ", gamma " << c.q.gamma.to_double() << "\n"
      << "  rewards " << c.rewards.forward.to_double() << "/" << c.rewards.spin_right.to_double() << "/"
      << c.rewards.spin_left.to_double() << "/" << c.rewards.backward.to_double() << "/" << c.rewards.bump.to_double()
      << " (forward/spin_right/spin_left/backward/bump)\n"
      << "  bands " << info.bands.boundary_mm[0] << "/" << info.bands.boundary_mm[1] << "/" << info.bands.boundary_mm[2]
      << " mm, half-widths " << info.bands.half_width_mm[0] << "/" << info.bands.half_width_mm[1] << "/"
      << info.bands.half_width_mm[2] << " mm\n"
      << "  updates " << info.updates << ", rho " << fixed(info.rho.to_double(), 4) << "\n"
      << "  format version " << info.version << "; phi power " << unsigned{c.phi_power} << ", rho0 "
      << c.rho_init.to_double() << ", rho-rate anneal tau " << c.beta_anneal << ", eta " << c.diffq.eta.to_double()
      << ", " << (c.interpolate ? "interpolated" : "crisp") << ", prune " << unsigned{c.prune} << "\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-5s %-32s %9s %9s %9s %9s  %s\n", "state", "classes", "forward", "spin_r",
                "spin_l", "backward", "greedy");
  out << line;
  std::size_t shown = 0;
  for (std::uint16_t st = 0; st < ctrl->state_count(); ++st) {
    bool touched = false;
    for (std::uint8_t a = 0; a < action_count; ++a) touched = touched || ctrl->value(st, static_cast<action>(a)).raw != 0;
    if (!touched && !all) continue;
    action best = action::forward;
    for (std::uint8_t a = 1; a < action_count; ++a) {
      if (ctrl->value(st, static_cast<action>(a)) > ctrl->value(st, best)) best = static_cast<action>(a);
    }
    std::snprintf(line, sizeof line, "  %-5u %-32s %9.2f %9.2f %9.2f %9.2f  %s\n", st, state_name(*ctrl, st).c_str(),
                  ctrl->value_double(st, action::forward), ctrl->value_double(st, action::spin_right),
                  ctrl->value_double(st, action::spin_left), ctrl->value_double(st, action::backward),
                  touched ? to_string(best) : "-");
    out << line;
    ++shown;
  }
  out << "  " << shown << " of " << ctrl->state_count() << " states shown" << (all ? "" : " (states never updated are left out; --all shows them)") << "\n";
  return exit_ok;
}

// ---------------------------------------------------------------- experiment

struct experiment_opts {
  std::uint32_t seeds = 30;
  std::uint64_t first_seed = 1;
  std::vector<std::string> algos{"r", "rprime"};
  std::vector<std::string> phis{"reached"};
  std::vector<double> betas{0.001};
  std::vector<double> band_scales{1.0};
  std::vector<double> noises{0.01};
  std::vector<std::string> worlds{"corridor"};
  bool sweep = false;
  std::uint32_t teacher_steps = 2000;
  std::uint32_t steps = 8000;
  std::uint32_t eval_episodes = 10;
  std::uint32_t eval_steps = 2000;
  bool eval_full_length = false;  // accepted for old scripts: full length is the default
  bool eval_end_when_stuck = false;
  agent_opts agent;
  std::string robot;
  unsigned jobs = 0;
  std::string out = "rprime-out";
  bool no_plot = false;
  std::vector<std::string> variants;  // arms by variant name (instead of --algo)
  bool algo_given = false;
  std::string validation_world = "holdout";
  std::string win_metric = "learn_collisions_per_m";
  std::string emit_jobs;  // write one command line per run to this file
  std::string results;    // results folder of --emit-jobs / --job (default OUT/results)
  long long job = -1;     // run only this run index, into the results folder
  std::string merge;      // a results folder to merge into OUT
  std::string load_runs;  // internal (--merge): load the runs from this folder instead of running
  std::string program;    // the rprime executable the job lines name (default: this one)
};

// The sweep's arguments, canonical and complete: parsing them again gives
// the same experiment_spec (doubles printed to round-trip exactly).
std::vector<std::string> canonical_args(const experiment_opts& o, const experiment_spec& spec) {
  auto d = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  auto join = [](const std::vector<std::string>& xs) {
    std::string s;
    for (const auto& x : xs) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  auto joind = [&](const std::vector<double>& xs) {
    std::vector<std::string> t;
    t.reserve(xs.size());
    for (double x : xs) t.push_back(d(x));
    return join(t);
  };
  auto joini = [&](const std::vector<int>& xs) {
    std::vector<std::string> t;
    t.reserve(xs.size());
    for (int x : xs) t.push_back(std::to_string(x));
    return join(t);
  };
  std::vector<std::string> arms;
  for (const arm_def& a : arm_list(spec)) arms.push_back(a.name);
  std::vector<std::string> a{"--sweep",
                             "--seeds", std::to_string(o.seeds),
                             "--first-seed", std::to_string(o.first_seed),
                             "--variant", join(arms),
                             "--phi", join(o.phis),
                             "--beta", joind(o.betas),
                             "--band-scale", joind(o.band_scales),
                             "--noise", joind(o.noises),
                             "--world", join(o.worlds),
                             "--teacher-steps", std::to_string(o.teacher_steps),
                             "--steps", std::to_string(o.steps),
                             "--eval-episodes", std::to_string(o.eval_episodes),
                             "--eval-steps", std::to_string(o.eval_steps),
                             "--alpha", d(o.agent.alpha),
                             "--epsilon", d(o.agent.epsilon),
                             "--gamma", d(o.agent.gamma),
                             "--boundaries", joini(o.agent.boundaries),
                             "--half-widths", joini(o.agent.half_widths),
                             "--rewards", joind(o.agent.rewards),
                             "--validation-world", o.validation_world,
                             "--win-metric", o.win_metric};
  if (o.eval_end_when_stuck) a.push_back("--eval-end-when-stuck");
  if (!o.robot.empty()) {
    a.push_back("--robot");
    a.push_back(o.robot);
  }
  return a;
}

std::string self_program() {
  std::string exe = posix::executable_path();
  return exe.empty() ? "rprime" : exe;
}

// Writes the sweep's outputs (CSVs, summary, trajectory, world, table, plots) into o.out.
int write_experiment_outputs(const experiment_opts& o, const experiment_spec& spec, const experiment_result& res,
                             std::size_t runs, std::ostream& out, std::ostream& err) {
  std::ostringstream runs_csv, windows_csv;
  write_runs_csv(runs_csv, spec, res);
  write_windows_csv(windows_csv, spec, res);
  std::vector<std::string> written;
  bool ok = true;
  auto put = [&](const std::string& name, const std::string& text) {
    const file_status w = write_text(o.out, name, text);
    if (w.ok) {
      written.push_back(o.out + "/" + name);
    } else {
      ok = false;
      err << "rprime: " << w.message << "\n";
    }
  };
  put("runs.csv", runs_csv.str());
  put("windows.csv", windows_csv.str());
  put("summary.json", summary_json(spec, res));
  const std::size_t traj_index = trajectory_run(spec);
  if (traj_index < res.outcomes.size()) {
    std::ostringstream t;
    write_trajectory_csv(t, arm_list(spec)[res.keys[traj_index].arm].name, res.keys[traj_index].seed,
                         res.outcomes[traj_index].trajectory);
    put("trajectory.csv", t.str());
    put("world.json", world_json(res.worlds[0]));
  }
  print_summary(out, spec, res);
  out << "\n" << runs << " runs in " << fixed(res.elapsed_s, 1) << " s\n";
  for (const auto& w : written) out << "wrote: " << w << "\n";
  if (!o.no_plot) run_plots(o.out, out);
  return ok ? exit_ok : exit_failure;
}

int do_experiment(const experiment_opts& o, std::ostream& out, std::ostream& err);

// --merge DIR: the sweep's arguments from DIR/sweep.args, the runs from DIR/runs/.
int do_merge(const experiment_opts& o, std::ostream& out, std::ostream& err) {
  std::vector<std::uint8_t> bytes;
  if (const file_status r = read_file(o.merge + "/sweep.args", bytes, std::size_t{1} << 20); !r.ok) {
    return usage(err, "--merge " + o.merge + ": no readable sweep.args there (write it with --emit-jobs): " + r.message);
  }
  std::istringstream f(std::string(bytes.begin(), bytes.end()));
  std::vector<std::string> args{"rprime", "experiment"};
  for (std::string line; std::getline(f, line);) {
    if (!line.empty()) args.push_back(line);
  }
  args.insert(args.end(), {"--load-runs", o.merge, "--out", o.out});
  if (o.no_plot) args.emplace_back("--no-plot");
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());
  return run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
}

int do_experiment(const experiment_opts& o, std::ostream& out, std::ostream& err) {
  if (!o.merge.empty()) return do_merge(o, out, err);
  if (o.algo_given && !o.variants.empty()) return usage(err, "give the arms with --algo or --variant, not both");
  if (!o.sweep) {
    auto one = [&](std::size_t n, const char* flag) -> std::string {
      return n == 1 ? std::string{} : std::string(flag) + " has " + std::to_string(n) + " values; add --sweep to sweep them";
    };
    for (const std::string& m : {one(o.phis.size(), "--phi"), one(o.betas.size(), "--beta"),
                                 one(o.band_scales.size(), "--band-scale"), one(o.noises.size(), "--noise"),
                                 one(o.worlds.size(), "--world")}) {
      if (!m.empty()) return usage(err, m);
    }
  }
  for (const auto& a : o.algos) {
    bool known = false;
    for (const auto& n : algo_names) known = known || n == a;
    if (!known) return usage(err, "--algo " + a + ": not one of " + algo_list());
  }
  for (const auto& p : o.phis) {
    if (p != "reached" && p != "acted") return usage(err, "--phi " + p + ": not reached or acted");
  }
  experiment_spec spec;
  spec.algos.clear();
  for (const auto& a : o.algos) {
    const core::algorithm al = parse_algo(a);
    bool dup = false;
    for (auto x : spec.algos) dup = dup || x == al;
    if (dup) return usage(err, "--algo " + a + " given twice");
    spec.algos.push_back(al);
  }
  for (const auto& v : o.variants) {
    arm_def d;
    std::string why;
    if (!parse_arm(v, d, why)) return usage(err, "--variant: " + why);
    for (const arm_def& x : spec.arms) {
      if (x.name == d.name) return usage(err, "--variant " + v + " given twice");
    }
    spec.arms.push_back(d);
  }
  spec.win.validation_world = o.validation_world;
  spec.win.metric = o.win_metric;
  {
    bool known = false;
    for (const auto& m : run_metrics()) known = known || o.win_metric == m.name;
    if (!known) return usage(err, "--win-metric " + o.win_metric + ": not a metric of runs.csv");
  }
  core::agent_config ac;
  core::band_config bc;
  std::string problem;
  agent_opts base = o.agent;
  if (!build_agent(base, ac, bc, problem)) return usage(err, problem);
  spec.base.agent = ac;
  spec.base.bands = bc;
  spec.base.teacher_steps = o.teacher_steps;
  spec.base.learn_steps = o.steps;
  spec.base.eval_episodes = o.eval_episodes;
  spec.base.eval_steps = o.eval_steps;
  spec.base.eval_full_length = !o.eval_end_when_stuck;
  spec.seeds = o.seeds;
  spec.first_seed = o.first_seed;
  spec.robot = o.robot;
  spec.jobs = o.jobs;
  spec.conditions.clear();
  for (const auto& w : o.worlds)
    for (const auto& p : o.phis)
      for (double b : o.betas)
        for (double bs : o.band_scales)
          for (double n : o.noises) {
            condition c;
            c.world = w;
            c.phi = parse_phi(p);
            c.beta = b;
            c.band_scale = bs;
            c.noise = n;
            spec.conditions.push_back(c);
          }
  const std::size_t arm_count = arm_list(spec).size();
  const std::size_t runs = spec.conditions.size() * arm_count * spec.seeds;
  // Every run's outcome is kept in memory (~1 KB each): bound the total.
  constexpr std::size_t max_runs = 200000;
  if (runs > max_runs) {
    return usage(err, std::to_string(runs) + " runs requested (" + std::to_string(spec.conditions.size()) +
                          " condition(s) x " + std::to_string(arm_count) + " arm(s) x " + std::to_string(spec.seeds) +
                          " seed(s)); at most " + std::to_string(max_runs) + " in one experiment");
  }
  const std::string results = o.results.empty() ? o.out + "/results" : o.results;
  if (!o.emit_jobs.empty()) {
    experiment_result plan;
    std::string e;
    if (!plan_experiment(spec, plan, e)) return usage(err, e);
    if (const file_status d = make_dir(results + "/runs"); !d.ok) return usage(err, "--results: " + d.message);
    const std::vector<std::string> args = canonical_args(o, spec);
    std::string sweep;
    for (const auto& a : args) sweep += a + "\n";
    if (const file_status w = write_text(results, "sweep.args", sweep); !w.ok) return failure(err, w.message);
    const std::string prog = o.program.empty() ? self_program() : o.program;
    std::string common = shell_quote(prog) + " experiment";
    for (const auto& a : args) common += " " + shell_quote(a);
    std::string lines;
    for (std::size_t i = 0; i < plan.keys.size(); ++i) {
      lines += common + " --job " + std::to_string(i) + " --results " + shell_quote(results) + "\n";
    }
    const std::string::size_type slash = o.emit_jobs.find_last_of('/');
    const std::string jdir = slash == std::string::npos ? "." : o.emit_jobs.substr(0, slash);
    const std::string jname = slash == std::string::npos ? o.emit_jobs : o.emit_jobs.substr(slash + 1);
    if (const file_status w = write_text(jdir, jname, lines); !w.ok) return failure(err, w.message);
    out << "rprime experiment: wrote " << plan.keys.size() << " job lines to " << o.emit_jobs << " (results into "
        << results << ")\n  run them, e.g.: parallel --jobs 2 < " << shell_quote(o.emit_jobs)
        << "\n  then:          " << shell_quote(prog) << " experiment --merge " << shell_quote(results)
        << " --out DIR\n";
    return exit_ok;
  }
  if (o.job >= 0) {
    experiment_result res;
    std::string e;
    spec.jobs = 1;
    spec.progress = false;
    const std::vector<std::size_t> only{static_cast<std::size_t>(o.job)};
    if (!run_experiment(spec, res, e, &only)) {
      if (res.interrupted) return interrupted_exit_code();
      return res.outcomes.empty() ? usage(err, e) : failure(err, e);
    }
    const run_key& k = res.keys[only[0]];
    const std::string name = run_file_name(k);
    const std::string::size_type slash = name.find_last_of('/');
    if (const file_status d = make_dir(results + "/" + name.substr(0, slash)); !d.ok) return usage(err, "--results: " + d.message);
    if (const file_status w = write_text(results + "/" + name.substr(0, slash), name.substr(slash + 1),
                                         run_json(spec, k, res.outcomes[only[0]]));
        !w.ok) {
      return failure(err, w.message);
    }
    out << "job " << o.job << ": " << arm_list(spec)[k.arm].name << " seed " << k.seed << " ("
        << spec.conditions[k.condition].label() << ") -> " << results << "/" << name << "\n";
    return exit_ok;
  }
  if (const file_status d = make_dir(o.out); !d.ok) return usage(err, "--out: " + d.message);
  if (!o.load_runs.empty()) {
    experiment_result res;
    std::string e;
    if (!plan_experiment(spec, res, e)) return usage(err, e);
    if (!load_runs(o.load_runs, spec, res, e)) return failure(err, "--merge " + o.load_runs + ": " + e);
    out << "rprime experiment: merged " << res.keys.size() << " runs from " << o.load_runs << "\n";
    return write_experiment_outputs(o, spec, res, runs, out, err);
  }
  out << "rprime experiment: " << spec.conditions.size() << " condition(s) x " << arm_count << " arm(s) x "
      << spec.seeds << " seed(s) = " << runs << " runs of " << o.teacher_steps << " teacher + " << o.steps
      << " learning steps, greedy evaluation " << o.eval_episodes << " x " << o.eval_steps << " steps"
      << (o.eval_end_when_stuck ? " (episodes end when stuck)" : " (full length)") << "\n";
  experiment_result res;
  std::string e;
  std::optional<progress_bar> bar;  // drawn once the workers run, erased when they are done
  const progress_fn show = [&bar](std::size_t done, std::size_t total) {
    if (!bar) bar.emplace("experiment", total, progress_bar::stderr_is_terminal());
    bar->update(done);
  };
  const bool ran = run_experiment(spec, res, e, nullptr, show);
  if (bar) bar->finish();
  if (!ran) {
    if (res.interrupted) {
      out << e << "\n";
      return interrupted_exit_code();
    }
    // Bad configuration is found before any run starts.
    return res.outcomes.empty() ? usage(err, e) : failure(err, e);
  }
  return write_experiment_outputs(o, spec, res, runs, out, err);
}

}  // namespace

// ---------------------------------------------------------------- main

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"rprime: R'-learning collision avoidance for a Pioneer 1 (Faria & Romero), on the simulator or a robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rprime " RPRIME_VERSION_STRING);

  run_opts ro;
  CLI::App* run = app.add_subcommand("run", "the plain controller loop, as an onboard computer runs it");
  add_link_options(run, ro.link);
  add_agent_options(run, ro.agent);
  run->add_option("--seed", ro.link.seed, "seed of the simulator and the controller's random streams")->capture_default_str()->check(no_minus_sign);
  run->add_option("--table", ro.table, "policy image to run (its saved configuration is used)")->check(CLI::ExistingFile);
  run->add_flag("--learn", ro.learn, "keep learning (epsilon-greedy) instead of running greedily");
  run->add_option("--steps", ro.steps, "control steps (100 ms each)")->capture_default_str()->check(CLI::Range(1ull, 100000000ull));
  run->add_option("--log", ro.log, "write every step (readings, state, phi, action, reward, rho) to this CSV file");
  run->add_option("--save", ro.save, "with --learn: save the table here at the end (and on Ctrl-C)");
  run->add_option("--checkpoint-every", ro.checkpoint_every, "with --save: also save every N steps");

  train_opts to;
  CLI::App* train = app.add_subcommand("train", "teacher phase + learning, then save the table, summary and plots");
  add_link_options(train, to.link);
  add_agent_options(train, to.agent);
  train->add_option("--seed", to.link.seed, "seed of the simulator and the controller's random streams")->capture_default_str()->check(no_minus_sign);
  auto* teach_opt = train->add_option("--teacher-steps", to.teacher_steps,
                                      "steps driven by the scripted avoider (the paper's keyboard); 0 with --resume")
                        ->capture_default_str()
                        ->check(CLI::Range(0ull, 100000000ull));
  auto* train_steps = train->add_option("--steps", to.steps, "learning steps after the teacher (default 20000; 8000 with --paper)")
                          ->check(CLI::Range(0ull, 100000000ull));
  auto* paper_flag = train->add_flag("--paper", to.paper,
                                     "the paper's learner (R', 65 states, its rewards, 8000 steps): the learner options "
                                     "below describe it; without --paper they are refused");
  std::string train_variants = "the learner (without --paper): ";
  for (const variant_def& v : variants()) train_variants += std::string("\n    ") + v.name + ": " + v.description;
  train->add_option("--variant", to.variant, train_variants)->capture_default_str()->excludes(paper_flag);
  // The learner options add_agent_options() registered: only with --paper.
  std::vector<CLI::Option*> train_learner_opts;
  for (CLI::Option* opt : train->get_options()) {
    const std::string n = opt->get_name();
    for (const char* l : {"--algo", "--encoder", "--interpolate", "--prune", "--phi-power", "--rho-init", "--beta-anneal",
                          "--eta", "--beta", "--phi", "--band-scale", "--alpha", "--epsilon", "--gamma", "--boundaries",
                          "--half-widths", "--rewards"}) {
      if (n == l) train_learner_opts.push_back(opt);
    }
  }
  train->add_option("--save", to.save, "where to save the table (default OUT/table.rpt)");
  train->add_option("--resume", to.resume, "continue from this saved table")->check(CLI::ExistingFile);
  train->add_option("--out", to.out, "output directory: table, windows.csv, trajectory.csv, summary.json, plots")->capture_default_str();
  train->add_option("--checkpoint-every", to.checkpoint_every, "also save the table every N steps");
  train->add_option("--log", to.log, "write every step to this CSV file");
  train->add_flag("--no-plot", to.no_plot, "do not run tools/plot.py");

  eval_opts eo;
  CLI::App* eval = app.add_subcommand("eval", "run a saved table greedily and report collisions and distance");
  eval->add_option("FILE", eo.table, "policy image")->required()->check(CLI::ExistingFile);
  add_link_options(eval, eo.link);
  eval->add_option("--seed", eo.link.seed, "seed of the evaluation start poses and noise")->capture_default_str()->check(no_minus_sign);
  eval->add_option("--episodes", eo.episodes, "start poses (simulator)")->capture_default_str()->check(CLI::Range(1u, 100000u));
  eval->add_option("--steps", eo.steps, "steps per episode")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  eval->add_flag("--full-length", eo.full_length, "every episode runs all --steps (the default; kept for old scripts)");
  eval->add_flag("--end-when-stuck,--eval-end-when-stuck", eo.end_when_stuck,
                 "end an episode where it gets stuck (pinned: 50 collision steps in a row)");
  eval->add_option("--out", eo.out, "also write trajectory.csv, world.json, summary.json and trajectory.png (every episode over the map) here");

  teleop_opts tel;
  agent_opts tel_agent;
  CLI::App* teleop = app.add_subcommand("teleop", "drive with the keyboard; the steps are recorded as teacher steps");
  add_link_options(teleop, tel.link);
  add_agent_options(teleop, tel_agent);
  teleop->add_option("--seed", tel.link.seed, "simulator seed")->capture_default_str()->check(no_minus_sign);
  teleop->add_option("--steps", tel.steps, "stop after this many steps")->capture_default_str()->check(CLI::Range(1ull, 100000000ull));
  teleop->add_option("--resume", tel.resume, "start from this saved table")->check(CLI::ExistingFile);
  teleop->add_option("--save", tel.save, "save the table here when done")->capture_default_str();

  std::string inspect_file;
  bool inspect_all = false;
  CLI::App* insp = app.add_subcommand("inspect", "print a saved table: its configuration and values per state");
  insp->add_option("FILE", inspect_file, "policy image")->required()->check(CLI::ExistingFile);
  insp->add_flag("--all", inspect_all, "also list states never updated");

  export_options xt;
  std::uint32_t xt_generation = 0;
  CLI::App* xtab = app.add_subcommand("export-table",
                                      "write a trained table as a flash slot image (+ C array) for the Cortex-M firmware");
  xtab->add_option("POLICY", xt.policy,
                   "policy file saved by rprime train/run (the paper's 65-state agent or the default 195-state learner)")
      ->required()
      ->check(CLI::ExistingFile);
  xtab->add_option("FILE", xt.out, "slot image to write; the C array goes to FILE.c")->required();
  CLI::Option* xt_gen = xtab->add_option("--generation", xt_generation,
                                         "generation to stamp (the firmware boots the valid slot with the newest, modulo 2^32)");
  xtab->add_option("--slot-size", xt.slot_size,
                   "flash slot (sector) size in bytes (default: the firmware's slot for the table: 1280 for 65 "
                   "states, 3328 for 195)")
      ->check(CLI::Range(std::size_t{16}, std::size_t{1} << 20));

  experiment_opts xo;
  CLI::App* exp = app.add_subcommand("experiment", "the paper's experiment: R vs R' over paired seeds, with statistics and plots");
  exp->add_option("--seeds", xo.seeds, "paired seeds per arm")->capture_default_str()->check(CLI::Range(1u, 100000u));
  exp->add_option("--first-seed", xo.first_seed, "seeds are first-seed, first-seed+1, ...")->capture_default_str();
  CLI::Option* exp_algo =
      exp->add_option("--algo", xo.algos, "arms (comma-separated): r, rprime, q, qprime")->delimiter(',')->capture_default_str();
  std::string variant_help = "arms by variant (comma-separated, instead of --algo; each may end in +reflex): ";
  for (const variant_def& v : variants()) variant_help += std::string("\n    ") + v.name + ": " + v.description;
  exp->add_option("--variant", xo.variants, variant_help)->delimiter(',');
  exp->add_option("--validation-world", xo.validation_world,
                  "the world whose verdict decides a win (the win rule, docs/EXPERIMENTS.md)")
      ->capture_default_str();
  exp->add_option("--win-metric", xo.win_metric, "the win rule's metric (a runs.csv column; lower is better)")
      ->capture_default_str();
  exp->add_option("--emit-jobs", xo.emit_jobs,
                  "do not run: write one self-contained command line per run to this file (for GNU parallel, Slurm)");
  exp->add_option("--results", xo.results, "results folder of --emit-jobs and --job (default OUT/results)");
  exp->add_option("--job", xo.job, "run only run number N of the sweep and write it into the results folder")
      ->check(CLI::NonNegativeNumber);
  exp->add_option("--merge", xo.merge, "do not run: merge a results folder's runs into --out (summary, tables, plots)");
  exp->add_option("--load-runs", xo.load_runs, "internal (--merge): the runs' folder")->group("");
  exp->add_option("--program", xo.program, "with --emit-jobs: the rprime executable the job lines name");
  exp->add_option("--phi", xo.phis, "phi source(s): reached, acted")->delimiter(',')->capture_default_str();
  exp->add_option("--beta", xo.betas, "rho learning rate(s)")->delimiter(',')->capture_default_str();
  exp->add_option("--band-scale", xo.band_scales, "band half-width multiplier(s)")->delimiter(',')->capture_default_str();
  exp->add_option("--noise", xo.noises, "sonar noise fraction(s)")->delimiter(',')->capture_default_str();
  exp->add_option("--world", xo.worlds, "world(s): names or files")->delimiter(',')->capture_default_str();
  exp->add_flag("--sweep", xo.sweep, "run every combination of the listed --phi, --beta, --band-scale, --noise, --world");
  exp->add_option("--teacher-steps", xo.teacher_steps, "teacher steps per run")->capture_default_str();
  exp->add_option("--steps", xo.steps, "learning steps per run")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  exp->add_option("--eval-episodes", xo.eval_episodes, "greedy evaluation start poses per run (0: none)")->capture_default_str();
  exp->add_option("--eval-steps", xo.eval_steps, "steps per evaluation episode")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  exp->add_flag("--eval-full-length", xo.eval_full_length, "every evaluation episode runs all --eval-steps (the default; kept for old scripts)");
  exp->add_flag("--eval-end-when-stuck", xo.eval_end_when_stuck,
                "end an evaluation episode where it gets stuck (pinned: 50 collision steps in a row)");
  add_agent_options(exp, xo.agent, false);
  exp->add_option("--robot", xo.robot, "robot file; default Pioneer 1");
  exp->add_option("--jobs", xo.jobs, "worker threads, 1..256 (default: all cores); results do not depend on it")
      ->check(CLI::Range(0u, 256u));
  exp->add_option("--out", xo.out, "output directory")->capture_default_str();
  exp->add_flag("--no-plot", xo.no_plot, "do not run tools/plot.py");

  if (argc > 1 && argv[1][0] != '-') {
    const std::string cmd = argv[1];
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == cmd;
    if (!known) return usage(err, "unknown command '" + cmd + "' (commands: run, train, eval, teleop, inspect, export-table, experiment; see rprime --help)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? exit_ok : exit_usage;
  }
  install_interrupt_handlers();
  clear_interrupt();
  if (*run) return do_run(ro, out, err);
  if (*train) {
    to.teacher_given = teach_opt->count() > 0;
    to.steps_given = train_steps->count() > 0;
    for (const CLI::Option* opt : train_learner_opts) {
      if (opt->count() > 0 && to.learner_option.empty()) to.learner_option = opt->get_name();
    }
    return do_train(to, out, err);
  }
  if (*eval) return do_eval(eo, out, err);
  if (*teleop) {
    std::string problem;
    if (!build_agent(tel_agent, tel.agent, tel.bands, problem)) return usage(err, problem);
    tel.agent.seed = agent_seed(tel.link.seed);
    tel.encoder = encoder_of(tel_agent);
    return run_teleop(tel, out, err);
  }
  if (*exp) {
    xo.algo_given = exp_algo->count() > 0;
    return do_experiment(xo, out, err);
  }
  if (*insp) return do_inspect(inspect_file, inspect_all, out, err);
  if (*xtab) {
    if (xt_gen->count() > 0) xt.generation = xt_generation;
    std::uint32_t generation = 0;
    std::size_t slot_bytes = 0;
    const file_status s = export_table(xt, generation, &slot_bytes);
    if (!s.ok) return usage(err, s.message);
    out << xt.out << ": slot image, generation " << generation << ", " << slot_bytes << " bytes; " << xt.out
        << ".c: C array\n";
    return exit_ok;
  }
  return usage(err, "no command");
}

}  // namespace rprime::host
