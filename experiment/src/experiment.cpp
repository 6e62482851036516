#include "rprime/experiment/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/interrupt_flag.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/experiment/stats.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host {
namespace {

double u(std::uint64_t v) { return static_cast<double>(v); }

std::string fmt(double v, int prec) {
  char buf[64];
  (void)std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string fmt_p(double p) {
  char buf[32];
  if (p < 0.001) {
    (void)std::snprintf(buf, sizeof buf, "%.1e", p);
  } else {
    (void)std::snprintf(buf, sizeof buf, "%.3f", p);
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
      {"eval_free_collisions_per_1000", "greedy evaluation: collision steps per 1000 steps, episodes that did not get stuck (0 when every episode got stuck)", [](const run_outcome& o) { return o.eval.free_collisions_per_1000(); }},
      {"eval_stuck", "greedy evaluation: stuck episodes, i.e. pinned (of eval_episodes)", [](const run_outcome& o) { return u(o.eval.stuck); }},
      {"eval_distance_m", "greedy evaluation: path length over all episodes, m", [](const run_outcome& o) { return o.eval.distance_mm / 1000.0; }},
      {"eval_forward_fraction", "greedy evaluation: fraction of forward steps", [](const run_outcome& o) { return o.eval.steps ? u(o.eval.forward) / u(o.eval.steps) : 0.0; }},
      {"reflex_overrides", "forward commands the safety reflex replaced, teacher + learning (0 when off)", [](const run_outcome& o) { return u(o.reflex_overrides); }},
      {"eval_collisions_per_m", "greedy evaluation: collision steps per metre travelled (all episodes)", [](const run_outcome& o) { return o.eval.collisions_per_m(); }},
      {"eval_pinned", "greedy evaluation: pinned episodes, 50 collision steps in a row (of eval_episodes)", [](const run_outcome& o) { return u(o.eval.pinned); }},
      {"eval_dither_fraction", "greedy evaluation: share of steps that are a spin reversing the previous step's spin", [](const run_outcome& o) { return o.eval.dither_fraction(); }},
      {"eval_metres_per_1000", "greedy evaluation: metres travelled per 1000 steps", [](const run_outcome& o) { return o.eval.metres_per_1000(); }},
      {"eval_coverage_cells", "greedy evaluation: distinct 0.5 m x 0.5 m cells the centre visits, mean per episode", [](const run_outcome& o) { return o.eval.coverage_per_episode(); }},
      {"eval_parked", "greedy evaluation: parked episodes, 500 steps within a 0.5 m x 0.5 m box (of eval_episodes)", [](const run_outcome& o) { return u(o.eval.parked); }},
      {"eval_longest_collision_run", "greedy evaluation: most collision steps in a row in any episode", [](const run_outcome& o) { return u(o.eval.longest_collision_run); }},
      {"learn_collisions_first2000", "collision steps in the first 2000 learning steps", [](const run_outcome& o) { return u(o.learn_head_collisions); }},
  };
  return defs;
}

std::vector<arm_def> arm_list(const experiment_spec& spec) {
  if (!spec.arms.empty()) return spec.arms;
  std::vector<arm_def> out;
  for (core::algorithm a : spec.algos) {
    arm_def d;
    std::string ignored;
    (void)parse_arm(core::to_string(a), d, ignored);
    out.push_back(d);
  }
  return out;
}

std::size_t trajectory_run(const experiment_spec& spec) {
  const std::size_t arms = arm_list(spec).size();
  return arms == 0 ? 0 : (arms - 1) * spec.seeds;
}

run_spec make_run_spec(const experiment_spec& spec, const condition& c, const arm_def& a, std::uint64_t seed) {
  run_spec r = make_run_spec(spec, c, spec.base.agent.algo, seed);
  a.apply(r);
  return r;
}

run_spec make_run_spec(const experiment_spec& spec, const condition& c, core::algorithm a, std::uint64_t seed) {
  run_spec r = spec.base;
  r.seed = seed;
  r.agent.algo = a;
  r.agent.phi = c.phi;
  r.agent.r.beta = core::q30::from_double(c.beta);
  for (int i = 0; i < 3; ++i) {
    const double hw = std::round(static_cast<double>(spec.base.bands.half_width_mm[i]) * c.band_scale);
    r.bands.half_width_mm[i] = static_cast<std::uint16_t>(hw < 1.0 ? 1.0 : (hw > 65535.0 ? 65535.0 : hw));
  }
  return r;
}

namespace {

// Validates and loads; fills out.keys and out.worlds, and `robots`.
bool prepare(const experiment_spec& spec, experiment_result& out, std::vector<sim::robot_config>& robots,
             std::string& error) {
  out = experiment_result{};
  const std::vector<arm_def> arms = arm_list(spec);
  if (arms.empty() || spec.conditions.empty() || spec.seeds == 0) {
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
    for (const arm_def& a : arms) {
      if (a.variant == nullptr) {
        error = "arm '" + a.name + "': not a known variant";
        return false;
      }
      const run_spec rs = make_run_spec(spec, c, a, spec.first_seed);
      if (const char* why = core::describe_invalid(rs.bands)) {
        error = "bands for " + c.label() + " (half-widths " + std::to_string(rs.bands.half_width_mm[0]) + "/" +
                std::to_string(rs.bands.half_width_mm[1]) + "/" + std::to_string(rs.bands.half_width_mm[2]) +
                " mm): " + why;
        return false;
      }
      core::agent_config ac = rs.agent;
      if (const char* why = core::describe_invalid(ac)) {
        error = "agent configuration for " + a.name + ", " + c.label() + ": " + why;
        return false;
      }
    }
    out.worlds.push_back(std::move(w).value());
    robots.push_back(rc);
  }

  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci)
    for (std::size_t ai = 0; ai < arms.size(); ++ai)
      for (std::uint32_t k = 0; k < spec.seeds; ++k) {
        const run_spec rs = make_run_spec(spec, spec.conditions[ci], arms[ai], spec.first_seed + k);
        out.keys.push_back({ci, rs.agent.algo, spec.first_seed + k, ai});
      }
  out.outcomes.resize(out.keys.size());
  return true;
}

}  // namespace

bool plan_experiment(const experiment_spec& spec, experiment_result& out, std::string& error) {
  std::vector<sim::robot_config> robots;
  return prepare(spec, out, robots, error);
}

bool run_experiment(const experiment_spec& spec, experiment_result& out, std::string& error,
                    const std::vector<std::size_t>* only, const progress_fn& progress) {
  std::vector<sim::robot_config> robots;
  if (!prepare(spec, out, robots, error)) return false;
  const std::vector<arm_def> arms = arm_list(spec);
  const std::size_t traj_index = trajectory_run(spec);
  std::vector<std::size_t> todo;
  if (only != nullptr) {
    for (std::size_t i : *only) {
      if (i >= out.keys.size()) {
        error = "run index " + std::to_string(i) + " out of range (the sweep has " + std::to_string(out.keys.size()) + " runs)";
        return false;
      }
      todo.push_back(i);
    }
  } else {
    for (std::size_t i = 0; i < out.keys.size(); ++i) todo.push_back(i);
  }

  unsigned jobs = spec.jobs != 0 ? spec.jobs : std::thread::hardware_concurrency();
  if (jobs == 0) jobs = 1;
  if (jobs > todo.size()) jobs = static_cast<unsigned>(todo.size());

  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex m;
  std::condition_variable cv;
  auto worker = [&] {
    for (;;) {
      const std::size_t t = next.fetch_add(1);
      if (t >= todo.size() || interrupted()) break;
      const std::size_t i = todo[t];
      const run_key& k = out.keys[i];
      run_spec rs = make_run_spec(spec, spec.conditions[k.condition], arms[k.arm], k.seed);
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
    const bool report = spec.progress && progress;
    std::unique_lock<std::mutex> lock(m);
    while (done.load() < todo.size() && !interrupted()) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      if (report) progress(done.load(), todo.size());
    }
  }
  for (auto& t : pool) t.join();
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.interrupted = interrupted();
  if (out.interrupted) {
    error = "interrupted after " + std::to_string(done.load()) + " of " + std::to_string(todo.size()) + " runs";
    return false;
  }
  for (std::size_t i : todo) {
    if (!out.outcomes[i].ok) {
      error = "run " + arms[out.keys[i].arm].name + " seed " + std::to_string(out.keys[i].seed) +
              " (" + spec.conditions[out.keys[i].condition].label() + "): " + out.outcomes[i].error;
      return false;
    }
  }
  return true;
}

void write_runs_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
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
    w.field(arms[k.arm].name).field(k.seed);
    for (const auto& m : run_metrics()) w.field(m.get(o));
    char crc[16];
    (void)std::snprintf(crc, sizeof crc, "%08x", o.table_crc);
    w.field(o.eval.episodes).field(o.eval.steps).field(o.saturations).field(crc);
    w.end_row();
  }
}

void write_windows_csv(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
  csv_writer w(os);
  w.header({"condition", "arm", "seed", "phase", "step_begin", "step_end", "collisions", "contacts",
            "cumulative_collisions", "forward_fraction", "distance_m", "rho", "mean_phi"});
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    const run_key& k = res.keys[i];
    const std::string label = spec.conditions[k.condition].label();
    for (const window_row& r : res.outcomes[i].windows) {
      const auto n = r.step_end - r.step_begin;
      w.field(label).field(arms[k.arm].name).field(k.seed).field(to_string(r.ph)).field(r.step_begin);
      w.field(r.step_end).field(r.collisions).field(r.contacts).field(r.cumulative_collisions);
      w.field(n ? u(r.forward) / u(n) : 0.0).field(r.distance_mm / 1000.0).field(r.rho).field(r.mean_phi);
      w.end_row();
    }
  }
}

namespace {

// Values of metric m for (condition, arm index), in seed order.
std::vector<double> values_of(const experiment_result& res, std::size_t cond, std::size_t arm, const metric_def& m) {
  std::vector<double> v;
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    if (res.keys[i].condition == cond && res.keys[i].arm == arm) v.push_back(m.get(res.outcomes[i]));
  }
  return v;
}

const metric_def* find_metric(const std::string& name) {
  for (const auto& m : run_metrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

double mean_of(const std::vector<double>& v) { return describe(v).mean; }

}  // namespace

win_verdict judge(const experiment_spec& spec, const experiment_result& res, std::size_t ci) {
  win_verdict v;
  const std::vector<arm_def> arms = arm_list(spec);
  const metric_def* metric = find_metric(spec.win.metric);
  const metric_def* fwd = find_metric("learn_forward_fraction");
  const metric_def* dist = find_metric("learn_distance_m");
  if (metric == nullptr || fwd == nullptr || dist == nullptr) return v;
  std::size_t base = arms.size();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (arms[a].name != "r" && arms[a].name != "q") continue;
    if (base == arms.size() || mean_of(values_of(res, ci, a, *metric)) < mean_of(values_of(res, ci, base, *metric))) base = a;
  }
  if (base == arms.size()) return v;
  v.baseline = arms[base].name;
  const auto bm = values_of(res, ci, base, *metric);
  const double bf = mean_of(values_of(res, ci, base, *fwd));
  const double bd = mean_of(values_of(res, ci, base, *dist));
  std::vector<double> raw;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (arms[a].name == "r" || arms[a].name == "q" || arms[a].reflex || arms[a].is_reference()) continue;
    win_candidate c;
    c.arm = arms[a].name;
    const auto cm = values_of(res, ci, a, *metric);
    c.mean = mean_of(cm);
    c.baseline_mean = mean_of(bm);
    c.p = wilcoxon_signed_rank(cm, bm).p;
    c.forward_ratio = bf > 0.0 ? mean_of(values_of(res, ci, a, *fwd)) / bf : 0.0;
    c.distance_ratio = bd > 0.0 ? mean_of(values_of(res, ci, a, *dist)) / bd : 0.0;
    raw.push_back(c.p);
    v.candidates.push_back(c);
  }
  const std::vector<double> adj = holm_adjust(raw);
  const double floor_ratio = 1.0 - spec.win.tolerance;
  for (std::size_t i = 0; i < v.candidates.size(); ++i) {
    win_candidate& c = v.candidates[i];
    c.p_holm = adj[i];
    if (!(c.mean < c.baseline_mean)) {
      c.reason = "not lower than " + v.baseline;
    } else if (!(c.p_holm < spec.win.alpha)) {
      c.reason = "Holm p >= " + format_double(spec.win.alpha);
    } else if (c.forward_ratio < floor_ratio) {
      c.reason = "forward fraction more than " + format_double(100.0 * spec.win.tolerance) + "% below " + v.baseline;
    } else if (c.distance_ratio < floor_ratio) {
      c.reason = "distance more than " + format_double(100.0 * spec.win.tolerance) + "% below " + v.baseline;
    } else {
      c.win = true;
    }
  }
  v.applicable = !v.candidates.empty();
  return v;
}

namespace {

// The greedy figures of summary.json and the printed table, by run metric.
struct greedy_figure {
  const char* key;     // summary.json key
  const char* metric;  // run_metrics() name
  int prec;            // printed decimals
};
constexpr greedy_figure greedy_figures[] = {
    {"collisions_per_1000", "eval_collisions_per_1000", 2}, {"metres_per_1000", "eval_metres_per_1000", 2},
    {"coverage_cells", "eval_coverage_cells", 1},           {"pinned_episodes", "eval_pinned", 2},
    {"dither_fraction", "eval_dither_fraction", 3},         {"parked_episodes", "eval_parked", 2},
};

// The reference (teacher) arm's index, or arms.size() without one.
std::size_t reference_arm(const std::vector<arm_def>& arms) {
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (arms[a].is_reference() && !arms[a].reflex) return a;
  }
  return arms.size();
}

// The learning goal's seeds: runs whose last 2000 learning steps had fewer
// collision steps than their first 2000.
std::size_t improved_seeds(const experiment_result& res, std::size_t ci, std::size_t arm) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    if (res.keys[i].condition != ci || res.keys[i].arm != arm) continue;
    n += res.outcomes[i].learn_tail_collisions < res.outcomes[i].learn_head_collisions ? 1 : 0;
  }
  return n;
}

}  // namespace

goal_check check_goals(const experiment_result& res, std::size_t ci, std::size_t arm, std::size_t reference,
                       const goal_rule& rule) {
  goal_check g;
  const metric_def* coll = find_metric("eval_collisions_per_1000");
  const metric_def* pinned = find_metric("eval_pinned");
  const metric_def* metres = find_metric("eval_metres_per_1000");
  const metric_def* cells = find_metric("eval_coverage_cells");
  const std::vector<double> c = values_of(res, ci, arm, *coll);
  g.seeds = c.size();
  g.collisions_per_1000 = mean_of(c);
  for (double v : values_of(res, ci, arm, *pinned)) g.pinned_episodes += static_cast<std::uint64_t>(v);
  g.improved_seeds = improved_seeds(res, ci, arm);
  g.collisions = g.collisions_per_1000 <= rule.max_collisions_per_1000;
  g.no_pinned = g.pinned_episodes == 0;
  g.learning = g.seeds > 0 && static_cast<double>(g.improved_seeds) >= rule.min_improved_share * static_cast<double>(g.seeds) - 1e-9;
  g.has_reference = reference != arm && reference != static_cast<std::size_t>(-1) &&
                    std::any_of(res.keys.begin(), res.keys.end(), [&](const run_key& k) { return k.arm == reference; });
  if (g.has_reference) {
    const double tm = mean_of(values_of(res, ci, reference, *metres));
    const double tc = mean_of(values_of(res, ci, reference, *cells));
    g.distance_ratio = tm > 0.0 ? mean_of(values_of(res, ci, arm, *metres)) / tm : 0.0;
    g.coverage_ratio = tc > 0.0 ? mean_of(values_of(res, ci, arm, *cells)) / tc : 0.0;
    g.distance = g.distance_ratio >= rule.min_distance_to_teacher;
    g.coverage = g.coverage_ratio >= rule.min_coverage_to_teacher;
  }
  g.all = g.collisions && g.no_pinned && g.learning && g.has_reference && g.distance && g.coverage;
  return g;
}

namespace {

nlohmann::ordered_json greedy_json(const experiment_result& res, std::size_t ci, const std::vector<arm_def>& arms) {
  nlohmann::ordered_json g;
  const std::size_t ref = reference_arm(arms);
  g["reference"] = ref < arms.size() ? nlohmann::ordered_json(arms[ref].name) : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json per = nlohmann::ordered_json::object();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    nlohmann::ordered_json aj = nlohmann::ordered_json::object();
    for (const greedy_figure& f : greedy_figures) {
      const metric_def* m = find_metric(f.metric);
      const summary_stats s = describe(values_of(res, ci, a, *m));
      nlohmann::ordered_json fj = {{"mean", s.mean}, {"sd", s.sd}, {"to_teacher", nullptr}};
      if (ref < arms.size()) {
        const double t = mean_of(values_of(res, ci, ref, *m));
        if (t != 0.0) fj["to_teacher"] = s.mean / t;
      }
      aj[f.key] = fj;
    }
    if (a != ref) {
      const goal_check gc = check_goals(res, ci, a, ref < arms.size() ? ref : static_cast<std::size_t>(-1), goal_rule{});
      auto ratio_ok = [&](bool ok) { return gc.has_reference ? nlohmann::ordered_json(ok) : nlohmann::ordered_json(nullptr); };
      aj["goals"] = {{"collisions", gc.collisions},
                     {"no_pinned", gc.no_pinned},
                     {"pinned_episodes", gc.pinned_episodes},
                     {"distance", ratio_ok(gc.distance)},
                     {"coverage", ratio_ok(gc.coverage)},
                     {"learning", gc.learning},
                     {"improved_seeds", gc.improved_seeds},
                     {"seeds", gc.seeds},
                     {"all", gc.all}};
    }
    per[arms[a].name] = aj;
  }
  g["arms"] = per;
  return g;
}

}  // namespace

std::string summary_json(const experiment_spec& spec, const experiment_result& res) {
  nlohmann::ordered_json j;
  const std::vector<arm_def> arms = arm_list(spec);
  j["schema"] = "rprime-experiment/3";
  j["seeds"] = spec.seeds;
  j["first_seed"] = spec.first_seed;
  j["teacher_steps"] = spec.base.teacher_steps;
  j["learn_steps"] = spec.base.learn_steps;
  j["eval_episodes"] = spec.base.eval_episodes;
  j["eval_steps"] = spec.base.eval_steps;
  j["eval_full_length"] = spec.base.eval_full_length;
  j["alpha"] = spec.base.agent.alpha.to_double();
  j["epsilon"] = spec.base.agent.epsilon.to_double();
  j["gamma"] = spec.base.agent.q.gamma.to_double();
  j["win_rule"] = {{"metric", spec.win.metric},
                   {"alpha", spec.win.alpha},
                   {"tolerance", spec.win.tolerance},
                   {"validation_world", spec.win.validation_world}};
  {
    const goal_rule gr{};
    j["goal_rule"] = {{"max_collisions_per_1000", gr.max_collisions_per_1000},
                      {"max_pinned_episodes", 0},
                      {"min_distance_to_teacher", gr.min_distance_to_teacher},
                      {"min_coverage_to_teacher", gr.min_coverage_to_teacher},
                      {"min_improved_share", gr.min_improved_share}};
  }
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
    nlohmann::ordered_json armj = nlohmann::ordered_json::object();
    for (std::size_t a = 0; a < arms.size(); ++a) {
      nlohmann::ordered_json aj = nlohmann::ordered_json::object();
      for (const auto& m : run_metrics()) {
        const summary_stats s = describe(values_of(res, ci, a, m));
        aj[m.name] = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
      }
      armj[arms[a].name] = aj;
    }
    cj["arms"] = armj;
    cj["greedy"] = greedy_json(res, ci, arms);
    nlohmann::ordered_json tests = nlohmann::ordered_json::array();
    for (std::size_t x = 0; x < arms.size(); ++x) {
      for (std::size_t y = x + 1; y < arms.size(); ++y) {
        nlohmann::ordered_json tj;
        tj["a"] = arms[x].name;
        tj["b"] = arms[y].name;
        nlohmann::ordered_json per = nlohmann::ordered_json::object();
        for (const auto& m : run_metrics()) {
          const auto va = values_of(res, ci, x, m);
          const auto vb = values_of(res, ci, y, m);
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
    const win_verdict v = judge(spec, res, ci);
    nlohmann::ordered_json vj;
    vj["applicable"] = v.applicable;
    vj["baseline"] = v.baseline;
    nlohmann::ordered_json cands = nlohmann::ordered_json::array();
    for (const win_candidate& w : v.candidates) {
      cands.push_back({{"arm", w.arm},
                       {"mean", w.mean},
                       {"baseline_mean", w.baseline_mean},
                       {"wilcoxon_p", w.p},
                       {"holm_p", w.p_holm},
                       {"forward_ratio", w.forward_ratio},
                       {"distance_ratio", w.distance_ratio},
                       {"win", w.win},
                       {"reason", w.reason}});
    }
    vj["candidates"] = cands;
    cj["verdict"] = vj;
    conds.push_back(cj);
  }
  j["conditions"] = conds;
  // The decision: arms that win on every condition of the validation world.
  nlohmann::ordered_json winners = nlohmann::ordered_json::array();
  bool judged = false;
  std::vector<std::string> names;
  names.reserve(arms.size());
  for (const arm_def& a : arms) names.push_back(a.name);
  std::vector<int> wins(arms.size(), 0);
  int validation_conditions = 0;
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    if (spec.conditions[ci].world != spec.win.validation_world) continue;
    const win_verdict v = judge(spec, res, ci);
    if (!v.applicable) continue;
    judged = true;
    ++validation_conditions;
    for (const win_candidate& c : v.candidates) {
      for (std::size_t a = 0; a < arms.size(); ++a) {
        if (names[a] == c.arm && c.win) ++wins[a];
      }
    }
  }
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (judged && wins[a] == validation_conditions) winners.push_back(names[a]);
  }
  j["decision"] = {{"validation_world", spec.win.validation_world}, {"judged", judged}, {"winners", winners}};
  return j.dump(2) + "\n";
}

namespace {

void print_greedy(std::ostream& os, const experiment_result& res, std::size_t ci, const std::vector<arm_def>& arms) {
  const std::size_t ref = reference_arm(arms);
  os << "greedy evaluation (" << (ref < arms.size() ? "x teacher: the arm's mean / the teacher arm's" : "add --variant teacher for ratios to the teacher") << "):\n";
  char line[256];
  (void)std::snprintf(line, sizeof line, "  %-22s", "arm");
  os << line;
  for (const greedy_figure& f : greedy_figures) {
    (void)std::snprintf(line, sizeof line, " %21s", f.key);
    os << line;
  }
  os << "  goals (coll<=2 pinned=0 dist>=0.7 cov>=0.6 learn>=25/30)\n";
  for (std::size_t a = 0; a < arms.size(); ++a) {
    (void)std::snprintf(line, sizeof line, "  %-22s", arms[a].name.c_str());
    os << line;
    for (const greedy_figure& f : greedy_figures) {
      const metric_def* m = find_metric(f.metric);
      const double mean = mean_of(values_of(res, ci, a, *m));
      std::string cell = fmt(mean, f.prec);
      if (ref < arms.size() && a != ref) {
        const double t = mean_of(values_of(res, ci, ref, *m));
        cell += t != 0.0 ? " (x" + fmt(mean / t, 2) + ")" : " (x -)";
      }
      (void)std::snprintf(line, sizeof line, " %21s", cell.c_str());
      os << line;
    }
    if (a != ref) {
      const goal_check g = check_goals(res, ci, a, ref < arms.size() ? ref : static_cast<std::size_t>(-1), goal_rule{});
      auto mark = [](bool ok) { return ok ? "ok" : "NO"; };
      os << "  " << mark(g.collisions) << " " << mark(g.no_pinned) << " "
         << (g.has_reference ? mark(g.distance) : "-") << " " << (g.has_reference ? mark(g.coverage) : "-") << " "
         << mark(g.learning) << " (" << g.improved_seeds << "/" << g.seeds << ")" << (g.all ? "  ALL MET" : "");
    }
    os << "\n";
  }
}

}  // namespace

void print_summary(std::ostream& os, const experiment_spec& spec, const experiment_result& res) {
  const std::vector<arm_def> arms = arm_list(spec);
  for (std::size_t ci = 0; ci < spec.conditions.size(); ++ci) {
    os << "\n== " << spec.conditions[ci].label() << "  (" << spec.seeds << " paired seeds, mean ± sd)\n";
    char line[256];
    (void)std::snprintf(line, sizeof line, "%-30s", "metric");
    os << line;
    for (const arm_def& a : arms) {
      (void)std::snprintf(line, sizeof line, " %22s", a.name.c_str());
      os << line;
    }
    const bool pair = arms.size() >= 2;
    if (pair) os << "   Wilcoxon p  M-W U p";
    os << "\n";
    for (const auto& m : run_metrics()) {
      (void)std::snprintf(line, sizeof line, "%-30s", m.name);
      os << line;
      const int prec = std::string(m.name).find("fraction") != std::string::npos ||
                               std::string(m.name).find("phi") != std::string::npos ||
                               std::string(m.name).find("per_m") != std::string::npos
                           ? 3
                           : 1;
      for (std::size_t a = 0; a < arms.size(); ++a) {
        const summary_stats s = describe(values_of(res, ci, a, m));
        const std::string cell = fmt(s.mean, prec) + " ± " + fmt(s.sd, prec);
        (void)std::snprintf(line, sizeof line, " %22s", cell.c_str());
        os << line;
      }
      if (pair) {
        const auto va = values_of(res, ci, 0, m);
        const auto vb = values_of(res, ci, 1, m);
        (void)std::snprintf(line, sizeof line, "   %10s %8s", fmt_p(wilcoxon_signed_rank(va, vb).p).c_str(),
                      fmt_p(mann_whitney_u(va, vb).p).c_str());
        os << line;
      }
      os << "\n";
    }
    print_greedy(os, res, ci, arms);
    const win_verdict v = judge(spec, res, ci);
    if (v.applicable) {
      os << "win rule (" << spec.win.metric << ", Holm p < " << format_double(spec.win.alpha) << " vs baseline "
         << v.baseline << ", forward and distance >= " << format_double(100.0 * (1.0 - spec.win.tolerance))
         << "% of it):\n";
      for (const win_candidate& c : v.candidates) {
        (void)std::snprintf(line, sizeof line, "  %-22s %9.3f vs %9.3f  p %-9s Holm %-9s fwd x%.2f dist x%.2f  %s\n",
                      c.arm.c_str(), c.mean, c.baseline_mean, fmt_p(c.p).c_str(), fmt_p(c.p_holm).c_str(),
                      c.forward_ratio, c.distance_ratio, c.win ? "WIN" : c.reason.c_str());
        os << line;
      }
    }
  }
  if (arms.size() > 2) os << "(p-values compare the first two arms; summary.json has every pair)\n";
}

}  // namespace rprime::host
