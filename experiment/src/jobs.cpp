#include "rprime/experiment/jobs.hpp"

#include <filesystem>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

#include "rprime/experiment/enum_from.hpp"
#include "rprime/posix/files.hpp"

namespace rprime::experiment {
namespace {

constexpr std::size_t max_run_file_bytes = std::size_t{16} << 20;  // one run's JSON file, read by --merge

using json = nlohmann::ordered_json;

// An unsigned integer field. A float, negative or too large value is
// malformed: nlohmann's get<unsigned>() of 1e30 is an out-of-range
// float-to-integer conversion, undefined behaviour (fuzz/src/run_json_fuzz.cpp).
template <typename T>
T uint_of(const json& v) {
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<T>::max()) {
    throw json::type_error::create(302, "expected an unsigned integer", &v);
  }
  return static_cast<T>(v.get<std::uint64_t>());
}

json counts_json(const experiment::phase_counts& c) {
  return {{"steps", c.steps},         {"collisions", c.collisions}, {"contacts", c.contacts},
          {"forward", c.forward},     {"explored", c.explored},     {"distance_mm", c.distance_mm},
          {"phi_sum", c.phi_sum},     {"phi_bump_sum", c.phi_bump_sum}, {"bump_states", c.bump_states},
          {"rho_end", c.rho_end}};
}

void counts_from(const json& j, experiment::phase_counts& c) {
  c.steps = uint_of<std::uint64_t>(j.at("steps"));
  c.collisions = uint_of<std::uint64_t>(j.at("collisions"));
  c.contacts = uint_of<std::uint64_t>(j.at("contacts"));
  c.forward = uint_of<std::uint64_t>(j.at("forward"));
  c.explored = uint_of<std::uint64_t>(j.at("explored"));
  c.distance_mm = j.at("distance_mm").get<double>();
  c.phi_sum = j.at("phi_sum").get<double>();
  c.phi_bump_sum = j.at("phi_bump_sum").get<double>();
  c.bump_states = uint_of<std::uint64_t>(j.at("bump_states"));
  c.rho_end = j.at("rho_end").get<double>();
}

const char* phase_name(experiment::phase p) { return to_string(p); }

bool phase_from(const std::string& s, experiment::phase& p) {
  return enum_from(s, {experiment::phase::teacher, experiment::phase::learn, experiment::phase::eval, experiment::phase::run}, p);
}

bool action_from(const std::string& s, core::action& a) {
  return enum_from(s, {core::action::forward, core::action::spin_right, core::action::spin_left, core::action::backward}, a);
}

}  // namespace

std::string run_file_name(const experiment::run_key& k) {
  return "runs/" + std::to_string(k.condition) + "-" + std::to_string(k.arm) + "-" + std::to_string(k.seed) + ".json";
}

std::string run_json(const experiment::experiment_spec& spec, const experiment::run_key& k, const experiment::run_outcome& o) {
  const std::vector<experiment::arm_def> arms = experiment::arm_list(spec);
  json j;
  j["schema"] = "rprime-run/2";
  j["condition"] = k.condition;
  j["condition_label"] = k.condition < spec.conditions.size() ? spec.conditions[k.condition].label() : "";
  j["arm"] = k.arm;
  j["arm_name"] = k.arm < arms.size() ? arms[k.arm].name : "";
  j["seed"] = k.seed;
  j["teacher"] = counts_json(o.teacher);
  j["learn"] = counts_json(o.learn);
  j["learn_tail_collisions"] = o.learn_tail_collisions;
  j["learn_head_collisions"] = o.learn_head_collisions;
  j["final_rho"] = o.final_rho;
  j["saturations"] = o.saturations;
  j["table_crc"] = o.table_crc;
  j["reflex_overrides"] = o.reflex_overrides;
  j["eval"] = {{"episodes", o.eval.episodes},
               {"stuck", o.eval.stuck},
               {"pinned", o.eval.pinned},
               {"parked", o.eval.parked},
               {"steps", o.eval.steps},
               {"collisions", o.eval.collisions},
               {"contacts", o.eval.contacts},
               {"forward", o.eval.forward},
               {"distance_mm", o.eval.distance_mm},
               {"free_steps", o.eval.free_steps},
               {"free_collisions", o.eval.free_collisions},
               {"dither", o.eval.dither},
               {"coverage_cells", o.eval.coverage_cells},
               {"longest_collision_run", o.eval.longest_collision_run}};
  json win = json::array();
  for (const experiment::window_row& w : o.windows) {
    win.push_back({phase_name(w.ph), w.step_begin, w.step_end, w.collisions, w.contacts, w.forward, w.distance_mm,
                   w.rho, w.mean_phi, w.cumulative_collisions});
  }
  j["windows"] = win;
  json traj = json::array();
  for (const experiment::trajectory_point& t : o.trajectory) {
    traj.push_back({phase_name(t.ph), t.x_mm, t.y_mm, t.bump, t.theta_deg, t.range_mm, t.valid_mask, t.state, t.phi,
                    to_string(t.act), t.reward});
  }
  j["trajectory"] = traj;
  return j.dump() + "\n";
}

posix::result<experiment::run_outcome> parse_run_json(const std::string& text, const experiment::run_key& expect) {
  experiment::run_outcome o;
  try {
    const json j = json::parse(text);
    if (j.at("schema") == "rprime-run/1") {
      return posix::error{
          "an rprime-run/1 file, written before the evaluation's stuck/pinned rules changed: run its job again"};
    }
    if (j.at("schema") != "rprime-run/2") {
      return posix::error{"not an rprime-run/2 file"};
    }
    if (uint_of<std::size_t>(j.at("condition")) != expect.condition || uint_of<std::size_t>(j.at("arm")) != expect.arm ||
        uint_of<std::uint64_t>(j.at("seed")) != expect.seed) {
      return posix::error{"belongs to another run (condition/arm/seed do not match its name)"};
    }
    counts_from(j.at("teacher"), o.teacher);
    counts_from(j.at("learn"), o.learn);
    o.learn_tail_collisions = uint_of<std::uint64_t>(j.at("learn_tail_collisions"));
    o.learn_head_collisions = uint_of<std::uint64_t>(j.at("learn_head_collisions"));
    o.final_rho = j.at("final_rho").get<double>();
    o.saturations = uint_of<std::uint32_t>(j.at("saturations"));
    o.table_crc = uint_of<std::uint32_t>(j.at("table_crc"));
    o.reflex_overrides = uint_of<std::uint32_t>(j.at("reflex_overrides"));
    const json& e = j.at("eval");
    o.eval.episodes = uint_of<std::uint32_t>(e.at("episodes"));
    o.eval.stuck = uint_of<std::uint32_t>(e.at("stuck"));
    o.eval.pinned = uint_of<std::uint32_t>(e.at("pinned"));
    o.eval.parked = uint_of<std::uint32_t>(e.at("parked"));
    o.eval.steps = uint_of<std::uint64_t>(e.at("steps"));
    o.eval.collisions = uint_of<std::uint64_t>(e.at("collisions"));
    o.eval.contacts = uint_of<std::uint64_t>(e.at("contacts"));
    o.eval.forward = uint_of<std::uint64_t>(e.at("forward"));
    o.eval.distance_mm = e.at("distance_mm").get<double>();
    o.eval.free_steps = uint_of<std::uint64_t>(e.at("free_steps"));
    o.eval.free_collisions = uint_of<std::uint64_t>(e.at("free_collisions"));
    o.eval.dither = uint_of<std::uint64_t>(e.at("dither"));
    o.eval.coverage_cells = uint_of<std::uint64_t>(e.at("coverage_cells"));
    o.eval.longest_collision_run = uint_of<std::uint64_t>(e.at("longest_collision_run"));
    for (const json& w : j.at("windows")) {
      experiment::window_row r;
      if (!w.is_array() || w.size() != 10 || !phase_from(w.at(0).get<std::string>(), r.ph)) {
        return posix::error{"malformed window row"};
      }
      r.step_begin = uint_of<std::uint64_t>(w.at(1));
      r.step_end = uint_of<std::uint64_t>(w.at(2));
      r.collisions = uint_of<std::uint64_t>(w.at(3));
      r.contacts = uint_of<std::uint64_t>(w.at(4));
      r.forward = uint_of<std::uint64_t>(w.at(5));
      r.distance_mm = w.at(6).get<double>();
      r.rho = w.at(7).get<double>();
      r.mean_phi = w.at(8).get<double>();
      r.cumulative_collisions = uint_of<std::uint64_t>(w.at(9));
      o.windows.push_back(r);
    }
    for (const json& t : j.at("trajectory")) {
      experiment::trajectory_point p{};
      // 4 fields (phase, x, y, bump), or 11 with the step's heading, readings, state, action and reward.
      if (!t.is_array() || (t.size() != 4 && t.size() != 11) || !phase_from(t.at(0).get<std::string>(), p.ph)) {
        return posix::error{"malformed trajectory point"};
      }
      p.x_mm = t.at(1).get<float>();
      p.y_mm = t.at(2).get<float>();
      p.bump = t.at(3).get<bool>();
      if (t.size() == 11) {
        p.theta_deg = t.at(4).get<float>();
        p.range_mm = t.at(5).get<std::array<std::uint16_t, core::sonar_count>>();
        p.valid_mask = t.at(6).get<std::uint8_t>();
        p.state = t.at(7).get<std::uint16_t>();
        p.phi = t.at(8).get<float>();
        if (!action_from(t.at(9).get<std::string>(), p.act)) {
          return posix::error{"malformed trajectory point: unknown action"};
        }
        p.reward = t.at(10).get<float>();
      }
      o.trajectory.push_back(p);
    }
  } catch (const nlohmann::json::exception& ex) {
    return posix::error{std::string("malformed: ") + ex.what()};
  }
  o.ok = true;
  return o;
}

posix::result<void> load_runs(const std::string& dir, const experiment::experiment_spec& spec, experiment::experiment_result& plan) {
  std::vector<std::string> problems;
  std::size_t bad = 0;
  plan.outcomes.assign(plan.keys.size(), experiment::run_outcome{});
  for (std::size_t i = 0; i < plan.keys.size(); ++i) {
    const std::string path = dir + "/" + run_file_name(plan.keys[i]);
    std::string why;
    // A run file is a few KB (a trajectory run up to ~1 MB): bounded, regular files only.
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      why = "missing";
    } else if (const auto r = posix::read_file(path, max_run_file_bytes); !r) {
      why = r.error().message;
    } else {
      const std::string text(r.value().begin(), r.value().end());
      auto parsed = parse_run_json(text, plan.keys[i]);
      if (parsed) {
        plan.outcomes[i] = std::move(parsed).value();
      } else {
        why = parsed.error().message;
      }
    }
    if (!why.empty()) {
      ++bad;
      if (problems.size() < 3) {
        std::string line = path;
        line += ": ";
        line += why;
        problems.push_back(std::move(line));
      }
    }
  }
  (void)spec;
  if (bad == 0) return {};
  std::string error =
      std::to_string(bad) + " of " + std::to_string(plan.keys.size()) + " run files missing or malformed";
  for (const std::string& p : problems) error += "; " + p;
  return posix::error{std::move(error)};
}

}  // namespace rprime::experiment
