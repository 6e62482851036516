// What the subcommands of `rprime` share: the robot (link) and learner
// options with their validation, the exit-code messages and the number
// formats, and the shape of a subcommand (command). Internal to the
// program; each subcommand is one file beside this one.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/experiment/runtime_controller.hpp"
#include "rprime/experiment/metrics.hpp"
#include "rprime/host/robot_link.hpp"
#include "rprime/host/live_view.hpp"
#include "rprime/host/sinks.hpp"

namespace rprime::host::cli {

// A registered subcommand: its CLI11 app (true once given on the command
// line) and what runs it after parsing. Returns a cli.hpp exit code.
struct command {
  CLI::App* app = nullptr;  // the subcommand, owned by the parent app
  std::function<int(std::ostream& out, std::ostream& err)> run;  // runs it
};

// Each subcommand, registered on `app` (in the order --help lists them).
command add_run(CLI::App& app);
command add_train(CLI::App& app);
command add_eval(CLI::App& app);
command add_teleop(CLI::App& app);
command add_inspect(CLI::App& app);
command add_export_table(CLI::App& app);
command add_experiment(CLI::App& app);
command add_view(CLI::App& app);

// The learner options as given (validated by build_agent()).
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
const std::vector<std::string>& algo_names();
// "r, rprime, ..." for messages.
std::string algo_list();
// pre: s is one of algo_names() (CLI11 or the caller checked it).
core::algorithm parse_algo(const std::string& s);
// The encoder --encoder names (CLI11 checked the name).
experiment::encoder_kind encoder_of(const agent_opts& a);
// "acted" or "reached" (CLI11 checked it).
core::phi_source parse_phi(const std::string& s);
// A CLI11 check for an unsigned option: CLI11 would wrap "-1" to 2^64 - 1.
std::string no_minus_sign(const std::string& text);

// --world, --robot, --serial, --tcp, --can, ... into `o`.
void add_link_options(CLI::App* app, experiment::link_options& o);
// --seed into `o.seed` (default shown, no minus sign), described by `help`.
void add_seed_option(CLI::App* app, experiment::link_options& o, const std::string& help);
// The learner options into `a`; without with_algo_and_beta only the ones an
// experiment shares across its arms (alpha, epsilon, gamma, bands, rewards).
void add_agent_options(CLI::App* app, agent_opts& a, bool with_algo_and_beta = true);
// Builds and validates the agent and band configuration into `ac` and
// `bc`. Fails naming the option at fault.
posix::result<void> build_agent(const agent_opts& a, core::agent_config& ac, core::band_config& bc);

// "rprime: error: MSG" on err; returns exit_usage.
int usage(std::ostream& err, const std::string& msg);
// "rprime: MSG" on err; returns exit_failure.
int failure(std::ostream& err, const std::string& msg);
// v with `prec` decimals.
std::string fixed(double v, int prec);
// v as 8 lower-case hex digits.
std::string hex32(std::uint32_t v);

// After an interrupted run: reports it, saves a checkpoint of `c` to `path`
// (none for ""), returns interrupted_exit_code().
int interrupted_exit(std::ostream& out, std::ostream& err, const experiment::runtime_controller& c, const std::string& path,
                     std::uint64_t steps, std::uint32_t generation = 0);
// --log: the per-step CSV sink for `path`, or none (nullptr) for an empty
// path. Fails with the reason when the file cannot be opened.
posix::result<std::unique_ptr<csv_log_sink>> open_log(const std::string& path);
// One phase's totals, as run and train print them.
void print_phase(std::ostream& out, const char* name, const experiment::phase_counts& p, bool truth);
// --view/--realtime on `link` (the in-process simulator only): starts
// `watch` for the link's simulator. Success without either flag. Fails on
// a robot link or when the view cannot start.
posix::result<void> start_view(const view_options& v, experiment::robot_link& link, const char* source, const experiment::runtime_controller& c,
                               live_view& watch, std::ostream& out);

}  // namespace rprime::host::cli
