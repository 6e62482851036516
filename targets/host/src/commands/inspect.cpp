// `rprime inspect`: a saved table's configuration and its values per state.
#include "common.hpp"

#include <cstdio>
#include <memory>

#include "rprime/host/cli.hpp"
#include "rprime/host/policy_file.hpp"

namespace rprime::host::cli {
namespace {

std::string state_name(const experiment::runtime_controller& c, std::uint16_t s) {
  if (s == c.bump_state()) return "bump";
  const char* n[4] = {"nearest", "near", "far", "farthest"};
  if (c.encoder() == experiment::encoder_kind::seven) {
    std::string out = "discs";
    for (int d = 6; d >= 0; --d) out += std::string(" ") + n[(s >> (2 * d)) & 3][0] + n[(s >> (2 * d)) & 3][1];
    return out;
  }
  return std::string("L=") + n[(s >> 4) & 3] + " F=" + n[(s >> 2) & 3] + " R=" + n[s & 3];
}

int do_inspect(const std::string& path, bool all, std::ostream& out, std::ostream& err) {
  if (const auto s = inspect_policy(path); !s) return usage(err, s.error().message);
  core::image_info info;
  const auto l = load_policy_as_saved(path, info);
  if (!l) return usage(err, l.error().message);
  const std::unique_ptr<experiment::runtime_controller>& ctrl = l.value();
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
    for (std::uint8_t a = 0; a < core::action_count; ++a) touched = touched || ctrl->value(st, static_cast<core::action>(a)).raw != 0;
    if (!touched && !all) continue;
    core::action best = core::action::forward;
    for (std::uint8_t a = 1; a < core::action_count; ++a) {
      if (ctrl->value(st, static_cast<core::action>(a)) > ctrl->value(st, best)) best = static_cast<core::action>(a);
    }
    std::snprintf(line, sizeof line, "  %-5u %-32s %9.2f %9.2f %9.2f %9.2f  %s\n", st, state_name(*ctrl, st).c_str(),
                  ctrl->value_double(st, core::action::forward), ctrl->value_double(st, core::action::spin_right),
                  ctrl->value_double(st, core::action::spin_left), ctrl->value_double(st, core::action::backward),
                  touched ? to_string(best) : "-");
    out << line;
    ++shown;
  }
  out << "  " << shown << " of " << ctrl->state_count() << " states shown" << (all ? "" : " (states never updated are left out; --all shows them)") << "\n";
  return exit_ok;
}

}  // namespace

command add_inspect(CLI::App& app) {
  struct inspect_opts {
    std::string file;  // the policy image
    bool all = false;  // also the states never updated
  };
  auto o = std::make_shared<inspect_opts>();
  CLI::App* sub = app.add_subcommand("inspect", "print a saved table: its configuration and values per state");
  sub->add_option("FILE", o->file, "policy image")->required()->check(CLI::ExistingFile);
  sub->add_flag("--all", o->all, "also list states never updated");
  return {sub, [o](std::ostream& out, std::ostream& err) { return do_inspect(o->file, o->all, out, err); }};
}

}  // namespace rprime::host::cli
