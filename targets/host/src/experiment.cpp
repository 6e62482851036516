#include "rprime/host/experiment.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "rprime/host/csv.hpp"
#include "rprime/host/interrupt.hpp"
#include "rprime/host/progress.hpp"
#include "rprime/host/sim_link.hpp"
#include "rprime/host/stats.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host {
namespace {

double u(std::uint64_t v) { return static_cast<double>(v); }

std::string fmt(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string fmt_p(double p) {
  char buf[32];
  if (p < 0.001) {
    std::snprintf(buf, sizeof buf, "%.1e", p);
  } else {
    std::snprintf(buf, sizeof buf, "%.3f", p);
  }
  return buf;
}

}  // namespace

std::string condition::label() const {
  return world + " phi=" + core::to_string(phi) + " beta=" + format_double(beta) + " bands=" + format_double(band_scale) +
         " noise=" + format_double(noise);
}

const std::vector<metric_def>& run_metrics() {
  static const std::vector<metric_def> defs{
      {"teacher_collisions", "collision steps in the teacher phase", [](const run_outcome& o) { return u(o.teacher.collisions); }},
      {"learn_collisions", "collision steps in the learning phase", [](const run_outcome& o) { return u(o.learn.collisions); }},
      {"learn_contacts", "contact events (bump onsets) in the learning phase", [](const run_outcome& o) { return u(o.learn.contacts); }},
      {"learn_collisions_last2000", "collision steps in the last 2000 learning steps", [](const run_outcome& o) { return u(o.learn_tail_collisions); }},
      {"learn_distance_m", "path length in the learning phase, m", [](const run_outcome& o) { return o.learn.distance_mm / 1000.0; }},
      {"learn_collisions_per_m", "learning-phase collision steps per metre travelled", [](const run_outcome& o) { return o.learn.collisions_per_m(); }},
      {"learn_forward_fraction", "fraction of learning steps that drove forward", [](const run_outcome& o) { return o.learn.forward_fraction(); }},
      {"learn_mean_phi", "mean certainty phi of the encoded states, learning phase", [](const run_outcome& o) { return o.learn.mean_phi(); }},
      {"final_rho", "rho after the last learning step", [](const run_outcome& o) { return o.final_rho; }},
      {"eval_collisions_per_1000", "greedy evaluation: collision steps per 1000 steps (all episodes)", [](const run_outcome& o) { return o.eval.collisions_per_1000(); }},
      {"eval_free_collisions_per_1000", "greedy evaluation: collision steps per 1000 steps, episodes that did not get stuck", [](const run_outcome& o) { return o.eval.free_collisions_per_1000(); }},
      {"eval_stuck", "greedy evaluation: stuck episodes (of eval_episodes)", [](const run_outcome& o) { return u(o.eval.stuck); }},
      {"eval_distance_m", "greedy evaluation: path length over all episodes, m", [](const run_outcome& o) { return o.eval.distance_mm / 1000.0; }},
      {"eval_forward_fraction", "greedy evaluation: fraction of forward steps", [](const run_outcome& o) { return o.eval.steps ? u(o.eval.forward) / u(o.eval.steps) : 0.0; }},
  };
  return defs;
}

run_spec make_run_spec(const experiment_spec& spec, const condition& c, core::algorithm a, std::uint64_t seed) {
  run_spec r = spec.base;
  r.seed = seed;
  r.agent.algo = a;
  r.agent.phi = c.phi;
  r.agent.beta = core::q30::from_double(c.beta);
  for (int i = 0; i < 3; ++i) {
    const double hw = std::round(static_cast<double>(spec.base.bands.half_width_mm[i]) * c.band_scale);
    r.bands.half_width_mm[i] = static_cast<std::uint16_t>(hw < 1.0 ? 1.0 : (hw > 65535.0 ? 65535.0 : hw));
  }
  return r;
}

bool run_experiment(const experiment_spec& spec, experiment_result& out, std::string& error) {
  out = experiment_result{};
  if (spec.algos.empty() || spec.conditions.empty() || spec.seeds == 0) {
    error = "experiment: need at least one algorithm, one condition and one seed";
    return false;
  }
  sim::robot_config robot;
  if (!spec.robot.empty()) {
    auto r = sim::open_robot(spec.robot);
    if (!r) {
      error = "--robot " + spec.robot + ": " + r.error().to_string();
      return false;
    }
    robot = std::move(r).value();
  }
  std::vector<sim::robot_config> robots;
  for (const condition& c : spec.conditions) {
    if (!(c.beta > 0.0 && c.beta <= 1.0)) {
      error = "beta " + format_double(c.beta) + ": must be in (0, 1]";
      return false;
    }
    if (!(c.noise >= 0.0 && c.noise <= 1.0)) {
      error = "noise " + format_double(c.noise) + ": must be in [0, 1]";
      return false;
    }
    if (!(c.band_scale > 0.0)) {
      error = "band scale " + format_double(c.band_scale) + ": must be > 0";
      return false;
    }
    auto w = sim::open_world(c.world);
    if (!w) {
      error = "--world " + c.world + ": " + w.error().to_string();
      return false;
    }
    sim::robot_config rc = robot;
    rc.sonar.noise_fraction = c.noise;
    const std::string problem = sim::simulator::check(w.value(), rc);
    if (!problem.empty()) {
      error = "world '" + c.world + "': " + problem;
      return false;
    }
    for (core::algorithm a : spec.algos) {
      const run_spec rs = make_run_spec(spec, c, a, spec.first_seed);
      if (const char* why = core::describe_invalid(rs.bands)) {
        error = "bands for " + c.label() + " (half-widths " + std::to_string(rs.bands.half_width_mm[0]) + "/" +
                std::to_string(rs.bands.half_width_mm[1]) + "/" + std::to_string(rs.bands.half_width_mm[2]) +
                " mm): " + why;
        return false;
      }
      core::agent_config ac = rs.agent;
      if (const char* why = core::describe_invalid(ac)) {
        error = std::string("agent configuration for ") + core::to_string(a) + ", " + c.label() + ": " + why;
        return false;
      }
    }
    out.worlds.push_back(std::move(w).value());
    robots.push_back(rc);
  }

  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci)
    for (core::algorithm a : spec.algos)
      for (std::uint32_t k = 0; k < spec.seeds; ++k) out.keys.push_back({ci, a, spec.first_seed + k});
  out.outcomes.resize(out.keys.size());
  const std::size_t traj_index = static_cast<std::size_t>(spec.algos.size() - 1) * spec.seeds;  // cond 0, last arm, first seed

  unsigned jobs = spec.jobs != 0 ? spec.jobs : std::thread::hardware_concurrency();
  if (jobs == 0) jobs = 1;
  if (jobs > out.keys.size()) jobs = static_cast<unsigned>(out.keys.size());

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex m;
  std::condition_variable cv;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= out.keys.size() || interrupted()) break;
      const run_key& k = out.keys[i];
      run_spec rs = make_run_spec(spec, spec.conditions[k.condition], k.algo, k.seed);
      rs.record_trajectory = i == traj_index;
      out.outcomes[i] = simulate_run(out.worlds[k.condition], robots[k.condition], rs);
      {
        std::lock_guard<std::mutex> lock(m);
        done.fetch_add(1);
      }
      cv.notify_one();
    }
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker);
  {
    progress_bar bar("experiment", out.keys.size(), spec.progress && progress_bar::stderr_is_terminal());
    std::unique_lock<std::mutex> lock(m);
    while (done.load() < out.keys.size() && !interrupted()) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      bar.update(done.load());
    }
  }
  for (auto& t : pool) t.join();
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.interrupted = interrupted();
  if (out.interrupted) {
    error = "interrupted after " + std::to_string(done.load()) + " of " + std::to_string(out.keys.size()) + " runs";
    return false;
  }
  for (std::size_t i = 0; i < out.keys.size(); ++i) {
    if (!out.outcomes[i].ok) {
      error = std::string("run ") + core::to_string(out.keys[i].algo) + " seed " + std::to_string(out.keys[i].seed) +
              " (" + spec.conditions[out.keys[i].condition].label() + "): " + out.outcomes[i].error;
      return false;
    }
  }
  return true;
}

void write_runs_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  csv_writer w(os);
  w.field("condition").field("world").field("phi").field("beta").field("band_scale").field("noise");
  w.field("arm").field("seed");
  for (const auto& m : run_metrics()) w.field(m.name);
  w.field("eval_episodes").field("eval_steps").field("saturations").field("table_crc");
  w.end_row();
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    const run_key& k = res.keys[i];
    const condition& c = spec.conditions[k.condition];
    const run_outcome& o = res.outcomes[i];
    w.field(c.label()).field(c.world).field(core::to_string(c.phi)).field(c.beta).field(c.band_scale).field(c.noise);
    w.field(core::to_string(k.algo)).field(k.seed);
    for (const auto& m : run_metrics()) w.field(m.get(o));
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x", o.table_crc);
    w.field(o.eval.episodes).field(o.eval.steps).field(o.saturations).field(crc);
    w.end_row();
  }
}

void write_windows_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  csv_writer w(os);
  w.header({"condition", "arm", "seed", "phase", "step_begin", "step_end", "collisions", "contacts",
            "cumulative_collisions", "forward_fraction", "distance_m", "rho", "mean_phi"});
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    const run_key& k = res.keys[i];
    const std::string label = spec.conditions[k.condition].label();
    for (const window_row& r : res.outcomes[i].windows) {
      const auto n = r.step_end - r.step_begin;
      w.field(label).field(core::to_string(k.algo)).field(k.seed).field(to_string(r.ph)).field(r.step_begin);
      w.field(r.step_end).field(r.collisions).field(r.contacts).field(r.cumulative_collisions);
      w.field(n ? u(r.forward) / u(n) : 0.0).field(r.distance_mm / 1000.0).field(r.rho).field(r.mean_phi);
      w.end_row();
    }
  }
}

namespace {

// Values of metric m for (condition, algo), in seed order.
std::vector<double> values_of(const experiment_result& res, std::size_t cond, core::algorithm a, const metric_def& m) {
  std::vector<double> v;
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    if (res.keys[i].condition == cond && res.keys[i].algo == a) v.push_back(m.get(res.outcomes[i]));
  }
  return v;
}

}  // namespace

std::string summary_json(const experiment_spec& spec, const experiment_result& res) {
  nlohmann::ordered_json j;
  j["schema"] = "rprime-experiment/1";
  j["seeds"] = spec.seeds;
  j["first_seed"] = spec.first_seed;
  j["teacher_steps"] = spec.base.teacher_steps;
  j["learn_steps"] = spec.base.learn_steps;
  j["eval_episodes"] = spec.base.eval_episodes;
  j["eval_steps"] = spec.base.eval_steps;
  j["alpha"] = spec.base.agent.alpha.to_double();
  j["epsilon"] = spec.base.agent.epsilon.to_double();
  j["gamma"] = spec.base.agent.gamma.to_double();
  j["elapsed_s"] = res.elapsed_s;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const auto& m : run_metrics()) metrics[m.name] = m.description;
  j["metrics"] = metrics;
  nlohmann::ordered_json conds = nlohmann::ordered_json::array();
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    const condition& c = spec.conditions[ci];
    nlohmann::ordered_json cj;
    cj["label"] = c.label();
    cj["world"] = c.world;
    cj["phi"] = core::to_string(c.phi);
    cj["beta"] = c.beta;
    cj["band_scale"] = c.band_scale;
    cj["noise"] = c.noise;
    nlohmann::ordered_json arms = nlohmann::ordered_json::object();
    for (core::algorithm a : spec.algos) {
      nlohmann::ordered_json aj = nlohmann::ordered_json::object();
      for (const auto& m : run_metrics()) {
        const summary_stats s = describe(values_of(res, ci, a, m));
        aj[m.name] = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
      }
      arms[core::to_string(a)] = aj;
    }
    cj["arms"] = arms;
    nlohmann::ordered_json tests = nlohmann::ordered_json::array();
    for (std::size_t x = 0; x < spec.algos.size(); ++x) {
      for (std::size_t y = x + 1; y < spec.algos.size(); ++y) {
        nlohmann::ordered_json tj;
        tj["a"] = core::to_string(spec.algos[x]);
        tj["b"] = core::to_string(spec.algos[y]);
        nlohmann::ordered_json per = nlohmann::ordered_json::object();
        for (const auto& m : run_metrics()) {
          const auto va = values_of(res, ci, spec.algos[x], m);
          const auto vb = values_of(res, ci, spec.algos[y], m);
          const test_result w = wilcoxon_signed_rank(va, vb);
          const test_result mw = mann_whitney_u(va, vb);
          per[m.name] = {{"mean_diff_b_minus_a", describe(vb).mean - describe(va).mean},
                         {"wilcoxon_p", w.p},
                         {"wilcoxon_exact", w.exact},
                         {"wilcoxon_n", w.n},
                         {"wilcoxon_note", w.note},
                         {"mannwhitney_p", mw.p},
                         {"mannwhitney_exact", mw.exact},
                         {"mannwhitney_u", mw.statistic}};
        }
        tj["metrics"] = per;
        tests.push_back(tj);
      }
    }
    cj["tests"] = tests;
    conds.push_back(cj);
  }
  j["conditions"] = conds;
  return j.dump(2) + "\n";
}

void print_summary(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    os << "\n== " << spec.conditions[ci].label() << "  (" << spec.seeds << " paired seeds, mean ± sd)\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-30s", "metric");
    os << line;
    for (core::algorithm a : spec.algos) {
      std::snprintf(line, sizeof line, " %22s", core::to_string(a));
      os << line;
    }
    const bool pair = spec.algos.size() >= 2;
    if (pair) os << "   Wilcoxon p  M-W U p";
    os << "\n";
    for (const auto& m : run_metrics()) {
      std::snprintf(line, sizeof line, "%-30s", m.name);
      os << line;
      const int prec = std::string(m.name).find("fraction") != std::string::npos ||
                               std::string(m.name).find("phi") != std::string::npos ||
                               std::string(m.name).find("per_m") != std::string::npos
                           ? 3
                           : 1;
      for (core::algorithm a : spec.algos) {
        const summary_stats s = describe(values_of(res, ci, a, m));
        const std::string cell = fmt(s.mean, prec) + " ± " + fmt(s.sd, prec);
        std::snprintf(line, sizeof line, " %22s", cell.c_str());
        os << line;
      }
      if (pair) {
        const auto va = values_of(res, ci, spec.algos[0], m);
        const auto vb = values_of(res, ci, spec.algos[1], m);
        std::snprintf(line, sizeof line, "   %10s %8s", fmt_p(wilcoxon_signed_rank(va, vb).p).c_str(),
                      fmt_p(mann_whitney_u(va, vb).p).c_str());
        os << line;
      }
      os << "\n";
    }
  }
  if (spec.algos.size() > 2) os << "(p-values compare the first two arms; summary.json has every pair)\n";
}

}  // namespace rprime::host
