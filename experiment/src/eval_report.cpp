#include "rprime/experiment/eval_report.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "rprime/experiment/csv.hpp"

namespace rprime::experiment {
namespace {

std::string fixed(double v, int prec) {
  char buf[64];
  (void)std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

// `v` with `prec` decimals, or "n/a" when it is a rate over nothing.
std::string rate(bool defined, double v, int prec) { return defined ? fixed(v, prec) : std::string("n/a"); }

}  // namespace

void print_eval_report(std::ostream& out, const eval_summary& s, bool truth) {
  const std::string not_measured = "not measured (no ground truth on a robot link)";
  const bool any = s.steps > 0;
  out << "  steps: " << s.steps << ", collision steps: " << s.collisions << " (" << s.contacts << " contacts)\n";
  out << "  collisions per 1000 steps: " << rate(any, s.collisions_per_1000(), 2) << " (all episodes), "
      << rate(s.has_free(), s.free_collisions_per_1000(), 2) << " (episodes not stuck)\n";
  out << "  stuck episodes (pinned: 50 collision steps in a row): " << s.stuck << " of " << s.episodes
      << ", longest collision run: " << s.longest_collision_run << " steps\n";
  out << "  parked episodes (500 steps within a 0.5 m box): "
      << (truth ? std::to_string(s.parked) + " of " + std::to_string(s.episodes) : std::string("not measured")) << "\n";
  out << "  distance travelled: " << (truth ? fixed(s.distance_mm / 1000.0, 1) + " m" : not_measured);
  if (truth) out << ", " << rate(any, s.metres_per_1000(), 2) << " m per 1000 steps";
  out << ", forward " << rate(any, any ? 100.0 * static_cast<double>(s.forward) / static_cast<double>(s.steps) : 0.0, 1)
      << "%\n";
  out << "  coverage: " << (truth ? rate(s.episodes > 0, s.coverage_per_episode(), 1) +
                                         " distinct 0.5 m cells per episode"
                                   : std::string("not measured"))
      << "\n";
  out << "  collisions per metre: " << (truth ? rate(s.distance_mm > 0.0, s.collisions_per_m(), 2) : std::string("not measured"))
      << ", dither steps (spin reversing the last spin): " << s.dither << " (" << rate(any, 100.0 * s.dither_fraction(), 1)
      << "%)\n";
}

void write_eval_trajectory_csv(std::ostream& out, const std::vector<eval_point>& points) {
  csv_writer w(out);
  w.header({"episode", "step", "phase", "x_mm", "y_mm", "bump"});
  std::uint64_t step = 0;
  std::uint32_t episode = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const eval_point& p = points[i];
    if (i == 0 || p.episode != episode) step = 0;
    episode = p.episode;
    w.field(p.episode).field(step++).field("eval");
    w.field(static_cast<double>(p.x_mm)).field(static_cast<double>(p.y_mm)).field(p.bump);
    w.end_row();
  }
}

std::string eval_summary_json(const eval_summary& s, const std::string& table, const std::string& world,
                              std::uint64_t seed, std::uint32_t steps_per_episode, bool full_length) {
  nlohmann::ordered_json j;
  j["schema"] = "rprime-eval/1";
  j["table"] = table;
  j["world"] = world;
  j["seed"] = seed;
  j["episodes"] = s.episodes;
  j["steps_per_episode"] = steps_per_episode;
  j["full_length"] = full_length;
  j["steps"] = s.steps;
  j["collisions"] = s.collisions;
  j["contacts"] = s.contacts;
  j["collisions_per_1000"] = s.collisions_per_1000();
  j["free_collisions_per_1000"] = s.has_free() ? nlohmann::ordered_json(s.free_collisions_per_1000()) : nlohmann::ordered_json(nullptr);
  j["metres_per_1000"] = s.metres_per_1000();
  j["distance_m"] = s.distance_mm / 1000.0;
  j["coverage_cells_per_episode"] = s.coverage_per_episode();
  j["pinned_episodes"] = s.pinned;
  j["parked_episodes"] = s.parked;
  j["stuck_episodes"] = s.stuck;
  j["longest_collision_run"] = s.longest_collision_run;
  j["dither_fraction"] = s.dither_fraction();
  j["forward_fraction"] = s.steps ? static_cast<double>(s.forward) / static_cast<double>(s.steps) : 0.0;
  return j.dump(2) + "\n";
}

}  // namespace rprime::experiment
