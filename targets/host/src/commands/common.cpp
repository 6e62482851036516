#include "common.hpp"

#include <cmath>
#include <cstdio>

#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/learner_check.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/host/cli.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host::cli {
namespace {

bool fits_u16(int v) { return v >= 0 && v <= 65535; }

}  // namespace

const std::vector<std::string>& algo_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const core::algorithm_info& i : core::algorithms) v.emplace_back(i.name);
    return v;
  }();
  return names;
}

std::string algo_list() {
  std::string out;
  for (const auto& n : algo_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

core::algorithm parse_algo(const std::string& s) {
  const core::algorithm_info* i = core::find_algorithm(s.c_str());
  return i != nullptr ? i->algo : core::algorithm::rprime;
}
experiment::encoder_kind encoder_of(const agent_opts& a) {
  experiment::encoder_kind e = experiment::encoder_kind::three;
  (void)experiment::parse_encoder(a.encoder, e);  // CLI11 checked the name
  return e;
}
core::phi_source parse_phi(const std::string& s) {
  return s == "acted" ? core::phi_source::acted : core::phi_source::reached;
}

std::string no_minus_sign(const std::string& text) {
  if (text.find('-') != std::string::npos) return "must be a non-negative integer, not '" + text + "'";
  return {};
}

void add_seed_option(CLI::App* app, experiment::link_options& o, const std::string& help) {
  app->add_option("--seed", o.seed, help)->capture_default_str()->check(no_minus_sign);
}

void add_link_options(CLI::App* app, experiment::link_options& o) {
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

void add_agent_options(CLI::App* app, agent_opts& a, bool with_algo_and_beta) {
  if (with_algo_and_beta) {
    app->add_option("--algo", a.algo, "learning rule: " + algo_list() + " (the paper's is rprime)")
        ->capture_default_str()
        ->check(CLI::IsMember(algo_names()));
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

posix::result<void> build_agent(const agent_opts& a, core::agent_config& ac, core::band_config& bc) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(a.alpha, 1e-9, 1.0)) return posix::error{"--alpha " + experiment::format_double(a.alpha) + ": must be in (0, 1]"};
  if (!in(a.beta, 1e-9, 1.0)) return posix::error{"--beta " + experiment::format_double(a.beta) + ": must be in (0, 1]"};
  if (!in(a.epsilon, 0.0, 1.0)) return posix::error{"--epsilon " + experiment::format_double(a.epsilon) + ": must be in [0, 1]"};
  if (!in(a.gamma, 0.0, 0.95)) return posix::error{"--gamma " + experiment::format_double(a.gamma) + ": must be in [0, 0.95]"};
  if (!in(a.eta, 1e-9, 1.0)) return posix::error{"--eta " + experiment::format_double(a.eta) + ": must be in (0, 1]"};
  if (a.phi_power < 1 || a.phi_power > 4) return posix::error{"--phi-power must be 1..4"};
  if (!in(a.rho_init, -1000.0, 1000.0)) return posix::error{"--rho-init must be within [-1000, 1000]"};
  if (a.prune < 0 || a.prune > 128) return posix::error{"--prune must be 0..128"};
  if (a.prune != 0 && !a.interpolate) return posix::error{"--prune needs --interpolate"};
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
      return posix::error{"--rewards: " + experiment::format_double(r) + " is outside +/-" + std::to_string(core::max_abs_reward)};
    }
  }
  ac.rewards.forward = core::q16::from_double(a.rewards[0]);
  ac.rewards.spin_right = core::q16::from_double(a.rewards[1]);
  ac.rewards.spin_left = core::q16::from_double(a.rewards[2]);
  ac.rewards.backward = core::q16::from_double(a.rewards[3]);
  ac.rewards.bump = core::q16::from_double(a.rewards[4]);
  for (int i = 0; i < 3; ++i) {
    const double hw = std::round(a.half_widths[static_cast<std::size_t>(i)] * a.band_scale);
    if (!fits_u16(a.boundaries[static_cast<std::size_t>(i)])) {
      return posix::error{"--boundaries: values must be 0..65535 mm"};
    }
    if (!(hw >= 0 && hw <= 65535)) {
      char scale[40];
      std::snprintf(scale, sizeof scale, "--band-scale %g x ", a.band_scale);
      return posix::error{std::string(a.band_scale != 1.0 ? scale : "") +
                          "--half-widths: each half-width must be 0..65535 mm"};
    }
    bc.boundary_mm[i] = static_cast<std::uint16_t>(a.boundaries[static_cast<std::size_t>(i)]);
    bc.half_width_mm[i] = static_cast<std::uint16_t>(hw);
  }
  const experiment::learner_fault f = experiment::check_learner(ac, bc);
  if (f.where == experiment::learner_fault::part::agent) return posix::error{std::string("agent configuration: ") + f.why};
  if (f.where == experiment::learner_fault::part::bands) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "fuzzy bands (boundaries %u/%u/%u mm, half-widths %u/%u/%u mm): ",
                  bc.boundary_mm[0], bc.boundary_mm[1], bc.boundary_mm[2], bc.half_width_mm[0], bc.half_width_mm[1],
                  bc.half_width_mm[2]);
    return posix::error{std::string(buf) + f.why};
  }
  return {};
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

int interrupted_exit(std::ostream& out, std::ostream& err, const experiment::runtime_controller& c, const std::string& path,
                     std::uint64_t steps, std::uint32_t generation) {
  out << "interrupted after " << steps << " steps; robot stopped\n";
  if (path.empty()) return interrupted_exit_code();
  const auto s = save_policy(path, c, generation);
  if (s.ok()) {
    out << "checkpoint saved: " << path << "\n";
  } else {
    err << "rprime: checkpoint not saved: " << s.error().message << "\n";
  }
  return interrupted_exit_code();
}

posix::result<std::unique_ptr<csv_log_sink>> open_log(const std::string& path) {
  if (path.empty()) return std::unique_ptr<csv_log_sink>{};
  auto log = std::make_unique<csv_log_sink>(path);
  if (!log->ok()) return posix::error{log->error()};
  return log;
}

void print_phase(std::ostream& out, const char* name, const experiment::phase_counts& p, bool truth) {
  out << "  " << name << ": " << p.steps << " steps, " << p.collisions << " collision steps (" << p.contacts
      << " contacts)";
  if (truth) out << ", " << fixed(p.distance_mm / 1000.0, 1) << " m";
  out << ", forward " << fixed(100.0 * p.forward_fraction(), 1) << "%\n";
}

posix::result<void> start_view(const view_options& v, experiment::robot_link& link, const char* source, const experiment::runtime_controller& c,
                               live_view& watch, std::ostream& out) {
  if (v.view.empty() && v.realtime <= 0.0 && v.bind.empty()) return {};
  const sim::simulator* sim = link.simulator();
  if (sim == nullptr) {
    return posix::error{
        "--view and --realtime drive the in-process simulator; for a robot served by rprime-sim, use rprime-sim "
        "--view"};
  }
  return watch.start(v, sim->get_world(), sim->robot(), source, c, out);
}

}  // namespace rprime::host::cli
