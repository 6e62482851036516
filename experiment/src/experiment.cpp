// The sweep: its arms, conditions and metrics, and the thread pool that
// runs it (experiment.hpp). Outputs: report.cpp; the win rule: verdict.cpp.
#include "rprime/experiment/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "rprime/experiment/csv.hpp"
#include "rprime/experiment/interrupt_flag.hpp"
#include "rprime/experiment/learner_check.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::experiment {
namespace {

double u(std::uint64_t v) { return static_cast<double>(v); }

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
    (void)parse_arm(core::to_string(a), d);  // an unknown one keeps its name: prepare() refuses it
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
posix::result<void> prepare(const experiment_spec& spec, experiment_result& out,
                            std::vector<sim::robot_config>& robots) {
  out = experiment_result{};
  const std::vector<arm_def> arms = arm_list(spec);
  if (arms.empty() || spec.conditions.empty() || spec.seeds == 0) {
    return posix::error{"experiment: need at least one algorithm, one condition and one seed"};
  }
  sim::robot_config robot;
  if (!spec.robot.empty()) {
    auto r = sim::open_robot(spec.robot);
    if (!r) {
      return posix::error{"--robot " + spec.robot + ": " + r.error().to_string()};
    }
    robot = std::move(r).value();
  }
  for (const condition& c : spec.conditions) {
    if (!(c.beta > 0.0 && c.beta <= 1.0)) {
      return posix::error{"beta " + format_double(c.beta) + ": must be in (0, 1]"};
    }
    if (!(c.noise >= 0.0 && c.noise <= 1.0)) {
      return posix::error{"noise " + format_double(c.noise) + ": must be in [0, 1]"};
    }
    if (!(c.band_scale > 0.0)) {
      return posix::error{"band scale " + format_double(c.band_scale) + ": must be > 0"};
    }
    auto w = sim::open_world(c.world);
    if (!w) {
      return posix::error{"--world " + c.world + ": " + w.error().to_string()};
    }
    sim::robot_config rc = robot;
    rc.sonar.noise_fraction = c.noise;
    const std::string problem = sim::simulator::check(w.value(), rc);
    if (!problem.empty()) {
      return posix::error{"world '" + c.world + "': " + problem};
    }
    for (const arm_def& a : arms) {
      if (a.variant == nullptr) {
        return posix::error{"arm '" + a.name + "': not a known variant"};
      }
      const run_spec rs = make_run_spec(spec, c, a, spec.first_seed);
      const learner_fault f = check_learner(rs.agent, rs.bands);
      if (f.where == learner_fault::part::bands) {
        return posix::error{"bands for " + c.label() + " (half-widths " + std::to_string(rs.bands.half_width_mm[0]) +
                            "/" + std::to_string(rs.bands.half_width_mm[1]) + "/" +
                            std::to_string(rs.bands.half_width_mm[2]) + " mm): " + f.why};
      }
      if (f.where == learner_fault::part::agent) {
        return posix::error{"agent configuration for " + a.name + ", " + c.label() + ": " + f.why};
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
  return {};
}

}  // namespace

posix::result<void> plan_experiment(const experiment_spec& spec, experiment_result& out) {
  std::vector<sim::robot_config> robots;
  return prepare(spec, out, robots);
}

posix::result<void> run_experiment(const experiment_spec& spec, experiment_result& out,
                                   const std::vector<std::size_t>* only, const progress_fn& progress) {
  std::vector<sim::robot_config> robots;
  if (auto prepared = prepare(spec, out, robots); !prepared) return prepared;
  const std::vector<arm_def> arms = arm_list(spec);
  const std::size_t traj_index = trajectory_run(spec);
  std::vector<std::size_t> todo;
  if (only != nullptr) {
    for (std::size_t i : *only) {
      if (i >= out.keys.size()) {
        return posix::error{"run index " + std::to_string(i) + " out of range (the sweep has " +
                            std::to_string(out.keys.size()) + " runs)"};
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
  // The first exception of a run (std::bad_alloc: a world too large for
  // the memory left) ends the sweep: the other workers take no new run,
  // and it is rethrown here once every thread has joined.
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (;;) {
      const std::size_t t = next.fetch_add(1);
      if (t >= todo.size() || interrupted() || failed.load()) break;
      const std::size_t i = todo[t];
      const run_key& k = out.keys[i];
      try {
        run_spec rs = make_run_spec(spec, spec.conditions[k.condition], arms[k.arm], k.seed);
        rs.record_trajectory = i == traj_index;
        out.outcomes[i] = simulate_run(out.worlds[k.condition], robots[k.condition], rs);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
        failed.store(true);
        break;
      }
      {
        std::lock_guard<std::mutex> lock(m);
        done.fetch_add(1);
      }
      cv.notify_one();
    }
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  try {
    pool.reserve(jobs);
    for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker);
  } catch (...) {  // no thread (memory, or the process's limit): stop and join those started
    failed.store(true);
    for (auto& t : pool) t.join();
    throw;
  }
  {
    const bool report = spec.progress && progress;
    std::unique_lock<std::mutex> lock(m);
    while (done.load() < todo.size() && !interrupted() && !failed.load()) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      if (report) progress(done.load(), todo.size());
    }
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.interrupted = interrupted();
  if (out.interrupted) {
    return posix::error{"interrupted after " + std::to_string(done.load()) + " of " + std::to_string(todo.size()) +
                        " runs"};
  }
  for (std::size_t i : todo) {
    if (!out.outcomes[i].ok) {
      return posix::error{"run " + arms[out.keys[i].arm].name + " seed " + std::to_string(out.keys[i].seed) + " (" +
                          spec.conditions[out.keys[i].condition].label() + "): " + out.outcomes[i].error};
    }
  }
  return {};
}

const metric_def* find_metric(const std::string& name) {
  for (const auto& m : run_metrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

std::vector<double> metric_values(const experiment_result& res, std::size_t condition, std::size_t arm,
                                  const metric_def& m) {
  std::vector<double> v;
  for (std::size_t i = 0; i < res.keys.size(); ++i) {
    if (res.keys[i].condition == condition && res.keys[i].arm == arm) v.push_back(m.get(res.outcomes[i]));
  }
  return v;
}

std::size_t reference_arm(const std::vector<arm_def>& arms) {
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (arms[a].is_reference() && !arms[a].reflex) return a;
  }
  return arms.size();
}

}  // namespace rprime::experiment
