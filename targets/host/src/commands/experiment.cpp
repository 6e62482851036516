// `rprime experiment`: arms x conditions x paired seeds through the
// experiment library, and sweeps spread over machines (--emit-jobs, --job,
// --merge).
#include "common.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/jobs.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/host/outputs.hpp"
#include "rprime/host/preflight.hpp"
#include "rprime/host/progress.hpp"
#include "rprime/posix/process.hpp"

namespace rprime::host::cli {
namespace {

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
  std::string program;    // the rprime executable the job lines name (default: this one)
};

// The sweep's arguments, canonical and complete: parsing them again gives
// the same experiment_spec (doubles printed to round-trip exactly).
std::vector<std::string> canonical_args(const experiment_opts& o, const experiment::experiment_spec& spec) {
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
  for (const experiment::arm_def& a : experiment::arm_list(spec)) arms.push_back(a.name);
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
int write_experiment_outputs(const experiment_opts& o, const experiment::experiment_spec& spec, const experiment::experiment_result& res,
                             std::size_t runs, std::ostream& out, std::ostream& err) {
  std::ostringstream runs_csv, windows_csv;
  experiment::write_runs_csv(runs_csv, spec, res);
  experiment::write_windows_csv(windows_csv, spec, res);
  // Every text first, then the files (write_outputs).
  std::vector<output_file> files;
  files.push_back({"runs.csv", runs_csv.str()});
  files.push_back({"windows.csv", windows_csv.str()});
  files.push_back({"summary.json", experiment::summary_json(spec, res)});
  const std::size_t traj_index = experiment::trajectory_run(spec);
  if (traj_index < res.outcomes.size()) {
    std::ostringstream t;
    write_trajectory_csv(t, experiment::arm_list(spec)[res.keys[traj_index].arm].name, res.keys[traj_index].seed,
                         res.outcomes[traj_index].trajectory);
    files.push_back({"trajectory.csv", t.str()});
    files.push_back({"world.json", world_json(res.worlds[0])});
  }
  std::vector<std::string> errors;
  const std::vector<std::string> written = write_outputs(o.out, files, errors);
  for (const auto& m : errors) err << "rprime: " << m << "\n";
  experiment::print_summary(out, spec, res);
  out << "\n" << runs << " runs in " << fixed(res.elapsed_s, 1) << " s\n";
  for (const auto& w : written) out << "wrote: " << w << "\n";
  if (!o.no_plot) run_plots(o.out, out);
  return errors.empty() ? exit_ok : exit_failure;
}

// The sweep `o` describes, checked, into `spec`; otherwise fails with a
// usage error.
posix::result<void> make_spec(const experiment_opts& o, experiment::experiment_spec& spec) {
  auto fail = [](std::string why) { return posix::result<void>(posix::error{std::move(why)}); };
  if (o.algo_given && !o.variants.empty()) return fail("give the arms with --algo or --variant, not both");
  if (!o.sweep) {
    auto one = [&](std::size_t n, const char* flag) -> std::string {
      return n == 1 ? std::string{} : std::string(flag) + " has " + std::to_string(n) + " values; add --sweep to sweep them";
    };
    for (const std::string& m : {one(o.phis.size(), "--phi"), one(o.betas.size(), "--beta"),
                                 one(o.band_scales.size(), "--band-scale"), one(o.noises.size(), "--noise"),
                                 one(o.worlds.size(), "--world")}) {
      if (!m.empty()) return fail(m);
    }
  }
  for (const auto& a : o.algos) {
    bool known = false;
    for (const auto& n : algo_names()) known = known || n == a;
    if (!known) return fail("--algo " + a + ": not one of " + algo_list());
  }
  for (const auto& p : o.phis) {
    if (p != "reached" && p != "acted") return fail("--phi " + p + ": not reached or acted");
  }
  spec = experiment::experiment_spec{};
  spec.algos.clear();
  for (const auto& a : o.algos) {
    const core::algorithm al = parse_algo(a);
    bool dup = false;
    for (auto x : spec.algos) dup = dup || x == al;
    if (dup) return fail("--algo " + a + " given twice");
    spec.algos.push_back(al);
  }
  for (const auto& v : o.variants) {
    experiment::arm_def d;
    if (const auto parsed = experiment::parse_arm(v, d); !parsed) return fail("--variant: " + parsed.error().message);
    for (const experiment::arm_def& x : spec.arms) {
      if (x.name == d.name) return fail("--variant " + v + " given twice");
    }
    spec.arms.push_back(d);
  }
  spec.win.validation_world = o.validation_world;
  spec.win.metric = o.win_metric;
  {
    bool known = false;
    for (const auto& m : experiment::run_metrics()) known = known || o.win_metric == m.name;
    if (!known) return fail("--win-metric " + o.win_metric + ": not a metric of runs.csv");
  }
  core::agent_config ac;
  core::band_config bc;
  if (auto built = build_agent(o.agent, ac, bc); !built) return built;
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
            experiment::condition c;
            c.world = w;
            c.phi = parse_phi(p);
            c.beta = b;
            c.band_scale = bs;
            c.noise = n;
            spec.conditions.push_back(c);
          }
  const std::size_t arm_count = experiment::arm_list(spec).size();
  const std::size_t runs = spec.conditions.size() * arm_count * spec.seeds;
  // Every run's outcome is kept in memory (~1 KB each): bound the total.
  constexpr std::size_t max_runs = 200000;
  if (runs > max_runs) {
    return fail(std::to_string(runs) + " runs requested (" + std::to_string(spec.conditions.size()) +
                " condition(s) x " + std::to_string(arm_count) + " arm(s) x " + std::to_string(spec.seeds) +
                " seed(s)); at most " + std::to_string(max_runs) + " in one experiment");
  }
  return {};
}

// The runs of `spec`: conditions x arms x seeds.
std::size_t run_count(const experiment::experiment_spec& spec) {
  return spec.conditions.size() * experiment::arm_list(spec).size() * spec.seeds;
}

// The sweep's options (every flag but the subcommand's own --help), into
// `o`, on `app`: the experiment subcommand, or the parser of --merge's
// sweep.args. Returns the --algo option (given or not decides the arms).
CLI::Option* add_experiment_options(CLI::App& app, experiment_opts& o) {
  app.add_option("--seeds", o.seeds, "paired seeds per arm")->capture_default_str()->check(CLI::Range(1u, 100000u));
  app.add_option("--first-seed", o.first_seed, "seeds are first-seed, first-seed+1, ...")->capture_default_str();
  CLI::Option* algo =
      app.add_option("--algo", o.algos, "arms (comma-separated): " + algo_list())->delimiter(',')->capture_default_str();
  std::string variant_help = "arms by variant (comma-separated, instead of --algo; each may end in +reflex): ";
  for (const experiment::variant_def& v : experiment::variants()) variant_help += std::string("\n    ") + v.name + ": " + v.description;
  app.add_option("--variant", o.variants, variant_help)->delimiter(',');
  app.add_option("--validation-world", o.validation_world,
                  "the world whose verdict decides a win (the win rule, docs/EXPERIMENTS.md)")
      ->capture_default_str();
  app.add_option("--win-metric", o.win_metric, "the win rule's metric (a runs.csv column; lower is better)")
      ->capture_default_str();
  app.add_option("--emit-jobs", o.emit_jobs,
                  "do not run: write one self-contained command line per run to this file (for GNU parallel, Slurm)");
  app.add_option("--results", o.results, "results folder of --emit-jobs and --job (default OUT/results)");
  app.add_option("--job", o.job, "run only run number N of the sweep and write it into the results folder")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--merge", o.merge, "do not run: merge a results folder's runs into --out (summary, tables, plots)");
  app.add_option("--program", o.program, "with --emit-jobs: the rprime executable the job lines name");
  app.add_option("--phi", o.phis, "phi source(s): reached, acted")->delimiter(',')->capture_default_str();
  app.add_option("--beta", o.betas, "rho learning rate(s)")->delimiter(',')->capture_default_str();
  app.add_option("--band-scale", o.band_scales, "band half-width multiplier(s)")->delimiter(',')->capture_default_str();
  app.add_option("--noise", o.noises, "sonar noise fraction(s)")->delimiter(',')->capture_default_str();
  app.add_option("--world", o.worlds, "world(s): names or files")->delimiter(',')->capture_default_str();
  app.add_flag("--sweep", o.sweep, "run every combination of the listed --phi, --beta, --band-scale, --noise, --world");
  app.add_option("--teacher-steps", o.teacher_steps, "teacher steps per run")->capture_default_str();
  app.add_option("--steps", o.steps, "learning steps per run")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  app.add_option("--eval-episodes", o.eval_episodes, "greedy evaluation start poses per run (0: none)")->capture_default_str();
  app.add_option("--eval-steps", o.eval_steps, "steps per evaluation episode")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  app.add_flag("--eval-full-length", o.eval_full_length, "every evaluation episode runs all --eval-steps (the default; kept for old scripts)");
  app.add_flag("--eval-end-when-stuck", o.eval_end_when_stuck,
                "end an evaluation episode where it gets stuck (pinned: 50 collision steps in a row)");
  add_agent_options(&app, o.agent, false);
  app.add_option("--robot", o.robot, "robot file; default Pioneer 1");
  app.add_option("--jobs", o.jobs, "worker threads, 1..256 (default: all cores); results do not depend on it")
      ->check(CLI::Range(0u, 256u));
  app.add_option("--out", o.out, "output directory")->capture_default_str();
  app.add_flag("--no-plot", o.no_plot, "do not run tools/plot.py");
  return algo;
}

// --merge DIR: the sweep's arguments from DIR/sweep.args, the runs from DIR/runs/.
int do_merge(const experiment_opts& o, std::ostream& out, std::ostream& err) {
  const auto r = posix::read_file(o.merge + "/sweep.args", std::size_t{1} << 20);
  if (!r) {
    return usage(
        err, "--merge " + o.merge + ": no readable sweep.args there (write it with --emit-jobs): " + r.error().message);
  }
  std::istringstream f(std::string(r.value().begin(), r.value().end()));
  std::vector<std::string> args;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty()) args.push_back(line);
  }
  std::reverse(args.begin(), args.end());  // CLI11 parses a vector from its back
  experiment_opts x;
  CLI::App parser{"the sweep's arguments"};
  CLI::Option* algo = add_experiment_options(parser, x);
  try {
    parser.parse(args);
  } catch (const CLI::ParseError& e) {
    return usage(err, "--merge " + o.merge + ": sweep.args: " + e.what());
  }
  x.algo_given = algo->count() > 0;
  x.out = o.out;
  x.no_plot = o.no_plot;
  experiment::experiment_spec spec;
  if (const auto made = make_spec(x, spec); !made) return usage(err, made.error().message);
  if (const auto d = make_dir(x.out); !d) return usage(err, "--out: " + d.error().message);
  experiment::experiment_result res;
  if (const auto planned = experiment::plan_experiment(spec, res); !planned) return usage(err, planned.error().message);
  if (const auto loaded = load_runs(o.merge, spec, res); !loaded) {
    return failure(err, "--merge " + o.merge + ": " + loaded.error().message);
  }
  out << "rprime experiment: merged " << res.keys.size() << " runs from " << o.merge << "\n";
  return write_experiment_outputs(x, spec, res, run_count(spec), out, err);
}

int do_experiment(const experiment_opts& o, std::ostream& out, std::ostream& err) {
  if (!o.merge.empty()) return do_merge(o, out, err);
  experiment::experiment_spec spec;
  if (const auto made = make_spec(o, spec); !made) return usage(err, made.error().message);
  const std::size_t arm_count = experiment::arm_list(spec).size();
  const std::size_t runs = run_count(spec);
  const std::string results = o.results.empty() ? o.out + "/results" : o.results;
  if (!o.emit_jobs.empty()) {
    experiment::experiment_result plan;
    if (const auto planned = experiment::plan_experiment(spec, plan); !planned) return usage(err, planned.error().message);
    if (const auto d = make_dir(results + "/runs"); !d) return usage(err, "--results: " + d.error().message);
    const std::vector<std::string> args = canonical_args(o, spec);
    std::string sweep;
    for (const auto& a : args) sweep += a + "\n";
    if (const auto w = write_text(results, "sweep.args", sweep); !w) return failure(err, w.error().message);
    const std::string prog = o.program.empty() ? self_program() : o.program;
    std::string common = posix::shell_quote(prog) + " experiment";
    for (const auto& a : args) common += " " + posix::shell_quote(a);
    std::string lines;
    for (std::size_t i = 0; i < plan.keys.size(); ++i) {
      lines += common + " --job " + std::to_string(i) + " --results " + posix::shell_quote(results) + "\n";
    }
    const std::string::size_type slash = o.emit_jobs.find_last_of('/');
    const std::string jdir = slash == std::string::npos ? "." : o.emit_jobs.substr(0, slash);
    const std::string jname = slash == std::string::npos ? o.emit_jobs : o.emit_jobs.substr(slash + 1);
    if (const auto w = write_text(jdir, jname, lines); !w) return failure(err, w.error().message);
    out << "rprime experiment: wrote " << plan.keys.size() << " job lines to " << o.emit_jobs << " (results into "
        << results << ")\n  run them, e.g.: parallel --jobs 2 < " << posix::shell_quote(o.emit_jobs)
        << "\n  then:          " << posix::shell_quote(prog) << " experiment --merge " << posix::shell_quote(results)
        << " --out DIR\n";
    return exit_ok;
  }
  if (o.job >= 0) {
    experiment::experiment_result res;
    spec.jobs = 1;
    spec.progress = false;
    const std::vector<std::size_t> only{static_cast<std::size_t>(o.job)};
    if (const auto ran = experiment::run_experiment(spec, res, &only); !ran) {
      if (res.interrupted) return interrupted_exit_code();
      return res.outcomes.empty() ? usage(err, ran.error().message) : failure(err, ran.error().message);
    }
    const experiment::run_key& k = res.keys[only[0]];
    const std::string name = run_file_name(k);
    const std::string::size_type slash = name.find_last_of('/');
    if (const auto d = make_dir(results + "/" + name.substr(0, slash)); !d)
      return usage(err, "--results: " + d.error().message);
    if (const auto w = write_text(results + "/" + name.substr(0, slash), name.substr(slash + 1),
                                  run_json(spec, k, res.outcomes[only[0]]));
        !w) {
      return failure(err, w.error().message);
    }
    out << "job " << o.job << ": " << experiment::arm_list(spec)[k.arm].name << " seed " << k.seed << " ("
        << spec.conditions[k.condition].label() << ") -> " << results << "/" << name << "\n";
    return exit_ok;
  }
  if (const auto d = make_dir(o.out); !d) return usage(err, "--out: " + d.error().message);
  out << "rprime experiment: " << spec.conditions.size() << " condition(s) x " << arm_count << " arm(s) x "
      << spec.seeds << " seed(s) = " << runs << " runs of " << o.teacher_steps << " teacher + " << o.steps
      << " learning steps, greedy evaluation " << o.eval_episodes << " x " << o.eval_steps << " steps"
      << (o.eval_end_when_stuck ? " (episodes end when stuck)" : " (full length)") << "\n";
  experiment::experiment_result res;
  std::optional<progress_bar> bar;  // drawn once the workers run, erased when they are done
  const experiment::progress_fn show = [&bar](std::size_t done, std::size_t total) {
    if (!bar) bar.emplace("experiment", total, progress_bar::stderr_is_terminal());
    bar->update(done);
  };
  const auto ran = experiment::run_experiment(spec, res, nullptr, show);
  if (bar) bar->finish();
  if (!ran) {
    const std::string& e = ran.error().message;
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

command add_experiment(CLI::App& app) {
  auto o = std::make_shared<experiment_opts>();
  CLI::App* sub = app.add_subcommand("experiment", "the paper's experiment: R vs R' over paired seeds, with statistics and plots");
  CLI::Option* algo = add_experiment_options(*sub, *o);
  return {sub, [o, algo](std::ostream& out, std::ostream& err) {
    experiment_opts x = *o;
    x.algo_given = algo->count() > 0;
    return do_experiment(x, out, err);
  }};
}

}  // namespace rprime::host::cli
